#pragma once
// The Paden-Kahan subproblems: the geometric pieces a closed-form 6R solution is made of. Every
// rotation R(k, theta) is about a unit axis k through the origin (right-handed, rad). Each
// returns its solutions (0, 1 or 2) as the cosine and sine of each angle (a closed form turns
// vectors by them; the angles, one atan2 each, are taken once at the end) and whether they are
// exact; without an exact solution it gives the least-squares one and says how far from exact it
// is. Nothing allocates.
#include <Eigen/Geometry>

#include "scalar_math.hpp"

namespace armkin::detail {

/// Up to two angles, as unit (cos, sin) pairs, and how exact they are.
struct Angles {
  double c[2] = {1.0, 1.0};  ///< cos theta of each root
  double s[2] = {0.0, 0.0};  ///< sin theta of each root
  int count = 0;             ///< 0: none (singular for subproblem 1), 1 or 2
  bool exact = true;         ///< false: least-squares answer (count 1), `gap` from exact
  double gap = 0.0;  ///< how far the equation is from solvable: m for positions, 1 for units
  /// Root i's angle, rad in [-pi, pi].
  double angle(int i) const { return atan2_fast(s[i], c[i]); }
};

/// Subproblem 1: theta with R(k, theta) p = q. Exact when p and q have the same component along k
/// and the same distance from it (within `tolerance`); else the theta that brings R p closest to
/// q. count 0 when p lies on the axis (every theta is a solution).
Angles subproblem1(const Eigen::Vector3d& k, const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                   double tolerance = 1e-9);

/// Subproblem 1's angle alone (its cosine and sine, count 0 or 1), when the caller needs neither
/// its exactness nor its gap: the closed forms' last joints, whose exactness the residual check
/// decides.
Angles subproblem1_angle(const Eigen::Vector3d& k, const Eigen::Vector3d& p,
                         const Eigen::Vector3d& q);

/// The terms of subproblem 4: h^T R(k, theta) p = A cos theta + B sin theta + C.
struct Subproblem4Terms {
  double A, B, C;
};
inline Subproblem4Terms subproblem4_terms(const Eigen::Vector3d& h, const Eigen::Vector3d& k,
                                          const Eigen::Vector3d& p) {
  const Eigen::Vector3d kxp = k.cross(p);
  return {-h.dot(k.cross(kxp)), h.dot(kxp), h.dot(k) * k.dot(p)};
}

/// Subproblem 3 with k, p and q fixed (a chain's elbow), as subproblem 4 with h = q:
/// |R(k, theta) p - q|^2 = delta2 at theta = phi +- a, cos a = ((pq2 - delta2) / 2 - C) / r
/// (lane::elbow_roots). Only types whose layout is the same for every instruction set.
struct ElbowTerms {
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), q = Eigen::Vector3d::Zero();
  double pq2 = 0.0;                                   ///< |p|^2 + |q|^2
  double C = 0.0, r = 0.0, c_phi = 1.0, s_phi = 0.0;  ///< r = |(A, B)|, (c_phi, s_phi) = (A, B) / r
  bool turns = false;                                 ///< r > 1e-9: the distance depends on theta
};
inline ElbowTerms elbow_terms(const Eigen::Vector3d& k, const Eigen::Vector3d& p,
                              const Eigen::Vector3d& q) {
  ElbowTerms e;
  e.p = p;
  e.q = q;
  e.pq2 = p.squaredNorm() + q.squaredNorm();
  const Subproblem4Terms t = subproblem4_terms(q, k, p);
  e.C = t.C;
  e.r = std::sqrt(t.A * t.A + t.B * t.B);
  e.turns = e.r > 1e-9;
  e.c_phi = e.turns ? t.A / e.r : 1.0;
  e.s_phi = e.turns ? t.B / e.r : 0.0;
  return e;
}

/// Subproblem 4: theta with h^T R(k, theta) p = d. Two solutions (one when they coincide); none
/// exact when |d| is out of reach: then the closest one, gap = the shortfall. count 0 when
/// h^T R p varies by at most 1e-9 with theta (every theta, exact when d matches to 1e-9).
Angles subproblem4(const Eigen::Vector3d& h, const Eigen::Vector3d& k, const Eigen::Vector3d& p,
                   double d);

/// Subproblem 3: theta with |R(k, theta) p - q| = delta (delta >= 0): subproblem 4 in disguise.
Angles subproblem3(const Eigen::Vector3d& k, const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                   double delta);

/// Subproblem 2: (theta1, theta2) with R(k1, theta1) p = R(k2, theta2) q, k1 not parallel to k2.
/// Solution i is root i of `first` and of `second`.
struct AnglePairs {
  Angles first, second;
  int count = 0;
  bool exact = true;
  double gap = 0.0;
};
/// Subproblem 2 is exact when its gap is at most this times the root of its scale (|p|^2 +
/// |q|^2) / 2.
inline constexpr double kSubproblem2Exact = 1e-9;
AnglePairs subproblem2(const Eigen::Vector3d& k1, const Eigen::Vector3d& k2,
                       const Eigen::Vector3d& p, const Eigen::Vector3d& q);

/// The reference of a solve (the seed, or mid-limits): joint values (rad) of the six chain joints,
/// and their cosines and sines for the joints that take the reference's value (rare: computed
/// when asked).
struct Reference {
  double q[6];
  explicit Reference(const double* q_rad) {
    for (int i = 0; i < 6; ++i) q[i] = q_rad[i];
  }
  double c(int i) const {
    double sine, cosine;
    sincos_fast(q[i], sine, cosine);
    return cosine;
  }
  double s(int i) const {
    double sine, cosine;
    sincos_fast(q[i], sine, cosine);
    return sine;
  }
};

/// (c, s) := the cosine and sine of atan2(y, x) (1 and 0 when x = y = 0, as atan2).
inline void unit_angle(double y, double x, double& c, double& s) {
  const double r = hypot_fast(x, y);
  if (r > 0.0) {
    const double inv = 1.0 / r;
    c = x * inv;
    s = y * inv;
  } else {
    c = 1.0;
    s = 0.0;
  }
}

/// R(k, theta) v for the unit axis k, c = cos theta and s = sin theta (Rodrigues, on a vector).
inline Eigen::Vector3d rotate(const Eigen::Vector3d& k, double c, double s,
                              const Eigen::Vector3d& v) {
  return c * v + s * k.cross(v) + ((1.0 - c) * k.dot(v)) * k;
}

/// R(k, theta)^T v.
inline Eigen::Vector3d rotate_back(const Eigen::Vector3d& k, double c, double s,
                                   const Eigen::Vector3d& v) {
  return rotate(k, c, -s, v);
}

/// A unit vector perpendicular to the unit vector k.
inline Eigen::Vector3d perpendicular(const Eigen::Vector3d& k) {
  const Eigen::Vector3d a =
      std::abs(k.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return k.cross(a).normalized();
}

/// Largest miss (m, or 1 for unit vectors) of a least-squares root that a closed form still
/// follows: a chain within the detection tolerance of its family's ideal geometry can reach a
/// target that the ideal geometry misses, near a fold (an elbow or shoulder stretched), where a
/// miss grows as the square root of the geometry's error (axes 7e-6 rad off: 2e-4 m seen);
/// polishing on the exact chain then decides (an unreachable target stays unreachable).
inline constexpr double kNearMiss = 1e-3;

/// Whether a closed form goes on with these roots: exact ones, or a near miss (kNearMiss); every
/// inexact answer lowers `gap` to its own.
template <class Roots>
bool usable(const Roots& a, double& gap) {
  if (a.exact) return true;
  gap = gap < a.gap ? gap : a.gap;
  return a.count > 0 && a.gap <= kNearMiss;
}

}  // namespace armkin::detail
