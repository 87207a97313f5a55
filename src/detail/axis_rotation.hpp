#pragma once
// The rotation of a revolute joint about its unit axis, from the sine and cosine of its angle.
// Internal to armkin.
#include <Eigen/Core>

namespace armkin::detail {

/// Rodrigues: Rot(u, angle) = c I + s [u]x + (1 - c) u u^T, for a unit axis u.
inline Eigen::Matrix3d axis_rotation(const Eigen::Vector3d& u, double s, double c) {
  Eigen::Matrix3d rot = (1.0 - c) * (u * u.transpose());
  rot.diagonal().array() += c;
  rot(0, 1) -= s * u.z();
  rot(1, 0) += s * u.z();
  rot(0, 2) += s * u.y();
  rot(2, 0) -= s * u.y();
  rot(1, 2) -= s * u.x();
  rot(2, 1) += s * u.x();
  return rot;
}

}  // namespace armkin::detail
