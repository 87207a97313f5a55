#include "subproblems.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "scalar_math.hpp"

namespace armkin::detail {

Angles subproblem1(const Eigen::Vector3d& k, const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                   double tolerance) {
  Angles out;
  const Eigen::Vector3d p_perp = p - k.dot(p) * k;
  const Eigen::Vector3d q_perp = q - k.dot(q) * k;
  const double np = p_perp.norm(), nq = q_perp.norm();
  if (np <= 1e-14 * std::max(1.0, p.norm())) return out;  // p on the axis: theta is free
  out.theta[0] = atan2_fast(k.dot(p_perp.cross(q_perp)), p_perp.dot(q_perp));
  out.count = 1;
  out.gap = hypot_fast(np - nq, k.dot(p) - k.dot(q));
  out.exact = out.gap <= tolerance * std::max(1.0, std::max(np, nq));
  return out;
}

Angles subproblem4(const Eigen::Vector3d& h, const Eigen::Vector3d& k, const Eigen::Vector3d& p,
                   double d) {
  // h^T R p = A cos(theta) + B sin(theta) + C.
  const Eigen::Vector3d kxp = k.cross(p);
  const double A = -h.dot(k.cross(kxp));  // h^T (p - (k^T p) k)
  const double B = h.dot(kxp);
  const double C = h.dot(k) * k.dot(p);
  const double r = hypot_fast(A, B);
  Angles out;
  const double phi = atan2_fast(B, A);
  const double rhs = d - C;
  if (r <= 1e-9) {  // h^T R p does not depend on theta (to 1e-9: Newton polishes the rest)
    out.count = 0;
    out.exact = std::abs(rhs) <= 1e-9;
    out.gap = std::abs(rhs);
    return out;
  }
  const double c = rhs / r;
  if (c >= 1.0 || c <= -1.0) {
    out.theta[0] = c >= 1.0 ? phi : phi + std::numbers::pi;
    out.count = 1;
    out.gap = std::abs(rhs) - r;
    out.exact = out.gap <= 1e-12 * std::max(1.0, r);
    return out;
  }
  const double a = std::acos(c);
  out.theta[0] = phi + a;
  out.theta[1] = phi - a;
  out.count = 2;
  return out;
}

Angles subproblem3(const Eigen::Vector3d& k, const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                   double delta) {
  // |R p - q|^2 = |p|^2 + |q|^2 - 2 q^T R p.
  Angles out = subproblem4(q, k, p, 0.5 * (p.squaredNorm() + q.squaredNorm() - delta * delta));
  if (!out.exact) {
    // The gap as a distance: that of the closest angle (any angle when it does not matter).
    const double dist = (Eigen::AngleAxisd(out.count ? out.theta[0] : 0.0, k) * p - q).norm();
    out.gap = std::abs(dist - delta);
  }
  return out;
}

AnglePairs subproblem2(const Eigen::Vector3d& k1, const Eigen::Vector3d& k2,
                       const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
  AnglePairs out;
  const double k12 = k1.dot(k2);
  const Eigen::Vector3d n = k1.cross(k2);
  const double n2 = n.squaredNorm();
  if (n2 <= 1e-24) return out;  // parallel axes: not this subproblem
  const double alpha = k1.dot(p), beta = k2.dot(q);
  const double a = (alpha - k12 * beta) / (1.0 - k12 * k12);
  const double b = (beta - k12 * alpha) / (1.0 - k12 * k12);
  const double r2 = 0.5 * (p.squaredNorm() + q.squaredNorm());
  double c2 = (r2 - a * a - b * b - 2.0 * a * b * k12) / n2;
  const double scale = std::max(1e-300, r2);
  out.gap = std::abs(p.norm() - q.norm());
  if (c2 < 0.0) {
    out.gap = std::max(out.gap, std::sqrt(-c2 * n2));
    c2 = 0.0;
  }
  out.exact = out.gap <= 1e-9 * std::sqrt(scale);
  const double c = std::sqrt(c2);
  const int branches = c > 1e-12 * std::sqrt(scale) ? 2 : 1;
  // theta about k taking p to x: the angle between their parts across k (atan2 needs no norms;
  // 0 when p lies on the axis, as subproblem 1's free case here).
  auto angle = [](const Eigen::Vector3d& k, const Eigen::Vector3d& from,
                  const Eigen::Vector3d& to) {
    return atan2_fast(k.dot(from.cross(to)), from.dot(to) - k.dot(from) * k.dot(to));
  };
  for (int i = 0; i < branches; ++i) {
    const Eigen::Vector3d x = a * k1 + b * k2 + (i == 0 ? c : -c) * n;
    out.first.theta[i] = angle(k1, p, x);
    out.second.theta[i] = angle(k2, q, x);
  }
  out.count = branches;
  out.first.count = out.second.count = branches;
  return out;
}

}  // namespace armkin::detail
