#include "subproblems.hpp"

#include <algorithm>
#include <cmath>

namespace armkin::detail {

Angles subproblem1(const Eigen::Vector3d& k, const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                   double tolerance) {
  Angles out;
  const Eigen::Vector3d p_perp = p - k.dot(p) * k;
  const Eigen::Vector3d q_perp = q - k.dot(q) * k;
  const double np = p_perp.norm(), nq = q_perp.norm();
  if (np <= 1e-14 * std::max(1.0, p.norm())) return out;  // p on the axis: theta is free
  unit_angle(k.dot(p_perp.cross(q_perp)), p_perp.dot(q_perp), out.c[0], out.s[0]);
  out.count = 1;
  out.gap = hypot_fast(np - nq, k.dot(p) - k.dot(q));
  out.exact = out.gap <= tolerance * std::max(1.0, std::max(np, nq));
  return out;
}

Angles subproblem1_angle(const Eigen::Vector3d& k, const Eigen::Vector3d& p,
                         const Eigen::Vector3d& q) {
  Angles out;
  const Eigen::Vector3d p_perp = p - k.dot(p) * k;
  if (p_perp.squaredNorm() <= 1e-28 * std::max(1.0, p.squaredNorm())) return out;
  // The parts of p and q across k: their cross product along k is k^T (p x q), their dot
  // product p_perp^T q.
  unit_angle(k.dot(p.cross(q)), p_perp.dot(q), out.c[0], out.s[0]);
  out.count = 1;
  return out;
}

Angles subproblem4(const Eigen::Vector3d& h, const Eigen::Vector3d& k, const Eigen::Vector3d& p,
                   double d) {
  // h^T R p = A cos(theta) + B sin(theta) + C = r cos(theta - phi) + C.
  const auto [A, B, C] = subproblem4_terms(h, k, p);
  const double r = hypot_fast(A, B);
  Angles out;
  const double rhs = d - C;
  if (r <= 1e-9) {  // h^T R p does not depend on theta (to 1e-9: Newton polishes the rest)
    out.count = 0;
    out.exact = std::abs(rhs) <= 1e-9;
    out.gap = std::abs(rhs);
    return out;
  }
  const double c_phi = A / r, s_phi = B / r;
  const double c = rhs / r;
  if (c >= 1.0 || c <= -1.0) {  // the closest: phi, or phi + pi
    const double sign = c >= 1.0 ? 1.0 : -1.0;
    out.c[0] = sign * c_phi;
    out.s[0] = sign * s_phi;
    out.count = 1;
    out.gap = std::abs(rhs) - r;
    out.exact = out.gap <= 1e-12 * std::max(1.0, r);
    return out;
  }
  // theta = phi +- a, cos a = c, sin a >= 0.
  const double s_a = std::sqrt((1.0 - c) * (1.0 + c));
  out.c[0] = c_phi * c - s_phi * s_a;
  out.s[0] = s_phi * c + c_phi * s_a;
  out.c[1] = c_phi * c + s_phi * s_a;
  out.s[1] = s_phi * c - c_phi * s_a;
  out.count = 2;
  return out;
}

Angles subproblem3(const Eigen::Vector3d& k, const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                   double delta) {
  // |R p - q|^2 = |p|^2 + |q|^2 - 2 q^T R p.
  Angles out = subproblem4(q, k, p, 0.5 * (p.squaredNorm() + q.squaredNorm() - delta * delta));
  if (!out.exact) {
    // The gap as a distance: that of the closest angle (root 0 is the identity when none).
    const double dist = (rotate(k, out.c[0], out.s[0], p) - q).norm();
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
  out.exact = out.gap <= kSubproblem2Exact * std::sqrt(scale);
  const double c = std::sqrt(c2);
  const int branches = c > 1e-12 * std::sqrt(scale) ? 2 : 1;
  // theta about k taking p to x: the angle between their parts across k (0 when p lies on the
  // axis, as subproblem 1's free case here).
  auto set = [](Angles& roots, int i, const Eigen::Vector3d& k, const Eigen::Vector3d& from,
                const Eigen::Vector3d& to) {
    unit_angle(k.dot(from.cross(to)), from.dot(to) - k.dot(from) * k.dot(to), roots.c[i],
               roots.s[i]);
  };
  for (int i = 0; i < branches; ++i) {
    const Eigen::Vector3d x = a * k1 + b * k2 + (i == 0 ? c : -c) * n;
    set(out.first, i, k1, p, x);
    set(out.second, i, k2, q, x);
  }
  out.count = branches;
  out.first.count = out.second.count = branches;
  return out;
}

}  // namespace armkin::detail
