#pragma once
// How far each candidate branch of a closed form is from the target pose, on the exact product
// of exponentials: four branches at a time in vector lanes (the check a solve spends most of its
// time on when done one joint angle at a time). Internal to armkin.
#include <Eigen/Geometry>

namespace armkin::detail {

/// The chain as the kernel reads it: unit axes h and points p of the six joints (root frame, m),
/// T_root_tip at q = 0.
struct ResidualChain {
  const Eigen::Vector3d* h = nullptr;
  const Eigen::Vector3d* p = nullptr;
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
};

/// Most branches checked in one call.
inline constexpr int kMaxResidualBranches = 16;

/// Position (m) and orientation (rad) residuals against T of `count` (<= 16) branches, c[b][0..5]
/// and s[b][0..5] the cosines and sines of their joint values.
void branch_residuals(const ResidualChain& chain, const double (*c)[6], const double (*s)[6],
                      int count, const Eigen::Isometry3d& T, double* position_m,
                      double* orientation_rad);

}  // namespace armkin::detail
