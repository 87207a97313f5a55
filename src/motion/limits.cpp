// Default joint motion limits from a model.
#include "armkin/motion/limits.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "armkin/error.hpp"

namespace armkin {

JointMotionLimits JointMotionLimits::uniform(int dof, double velocity, double acceleration,
                                             double jerk) {
  return {Eigen::VectorXd::Constant(dof, velocity), Eigen::VectorXd::Constant(dof, acceleration),
          Eigen::VectorXd::Constant(dof, jerk)};
}

JointMotionLimits default_motion_limits(const Model& model, const Eigen::VectorXd& velocity) {
  if (velocity.size() != 0 && velocity.size() != model.dof()) {
    throw Error(fmt::format("motion limits: {} speed limits given, expected {} (model '{}')",
                            velocity.size(), model.dof(), model.name()));
  }
  JointMotionLimits limits;
  limits.velocity = velocity.size() == 0 ? Eigen::VectorXd::Constant(
                                               model.dof(), std::numeric_limits<double>::infinity())
                                         : velocity;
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
