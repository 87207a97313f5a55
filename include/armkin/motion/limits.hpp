#pragma once
// Speed, acceleration and jerk limits of the joints, for planning motions over time.
#include <Eigen/Core>

#include "armkin/model.hpp"

namespace armkin {

/// Limits per degree of freedom, in q order (rad or m per s, s^2, s^3). Each > 0; +inf for none.
struct JointMotionLimits {
  Eigen::VectorXd velocity;      ///< rad/s or m/s
  Eigen::VectorXd acceleration;  ///< rad/s^2 or m/s^2
  Eigen::VectorXd jerk;          ///< rad/s^3 or m/s^3

  /// The same three limits for every one of `dof` joints.
  static JointMotionLimits uniform(int dof, double velocity, double acceleration, double jerk);
};

/// Speed used where the model gives none: 1 rad/s (revolute, continuous), 0.5 m/s (prismatic).
inline constexpr double kDefaultAngularSpeed = 1.0;
inline constexpr double kDefaultLinearSpeed = 0.5;
/// Default acceleration and jerk, as multiples of the speed limit: full speed in 0.25 s + 0.1 s.
inline constexpr double kDefaultAccelerationPerSpeed = 5.0;  // 1/s
inline constexpr double kDefaultJerkPerSpeed = 50.0;         // 1/s^2

/// Speed limits `velocity` (one per dof, rad/s or m/s, e.g. urdf_velocity_limits_file; empty or
/// +inf entries: kDefault*Speed by joint type) with acceleration = kDefaultAccelerationPerSpeed *
/// speed and jerk = kDefaultJerkPerSpeed * speed. Throws Error when velocity has another size.
JointMotionLimits default_motion_limits(const Model& model, const Eigen::VectorXd& velocity = {});

}  // namespace armkin
