#pragma once
// Joint-space trajectories from the options of `armkin trajectory` (display units; a limit as one
// value or one per joint), planned by the library: shared by the command and the viewer's
// POST /api/trajectory, so that both plan the same motion from the same options.
#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "armkin/model.hpp"
#include "armkin/motion/joint_trajectory.hpp"
#include "armkin/motion/limits.hpp"
#include "robot_options.hpp"
#include "units.hpp"

namespace armkin::cli {

/// The speed limits the model gives, per degree of freedom (rad/s, m/s): its URDF's
/// <limit velocity> when it comes from a URDF, else empty (default_motion_limits's defaults).
Eigen::VectorXd model_speed_limits(const RobotOptions& robot, const Model& model);

/// How options are named in messages: "--vel" on the command line, "'vel'" in a JSON request.
enum class OptionStyle { command_line, json };

/// The options of a joint-space trajectory, as `armkin trajectory` takes them.
struct JointPlanOptions {
  std::string profile = "jerk";  ///< jerk, trapezoid or quintic
  double duration = 0.0;         ///< quintic: total time, s; 0: the shortest within the limits
  /// Speed, acceleration and jerk limits in display units per s, s^2, s^3: none (the defaults),
  /// one for every joint, or one per joint.
  std::vector<double> vel, acc, jerk;
  OptionStyle style = OptionStyle::command_line;  ///< how messages name the options
};

/// The motion limits: `model_speed` (model_speed_limits), then vel (the default acceleration and
/// jerk follow it), acc and jerk. Throws Error naming the option and the joint for a wrong count
/// or a value not > 0.
JointMotionLimits joint_plan_limits(const Model& model, const Units& units,
                                    const Eigen::VectorXd& model_speed,
                                    const JointPlanOptions& options);

/// Plans through `waypoints` (rad, m; the first is the start) under `limits`. Throws Error naming
/// the waypoint, the joint and its limits in display units for a waypoint outside the joint
/// limits, an unknown profile, or the library's Error.
JointTrajectory plan_joint_trajectory(const Model& model, const Units& units,
                                      std::span<const Eigen::VectorXd> waypoints,
                                      const JointMotionLimits& limits,
                                      const JointPlanOptions& options);

}  // namespace armkin::cli
