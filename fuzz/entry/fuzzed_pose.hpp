#pragma once
// IK targets for the fuzz targets: a fuzzed 3 x 3 matrix, and the tool pose of a configuration.
#include <Eigen/Geometry>
#include <numbers>

#include "../fuzz_input.hpp"
#include "armkin/data.hpp"
#include "armkin/kinematics.hpp"

namespace armkin::fuzz {

/// The identity, a unit quaternion's rotation, a rotation of a special angle (0, pi, tiny) about a
/// fuzzed axis, or anything (not a rotation, NaN, huge).
inline Eigen::Matrix3d fuzzed_rotation(FuzzInput& in) {
  switch (in.integer(0, 3)) {
    case 0:
      return Eigen::Matrix3d::Identity();
    case 1: {  // a unit quaternion
      Eigen::Quaterniond q(in.uniform(-1, 1), in.uniform(-1, 1), in.uniform(-1, 1),
                           in.uniform(-1, 1));
      if (q.norm() < 1e-6) return Eigen::Matrix3d::Identity();
      return q.normalized().toRotationMatrix();
    }
    case 2: {  // a rotation of a special angle (0, pi, tiny) about a fuzzed axis
      Eigen::Vector3d axis(in.uniform(-1, 1), in.uniform(-1, 1), in.uniform(-1, 1));
      if (axis.norm() < 1e-6) axis = Eigen::Vector3d::UnitZ();
      return Eigen::AngleAxisd(in.any_double(std::numbers::pi), axis.normalized())
          .toRotationMatrix();
    }
    default: {  // anything: not a rotation, NaN, huge
      Eigen::Matrix3d R;
      for (int i = 0; i < 9; ++i) R(i / 3, i % 3) = in.any_double(i % 4 == 0 ? 1.0 : 0.0);
      return R;
    }
  }
}

/// T := the pose of the model's tool frame at q; false (T untouched) when q is not finite.
inline bool tool_pose(const Model& model, const Eigen::VectorXd& q, Eigen::Isometry3d& T) {
  if (!q.allFinite()) return false;
  Data data(model);
  forward_kinematics(model, data, q);
  T = data.T_root_frame[static_cast<size_t>(model.tool_frame())];
  return true;
}

}  // namespace armkin::fuzz
