#pragma once
// The circle through three points, for tests of Cartesian arcs: the point of their plane
// equidistant from all three (a linear system, independent of the planner's formula).
#include <Eigen/Dense>

namespace armkin::testing {

struct Circle {
  Eigen::Vector3d center, normal;  ///< normal: unit, turning from the first point to the second
  double radius;
};

inline Circle circle_through(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
  Eigen::Matrix3d M;
  M.row(0) = 2.0 * (b - a).transpose();
  M.row(1) = 2.0 * (c - a).transpose();
  M.row(2) = n.transpose();
  const Eigen::Vector3d rhs(b.squaredNorm() - a.squaredNorm(), c.squaredNorm() - a.squaredNorm(),
                            n.dot(a));
  const Eigen::Vector3d center = M.partialPivLu().solve(rhs);
  return {center, n, (a - center).norm()};
}

}  // namespace armkin::testing
