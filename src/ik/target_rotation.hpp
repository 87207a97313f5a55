#pragma once
// The check every IK solver makes of a pose target's rotation: orthonormal within 1e-6 (max
// |R^T R - I|) and proper (det > 0), else the target is invalid_input with this message.
// Internal to armkin.
#include <fmt/format.h>

#include <Eigen/Core>
#include <string>

namespace armkin::detail {

/// Largest max |R^T R - I| of a rotation an IK target may have.
inline constexpr double kTargetRotationTolerance = 1e-6;

/// Empty when R is a rotation within the tolerance, else the sentence that says it is not;
/// `orthonormality` gets max |R^T R - I|.
inline std::string target_rotation_problem(const Eigen::Matrix3d& R, double& orthonormality) {
  orthonormality = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const double det = R.determinant();
  if (orthonormality <= kTargetRotationTolerance && det > 0.0) return {};
  return fmt::format(
      "IK target: the rotation is not a rotation (|R^T R - I| = {:.3g}, det = {:.6g})",
      orthonormality, det);
}

}  // namespace armkin::detail
