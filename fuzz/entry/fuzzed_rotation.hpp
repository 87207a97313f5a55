#pragma once
// A fuzzed 3 x 3 matrix for IK targets: the identity, a unit quaternion's rotation, a rotation of a
// special angle (0, pi, tiny) about a fuzzed axis, or anything (not a rotation, NaN, huge).
#include <Eigen/Geometry>
#include <numbers>

#include "../fuzz_input.hpp"

namespace armkin::fuzz {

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

}  // namespace armkin::fuzz
