#include "joint_plan.hpp"

#include <fmt/format.h>

#include "armkin/error.hpp"
#include "armkin/io/urdf_limits.hpp"
#include "armkin/kinematics.hpp"
#include "common.hpp"
#include "output.hpp"

namespace armkin::cli {

namespace {

std::string option_name(OptionStyle style, const char* name) {
  return style == OptionStyle::command_line ? fmt::format("--{}", name) : fmt::format("'{}'", name);
}

/// A limit option (none, one value or one per joint, display units per s^order) into `si`.
void apply_limit(const Model& model, const Units& units, const std::vector<double>& values,
                 const std::string& option, Eigen::VectorXd& si) {
  if (values.empty()) return;
  if (values.size() != 1 && static_cast<int>(values.size()) != model.dof()) {
    throw Error(fmt::format("trajectory: {}: expected 1 value or {} ({}), got {}", option,
                            model.dof(), joint_list_text(model, units), values.size()));
  }
  for (int i = 0; i < model.dof(); ++i) {
    const Joint& joint = dof_joint(model, i);
    const double v = values.size() == 1 ? values[0] : values[static_cast<size_t>(i)];
    if (!(v > 0.0)) {
      throw Error(fmt::format("trajectory: {} of joint '{}' is {}, expected a value > 0", option,
                              joint.name, v));
    }
    si[i] = units.joint_to_si(joint, v);
  }
}

}  // namespace

Eigen::VectorXd model_speed_limits(const RobotOptions& robot, const Model& model) {
  return robot.urdf.empty() ? Eigen::VectorXd() : urdf_velocity_limits_file(robot.urdf, model);
}

JointMotionLimits joint_plan_limits(const Model& model, const Units& units,
                                    const Eigen::VectorXd& model_speed,
                                    const JointPlanOptions& options) {
  JointMotionLimits limits = default_motion_limits(model, model_speed);
  if (!options.vel.empty()) {  // the derived defaults follow a given speed
    apply_limit(model, units, options.vel, option_name(options.style, "vel"), limits.velocity);
    limits = default_motion_limits(model, limits.velocity);
  }
  apply_limit(model, units, options.acc, option_name(options.style, "acc"), limits.acceleration);
  apply_limit(model, units, options.jerk, option_name(options.style, "jerk"), limits.jerk);
  return limits;
}

JointTrajectory plan_joint_trajectory(const Model& model, const Units& units,
                                      std::span<const Eigen::VectorXd> waypoints,
                                      const JointMotionLimits& limits,
                                      const JointPlanOptions& options) {
  for (size_t k = 0; k < waypoints.size(); ++k) {  // in display units, before the library's check
    for (const LimitViolation& v : limit_violations(model, waypoints[k])) {
      const Joint& joint = dof_joint(model, v.dof);
      throw Error(fmt::format(
          "trajectory: waypoint {}: joint '{}' = {} {} is outside its limits {}", k, joint.name,
          fixed(units.joint_from_si(joint, v.value), units.joint_decimals(joint, 4)),
          units.joint_unit(joint), limits_text(joint, units)));
    }
  }
  JointTrajectoryOptions plan;
  plan.profile = parse_trajectory_profile(options.profile);
  plan.duration = options.duration;
  return JointTrajectory::plan(waypoints, limits, plan, &model);
}

}  // namespace armkin::cli
