// Pose targets on an RRP arm: the closed form sets the position; the orientation follows from it.
#include <fmt/format.h>

#include <algorithm>
#include <numbers>

#include "armkin/data.hpp"
#include "armkin/ik/rrp.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/pose.hpp"

namespace armkin {

IkResult rrp_pose_ik(const RrpIk& ik, const Model& model, Data& data, int tool_frame,
                     const Eigen::Isometry3d& T_root_tool,
                     const std::optional<Eigen::Vector3d>& seed, double orientation_tolerance) {
  data.check_model(model, "rrp_pose_ik");
  model.check_frame(tool_frame, "rrp_pose_ik");
  IkResult result = ik.solve(T_root_tool.translation(), seed);
  if (!result.ok()) return result;
  for (IkSolution& s : result.solutions) {
    forward_kinematics(model, data, s.q);
    s.orientation_error = rotation_distance(
        data.T_root_frame[static_cast<size_t>(tool_frame)].linear(), T_root_tool.linear());
    s.valid = s.valid && s.orientation_error <= orientation_tolerance;
  }
  std::stable_sort(result.solutions.begin(), result.solutions.end(),
                   [](const IkSolution& a, const IkSolution& b) { return a.valid && !b.valid; });
  if (!result.solutions.front().valid) {
    double closest = result.solutions.front().orientation_error;
    for (const IkSolution& s : result.solutions) closest = std::min(closest, s.orientation_error);
    result.status = IkStatus::unreachable;
    result.message = fmt::format(
        "the arm reaches the position but not the orientation: the closest solution is {:.6g} "
        "deg off (this arm's orientation follows its position)",
        closest * 180.0 / std::numbers::pi);
  }
  return result;
}

}  // namespace armkin
