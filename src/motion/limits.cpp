// Default joint motion limits from a model.
#include "armkin/motion/limits.hpp"

#include <cmath>

namespace armkin {

JointMotionLimits JointMotionLimits::uniform(int dof, double velocity, double acceleration,
                                             double jerk) {
  return {Eigen::VectorXd::Constant(dof, velocity), Eigen::VectorXd::Constant(dof, acceleration),
          Eigen::VectorXd::Constant(dof, jerk)};
}

JointMotionLimits default_motion_limits(const Model& model) {
  JointMotionLimits limits;
  limits.velocity = model.velocity_limits();
  for (int i = 0; i < model.dof(); ++i) {
    if (std::isinf(limits.velocity[i])) {
      const bool linear =
          model.joints()[static_cast<size_t>(model.dof_joint(i))].type == JointType::prismatic;
      limits.velocity[i] = linear ? kDefaultLinearSpeed : kDefaultAngularSpeed;
    }
  }
  limits.acceleration = kDefaultAccelerationPerSpeed * limits.velocity;
  limits.jerk = kDefaultJerkPerSpeed * limits.velocity;
  return limits;
}

}  // namespace armkin
