#pragma once
// Locked joints: a chain with some joints held at given values, as a smaller model whose IK may
// have a closed form (a 7-DoF arm with one joint locked is a 6R arm). IkSolverOptions::locks.
#include <Eigen/Core>
#include <span>
#include <string_view>
#include <vector>

#include "armkin/model.hpp"

namespace armkin {

/// One joint held at a value during IK.
struct JointLock {
  int joint = -1;      ///< index into Model::joints(): a moving, non-mimic joint
  double value = 0.0;  ///< rad (revolute, continuous) or m (prismatic), within the joint's limits
};

/// The lock of the joint named `name` at `value` (rad or m). Throws Error for an unknown name,
/// listing the joints that can be locked (the moving, non-mimic ones).
JointLock lock_joint(const Model& model, std::string_view name, double value);

/// A model with joints locked: each locked joint, and every mimic joint that follows one, turned
/// into a fixed joint whose origin includes its motion at the value. Frames and joints keep their
/// indices and names; q shrinks to the joints that still move.
struct LockedModel {
  Model model;                ///< the reduced model
  std::vector<int> full_dof;  ///< for each entry of model's q, its index in the full model's q
  Eigen::VectorXd full_q;     ///< full-model q with the locked values in place (others 0)
};

/// Builds the reduced model. Throws Error naming the joint for: an index out of range, a fixed or
/// mimic joint, a value that is not finite or lies outside the joint's limits, a joint locked
/// twice, or no moving joint left in the model.
LockedModel lock_joints(const Model& model, std::span<const JointLock> locks);

/// Full-model q from reduced q (size locked.model.dof()) into `full_q` (resized; the locked
/// values in place).
void expand_locked_q(const LockedModel& locked, const Eigen::VectorXd& reduced_q,
                     Eigen::VectorXd& full_q);
/// Reduced q from full-model q (size of the full model's q) into `reduced_q` (resized).
void reduce_locked_q(const LockedModel& locked, const Eigen::VectorXd& full_q,
                     Eigen::VectorXd& reduced_q);

}  // namespace armkin
