#pragma once
// 3-vectors with one closed-form branch (or target) per vector lane, and the few operations the
// lane kernels need: dot and cross products with constant axes, Rodrigues rotations by a per-lane
// (cos, sin), unit (cos, sin) pairs. Generic in the lane vector L (Lane4v: one AVX register per
// component in an AVX2 clone; Lane8v: one AVX-512 register); V3, Pose and splat() name the Lane4v
// ones. Everything always inlined (see detail/lanes.hpp). Internal to armkin.
#include <Eigen/Geometry>
#include <cmath>

#include "../../detail/lanes.hpp"
#include "subproblems.hpp"

namespace armkin::detail::lane {

/// Lanes in L.
template <class L>
inline constexpr int kWidth = static_cast<int>(sizeof(L) / sizeof(double));

/// A comparison's answer per lane: all bits set where true.
template <class L>
using MaskOf = decltype(L{} < L{});
using Mask4 = MaskOf<Lane4v>;

/// A 3-vector per lane.
template <class L>
struct V3T {
  L x, y, z;
};
using V3 = V3T<Lane4v>;

/// A rigid transform per lane: rotation R (row-major) and translation t.
template <class L>
struct PoseT {
  L R[9];
  L t[3];
};
using Pose = PoseT<Lane4v>;

/// v in every lane.
template <class L>
[[gnu::always_inline]] inline L splat_as(double v) {
  L r;
  for (int l = 0; l < kWidth<L>; ++l) r[l] = v;
  return r;
}
template <class L>
[[gnu::always_inline]] inline V3T<L> splat_as(const Eigen::Vector3d& v) {
  return {splat_as<L>(v.x()), splat_as<L>(v.y()), splat_as<L>(v.z())};
}
[[gnu::always_inline]] inline Lane4v splat(double v) {
  return splat_as<Lane4v>(v);
}
[[gnu::always_inline]] inline V3 splat(const Eigen::Vector3d& v) {
  return splat_as<Lane4v>(v);
}
template <class L>
[[gnu::always_inline]] inline L sqrt_lanes(L v) {
  L r;
  for (int l = 0; l < kWidth<L>; ++l) r[l] = std::sqrt(v[l]);
  return r;
}
[[gnu::always_inline]] inline Lane4v sqrt4(Lane4v v) {
  return sqrt_lanes(v);
}
template <class L>
[[gnu::always_inline]] inline V3T<L> operator+(const V3T<L>& a, const Eigen::Vector3d& b) {
  return {a.x + b.x(), a.y + b.y(), a.z + b.z()};
}
template <class L>
[[gnu::always_inline]] inline V3T<L> operator-(const V3T<L>& a, const Eigen::Vector3d& b) {
  return {a.x - b.x(), a.y - b.y(), a.z - b.z()};
}
template <class L>
[[gnu::always_inline]] inline L dot(const Eigen::Vector3d& k, const V3T<L>& v) {
  return k.x() * v.x + k.y() * v.y + k.z() * v.z;
}
template <class L>
[[gnu::always_inline]] inline L dot(const V3T<L>& a, const V3T<L>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class L>
[[gnu::always_inline]] inline V3T<L> cross(const Eigen::Vector3d& k, const V3T<L>& v) {
  return {k.y() * v.z - k.z() * v.y, k.z() * v.x - k.x() * v.z, k.x() * v.y - k.y() * v.x};
}
template <class L>
[[gnu::always_inline]] inline V3T<L> cross(const V3T<L>& a, const V3T<L>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
/// M v for a constant 3 x 3 matrix (column-major, as Eigen stores it).
template <class L>
[[gnu::always_inline]] inline V3T<L> times(const Eigen::Matrix3d& M, const V3T<L>& v) {
  return {M(0, 0) * v.x + M(0, 1) * v.y + M(0, 2) * v.z,
          M(1, 0) * v.x + M(1, 1) * v.y + M(1, 2) * v.z,
          M(2, 0) * v.x + M(2, 1) * v.y + M(2, 2) * v.z};
}
/// R v, R^T v and R v + t of one transform for every lane.
template <class L>
[[gnu::always_inline]] inline V3T<L> times(const Eigen::Isometry3d& G, const V3T<L>& v) {
  return times(G.linear(), v);
}
template <class L>
[[gnu::always_inline]] inline V3T<L> times_transposed(const Eigen::Isometry3d& G, const V3T<L>& v) {
  const Eigen::Matrix3d& M = G.linear();
  return {M(0, 0) * v.x + M(1, 0) * v.y + M(2, 0) * v.z,
          M(0, 1) * v.x + M(1, 1) * v.y + M(2, 1) * v.z,
          M(0, 2) * v.x + M(1, 2) * v.y + M(2, 2) * v.z};
}
template <class L>
[[gnu::always_inline]] inline V3T<L> apply(const Eigen::Isometry3d& G, const V3T<L>& v) {
  return times(G, v) + G.translation();
}
/// The same with a transform per lane.
template <class L>
[[gnu::always_inline]] inline V3T<L> times(const PoseT<L>& G, const V3T<L>& v) {
  const L* R = G.R;
  return {R[0] * v.x + R[1] * v.y + R[2] * v.z, R[3] * v.x + R[4] * v.y + R[5] * v.z,
          R[6] * v.x + R[7] * v.y + R[8] * v.z};
}
template <class L>
[[gnu::always_inline]] inline V3T<L> times_transposed(const PoseT<L>& G, const V3T<L>& v) {
  const L* R = G.R;
  return {R[0] * v.x + R[3] * v.y + R[6] * v.z, R[1] * v.x + R[4] * v.y + R[7] * v.z,
          R[2] * v.x + R[5] * v.y + R[8] * v.z};
}
template <class L>
[[gnu::always_inline]] inline V3T<L> apply(const PoseT<L>& G, const V3T<L>& v) {
  const V3T<L> r = times(G, v);
  return {r.x + G.t[0], r.y + G.t[1], r.z + G.t[2]};
}
/// R(k, q) v with cos q = c, sin q = s: c v + s (k x v) + (1 - c)(k . v) k.
template <class L>
[[gnu::always_inline]] inline V3T<L> rotate(const Eigen::Vector3d& k, L c, L s, const V3T<L>& v) {
  const V3T<L> kv = cross(k, v);
  const L f = (1.0 - c) * dot(k, v);
  return {c * v.x + s * kv.x + f * k.x(), c * v.y + s * kv.y + f * k.y(),
          c * v.z + s * kv.z + f * k.z()};
}
/// R(k, q)^T v.
template <class L>
[[gnu::always_inline]] inline V3T<L> rotate_back(const Eigen::Vector3d& k, L c, L s,
                                                 const V3T<L>& v) {
  return rotate(k, c, -s, v);
}
/// (c, s) of atan2(y, x); (1, 0) where x = y = 0.
template <class L>
[[gnu::always_inline]] inline void unit_angle(L y, L x, L& c, L& s) {
  const L r = sqrt_lanes(x * x + y * y);
  const L inv = 1.0 / (r > 0.0 ? r : splat_as<L>(1.0));
  c = r > 0.0 ? x * inv : splat_as<L>(1.0);
  s = r > 0.0 ? y * inv : splat_as<L>(0.0);
}
/// Subproblem 1's angle about k taking p to q (detail::subproblem1_angle), and whether p lies off
/// the axis (else the angle is free: the lane is left to the scalar path).
template <class L>
[[gnu::always_inline]] inline MaskOf<L> subproblem1_angle(const Eigen::Vector3d& k, const V3T<L>& p,
                                                          const V3T<L>& q, L& c, L& s) {
  const L kp = dot(k, p);
  const V3T<L> p_perp{p.x - kp * k.x(), p.y - kp * k.y(), p.z - kp * k.z()};
  unit_angle(dot(k, cross(p, q)), dot(p_perp, q), c, s);
  const L p2 = dot(p, p);
  return dot(p_perp, p_perp) > 1e-28 * (p2 > 1.0 ? p2 : splat_as<L>(1.0));
}

/// Both roots of an elbow (detail::ElbowTerms) at |R p - q|^2 = delta2: cos a and sin a >= 0
/// of theta = phi +- a, and each root's (cos, sin), root 0 the + one. Exact where |cos a| < 1
/// and the elbow turns; meaningless elsewhere.
template <class L>
struct ElbowRoots {
  L cosa, sina;
  L c[2], s[2];
};
template <class L>
[[gnu::always_inline]] inline ElbowRoots<L> elbow_roots(const ElbowTerms& e, L delta2) {
  ElbowRoots<L> out;
  out.cosa = (0.5 * (e.pq2 - delta2) - e.C) * (e.turns ? 1.0 / e.r : 0.0);
  const L sin2 = (1.0 - out.cosa) * (1.0 + out.cosa);
  out.sina = sqrt_lanes(sin2 > 0.0 ? sin2 : splat_as<L>(0.0));
  for (int root = 0; root < 2; ++root) {
    const L sa = root == 0 ? out.sina : -out.sina;
    out.c[root] = e.c_phi * out.cosa - e.s_phi * sa;
    out.s[root] = e.s_phi * out.cosa + e.c_phi * sa;
  }
  return out;
}

}  // namespace armkin::detail::lane
