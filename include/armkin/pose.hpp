#pragma once
// Rotation representations: roll-pitch-yaw and unit quaternions.
#include <Eigen/Geometry>
#include <optional>

namespace armkin {

/// Roll, pitch, yaw (rad) of R, with R = Rz(yaw) * Ry(pitch) * Rx(roll): fixed axes x, y, z, as in
/// URDF. Pitch is in [-pi/2, pi/2]; at pitch = +-pi/2 (gimbal lock) yaw is 0 and roll takes it all.
Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& R);

/// R = Rz(yaw) * Ry(pitch) * Rx(roll) for rpy = (roll, pitch, yaw) in rad.
Eigen::Matrix3d rotation_from_rpy(const Eigen::Vector3d& rpy);

/// Unit quaternion of R with w >= 0 (one of the two that represent R, always the same one).
Eigen::Quaterniond quaternion_from_rotation(const Eigen::Matrix3d& R);

/// The unit quaternion of components x, y, z, w at any non-zero finite scale (1e-300 and 1e300
/// included: scaled by the largest component before normalising), or nullopt for a zero or
/// non-finite one.
std::optional<Eigen::Quaterniond> unit_quaternion(double x, double y, double z, double w);

/// Angle (rad, in [0, pi]) of the rotation that takes A to B.
double rotation_distance(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B);

}  // namespace armkin
