#include "armkin/pose.hpp"

#include <algorithm>
#include <cmath>

namespace armkin {

Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& R) {
  const double cos_pitch = std::hypot(R(0, 0), R(1, 0));
  const double pitch = std::atan2(-R(2, 0), cos_pitch);
  if (cos_pitch < 1e-12) {
    // Gimbal lock: only roll - yaw (pitch = +pi/2) or roll + yaw (pitch = -pi/2) is defined.
    const double roll = std::atan2(-R(1, 2), R(1, 1));
    return {roll, pitch, 0.0};
  }
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

Eigen::Matrix3d rotation_from_rpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Quaterniond quaternion_from_rotation(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return q;
}

double rotation_distance(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Eigen::AngleAxisd(A.transpose() * B).angle();
}

std::optional<Eigen::Quaterniond> unit_quaternion(double x, double y, double z, double w) {
  const double largest = std::max({std::abs(x), std::abs(y), std::abs(z), std::abs(w)});
  if (!(largest > 0.0) || !std::isfinite(largest)) return std::nullopt;
  Eigen::Quaterniond q(w / largest, x / largest, y / largest, z / largest);  // each in [-1, 1]
  q.normalize();
  return q;
}

}  // namespace armkin
