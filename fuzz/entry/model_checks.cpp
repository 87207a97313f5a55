// Invariants of loaded models, for the loader fuzz targets.
#include "model_checks.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "../fuzz_targets.hpp"
#include "armkin/data.hpp"
#include "armkin/error.hpp"
#include "armkin/ik/numeric.hpp"
#include "armkin/ik/rrp.hpp"
#include "armkin/kinematics.hpp"
#include "ik_checks.hpp"

namespace armkin::fuzz {

void check_model(const Model& model, bool numeric) {
  const auto& joints = model.joints();
  const auto& frames = model.frames();
  expect(frames.size() == joints.size() + 1, "frames != joints + 1");
  int dof = 0;
  for (size_t j = 0; j < joints.size(); ++j) {
    const Joint& joint = joints[j];
    const std::string where = fmt::format("joint '{}'", joint.name);
    expect(joint.child_frame == static_cast<int>(j) + 1, where + ": child frame out of order");
    expect(joint.parent_frame >= 0 && joint.parent_frame < joint.child_frame,
           where + ": parent frame not before the child");
    expect(joint.origin.matrix().allFinite(), where + ": a non-finite origin");
    expect(!std::isnan(joint.lower) && !std::isnan(joint.upper) && joint.lower <= joint.upper,
           where + ": NaN or unordered limits");
    if (joint.moves()) {
      expect(joint.axis.allFinite() && std::abs(joint.axis.norm() - 1.0) < 1e-9,
             where + ": the axis is not a unit vector");
    }
    if (joint.moves() && !joint.mimic) {
      expect(joint.q_index == dof++, where + ": q index out of order");
    }
    if (joint.mimic) {
      expect(std::isfinite(joint.mimic->multiplier) && std::isfinite(joint.mimic->offset),
             where + ": a non-finite mimic map");
      const Joint& source = joints[static_cast<size_t>(joint.mimic->source_joint)];
      expect(source.moves() && !source.mimic, where + ": mimics a fixed or mimic joint");
    }
  }
  expect(dof == model.dof(), "dof() disagrees with the joints");
  if (model.dof() == 0) return;

  // A configuration within the limits: mid-limits, 0 for unbounded joints.
  Eigen::VectorXd q(model.dof());
  const Eigen::VectorXd lo = model.lower_limits(), hi = model.upper_limits();
  for (int i = 0; i < model.dof(); ++i) {
    q[i] = std::isfinite(lo[i]) && std::isfinite(hi[i]) ? 0.5 * lo[i] + 0.5 * hi[i]
           : std::isfinite(lo[i])                       ? lo[i]
           : std::isfinite(hi[i])                       ? hi[i]
                                                        : 0.0;
  }
  Data data(model);
  forward_kinematics(model, data, q);
  const int tool = model.tool_frame();
  const Eigen::Isometry3d T_root_tool = data.T_root_frame[static_cast<size_t>(tool)];
  if (!T_root_tool.matrix().allFinite()) return;  // an arm metres beyond 1e300: nothing to solve

  if (const auto structure = detect_rrp(model, tool)) {
    std::optional<RrpIk> rrp;
    try {
      rrp.emplace(*structure);
    } catch (const Error& e) {
      expect(false, fmt::format("detect_rrp found an arm RrpIk refuses: {}", e.what()));
    }
    const Eigen::Vector3d target = T_root_tool.translation();
    const IkResult r = rrp->solve(target, Eigen::Vector3d(q[0], q[1], q[2]));
    check_rrp_result(*rrp, r, target);
    // The arm reaches this point within its limits, so the closed form must solve it.
    expect(r.ok(), fmt::format("the RRP closed form answers {} for the tool position at "
                               "mid-limits: {}",
                               to_string(r.status), r.message));
  }

  if (!numeric) return;
  std::optional<NumericIk> ik;
  NumericIkOptions options;
  options.max_iterations = 60;
  options.max_restarts = 2;
  try {
    ik.emplace(model, tool, options);
  } catch (const Error&) {
    return;  // no moving joint on the chain to the tool
  }
  const IkTarget target = IkTarget::pose(T_root_tool);
  const IkResult r = ik->solve(target, &q);
  check_numeric_result(*ik, r, target);
}

}  // namespace armkin::fuzz
