#pragma once
// Data: the per-thread workspace of one Model, with every placement preallocated.
#include <Eigen/Geometry>
#include <vector>

#include "armkin/model.hpp"

namespace armkin {

/// Workspace for the algorithms on one model. Build one per thread; algorithms fill it in place.
struct Data {
  explicit Data(const Model& model);

  /// Pose of every frame in the root frame (T_root_frame), filled by forward_kinematics.
  std::vector<Eigen::Isometry3d> T_root_frame;
  /// Value of every joint (rad or m), mimic joints included, fixed joints 0.
  Eigen::VectorXd joint_values;
  /// Scratch of forward_kinematics for models of more than 16 joints (smaller ones keep theirs
  /// on the stack): sin and cos of every joint value.
  Eigen::VectorXd joint_sin, joint_cos;
};

}  // namespace armkin
