// The seed homework in a few lines: FK of Question 1's configurations, then IK back.
#include <cstdio>
#include <numbers>

#include "armkin/ik/rrp.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/robots/rrp.hpp"

int main() {
  constexpr double deg = std::numbers::pi / 180.0;
  const armkin::RrpParameters parameters;  // L1 = 0.31 m, L2 = 0.30 m, limits as documented
  const armkin::Model model = armkin::make_rrp_model(parameters);
  armkin::Data data(model);
  const armkin::RrpIk ik(parameters);

  const double configurations[3][3] = {{130, 10, 20}, {30, 50, 80}, {90, 20, 250}};
  for (const auto& c : configurations) {
    const Eigen::Vector3d q(c[0] * deg, c[1] * deg, c[2] * 1e-3);  // rad, rad, m
    armkin::forward_kinematics(model, data, q);
    const Eigen::Vector3d p_base_tool = data.T_root_frame[model.tool_frame()].translation();

    const armkin::IkResult result = ik.solve(p_base_tool);
    if (!result.ok()) {
      std::printf("IK failed: %s\n", result.message.c_str());
      return 1;
    }
    const Eigen::VectorXd& back = result.solutions.front().q;
    std::printf(
        "q = (%.3f deg, %.3f deg, %.3f mm) -> p = (%.4f, %.4f, %.4f) mm -> "
        "q = (%.3f deg, %.3f deg, %.3f mm), residual %.1e mm\n",
        c[0], c[1], c[2], p_base_tool.x() * 1e3, p_base_tool.y() * 1e3, p_base_tool.z() * 1e3,
        back[0] / deg, back[1] / deg, back[2] * 1e3, result.solutions.front().position_error * 1e3);
    if ((back - q).norm() > 1e-9) return 1;
  }
  return 0;
}
