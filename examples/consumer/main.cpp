// Uses armkin as an installed library (find_package(armkin)): FK and closed-form IK of the RRP
// arm, then FK and numerical IK of a URDF arm given on the command line.
//   consumer [URDF_FILE [TIP_LINK]]     prints what it computed; exit status 0 when all agree
#include <armkin/data.hpp>
#include <armkin/error.hpp>
#include <armkin/ik/numeric.hpp>
#include <armkin/ik/rrp.hpp>
#include <armkin/io/urdf.hpp>
#include <armkin/kinematics.hpp>
#include <armkin/robots/rrp.hpp>
#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  try {
    // The RRP arm: FK of the homework's configuration, then IK back to it.
    const armkin::RrpParameters p;
    const armkin::Model rrp = armkin::make_rrp_model(p);
    armkin::Data data(rrp);
    const Eigen::Vector3d q_rrp(2.2689, 0.1745, 0.020);  // rad, rad, m
    armkin::forward_kinematics(rrp, data, q_rrp);
    const Eigen::Vector3d p_base_tool_m = data.T_root_frame[rrp.tool_frame()].translation();
    const armkin::IkResult r = armkin::RrpIk(p).solve(p_base_tool_m);
    if (!r.ok() || (r.solutions.front().q - q_rrp).norm() > 1e-9) {
      std::fprintf(stderr, "consumer: RRP IK did not return the configuration FK started from\n");
      return 1;
    }
    std::printf("rrp: tool at %.4f %.4f %.4f m, IK back to q within 1e-9\n", p_base_tool_m.x(),
                p_base_tool_m.y(), p_base_tool_m.z());
    if (argc < 2) return 0;

    // A URDF arm (urdfdom inside libarmkin): FK of a configuration, numerical IK of its pose.
    const std::string tip = argc > 2 ? argv[2] : "tool0";
    const armkin::Model arm = armkin::load_urdf_file(argv[1], {.base = "", .tip = tip});
    armkin::Data arm_data(arm);
    const Eigen::VectorXd q = Eigen::VectorXd::Constant(arm.dof(), 0.3);
    armkin::forward_kinematics(arm, arm_data, q);
    const Eigen::Isometry3d T_root_tip = arm_data.T_root_frame[arm.tool_frame()];
    armkin::NumericIk ik(arm, arm.tool_frame());
    const armkin::IkResult s = ik.solve(armkin::IkTarget::pose(T_root_tip));
    if (!s.ok()) {
      std::fprintf(stderr, "consumer: numerical IK of a reachable pose failed\n");
      return 1;
    }
    armkin::forward_kinematics(arm, arm_data, s.solutions.front().q);
    const double error_m =
        (arm_data.T_root_frame[arm.tool_frame()].translation() - T_root_tip.translation()).norm();
    std::printf("%s: %d joints, tip '%s' reached again within %.1e m\n", argv[1], arm.dof(),
                tip.c_str(), error_m);
    return error_m < 1e-6 ? 0 : 1;
  } catch (const armkin::Error& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 2;
  }
}
