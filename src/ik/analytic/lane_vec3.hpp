#pragma once
// 3-vectors with one closed-form branch per vector lane (four lanes: one AVX register per
// component in an AVX2 clone), and the few operations the lane kernels need: dot and cross
// products with constant axes, Rodrigues rotations by a per-lane (cos, sin), unit (cos, sin)
// pairs. Everything always inlined (see detail/lanes.hpp). Internal to armkin.
#include <Eigen/Core>
#include <cmath>

#include "../../detail/lanes.hpp"

namespace armkin::detail::lane {

/// A 3-vector per lane.
struct V3 {
  Lane4 x, y, z;
};

/// A comparison's answer per lane: all bits set where true.
typedef long Mask4 __attribute__((vector_size(32)));

/// A rigid transform per lane: rotation R (row-major) and translation t.
struct Pose {
  Lane4 R[9];
  Lane4 t[3];
};

[[gnu::always_inline]] inline Lane4 splat(double v) {
  return Lane4{v, v, v, v};
}
[[gnu::always_inline]] inline V3 splat(const Eigen::Vector3d& v) {
  return {splat(v.x()), splat(v.y()), splat(v.z())};
}
[[gnu::always_inline]] inline Lane4 sqrt4(Lane4 v) {
  Lane4 r;
  for (int l = 0; l < 4; ++l) r[l] = std::sqrt(v[l]);
  return r;
}
[[gnu::always_inline]] inline V3 operator+(const V3& a, const Eigen::Vector3d& b) {
  return {a.x + b.x(), a.y + b.y(), a.z + b.z()};
}
[[gnu::always_inline]] inline V3 operator-(const V3& a, const Eigen::Vector3d& b) {
  return {a.x - b.x(), a.y - b.y(), a.z - b.z()};
}
[[gnu::always_inline]] inline Lane4 dot(const Eigen::Vector3d& k, const V3& v) {
  return k.x() * v.x + k.y() * v.y + k.z() * v.z;
}
[[gnu::always_inline]] inline Lane4 dot(const V3& a, const V3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
[[gnu::always_inline]] inline V3 cross(const Eigen::Vector3d& k, const V3& v) {
  return {k.y() * v.z - k.z() * v.y, k.z() * v.x - k.x() * v.z, k.x() * v.y - k.y() * v.x};
}
[[gnu::always_inline]] inline V3 cross(const V3& a, const V3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
/// M v for a constant 3 x 3 matrix (column-major, as Eigen stores it).
[[gnu::always_inline]] inline V3 times(const Eigen::Matrix3d& M, const V3& v) {
  return {M(0, 0) * v.x + M(0, 1) * v.y + M(0, 2) * v.z,
          M(1, 0) * v.x + M(1, 1) * v.y + M(1, 2) * v.z,
          M(2, 0) * v.x + M(2, 1) * v.y + M(2, 2) * v.z};
}
/// R v, R^T v and R v + t of one transform for every lane.
[[gnu::always_inline]] inline V3 times(const Eigen::Isometry3d& G, const V3& v) {
  return times(G.linear(), v);
}
[[gnu::always_inline]] inline V3 times_transposed(const Eigen::Isometry3d& G, const V3& v) {
  const Eigen::Matrix3d& M = G.linear();
  return {M(0, 0) * v.x + M(1, 0) * v.y + M(2, 0) * v.z,
          M(0, 1) * v.x + M(1, 1) * v.y + M(2, 1) * v.z,
          M(0, 2) * v.x + M(1, 2) * v.y + M(2, 2) * v.z};
}
[[gnu::always_inline]] inline V3 apply(const Eigen::Isometry3d& G, const V3& v) {
  return times(G, v) + G.translation();
}
/// The same with a transform per lane.
[[gnu::always_inline]] inline V3 times(const Pose& G, const V3& v) {
  const Lane4* R = G.R;
  return {R[0] * v.x + R[1] * v.y + R[2] * v.z, R[3] * v.x + R[4] * v.y + R[5] * v.z,
          R[6] * v.x + R[7] * v.y + R[8] * v.z};
}
[[gnu::always_inline]] inline V3 times_transposed(const Pose& G, const V3& v) {
  const Lane4* R = G.R;
  return {R[0] * v.x + R[3] * v.y + R[6] * v.z, R[1] * v.x + R[4] * v.y + R[7] * v.z,
          R[2] * v.x + R[5] * v.y + R[8] * v.z};
}
[[gnu::always_inline]] inline V3 apply(const Pose& G, const V3& v) {
  const V3 r = times(G, v);
  return {r.x + G.t[0], r.y + G.t[1], r.z + G.t[2]};
}
/// R(k, q) v with cos q = c, sin q = s: c v + s (k x v) + (1 - c)(k . v) k.
[[gnu::always_inline]] inline V3 rotate(const Eigen::Vector3d& k, Lane4 c, Lane4 s, const V3& v) {
  const V3 kv = cross(k, v);
  const Lane4 f = (1.0 - c) * dot(k, v);
  return {c * v.x + s * kv.x + f * k.x(), c * v.y + s * kv.y + f * k.y(),
          c * v.z + s * kv.z + f * k.z()};
}
/// R(k, q)^T v.
[[gnu::always_inline]] inline V3 rotate_back(const Eigen::Vector3d& k, Lane4 c, Lane4 s,
                                             const V3& v) {
  return rotate(k, c, -s, v);
}
/// (c, s) of atan2(y, x); (1, 0) where x = y = 0.
[[gnu::always_inline]] inline void unit_angle(Lane4 y, Lane4 x, Lane4& c, Lane4& s) {
  const Lane4 r = sqrt4(x * x + y * y);
  const Lane4 inv = 1.0 / (r > 0.0 ? r : splat(1.0));
  c = r > 0.0 ? x * inv : splat(1.0);
  s = r > 0.0 ? y * inv : splat(0.0);
}
/// Subproblem 1's angle about k taking p to q (detail::subproblem1_angle), and whether p lies off
/// the axis (else the angle is free: the lane is left to the scalar path).
[[gnu::always_inline]] inline auto subproblem1_angle(const Eigen::Vector3d& k, const V3& p,
                                                     const V3& q, Lane4& c, Lane4& s) {
  const Lane4 kp = dot(k, p);
  const V3 p_perp{p.x - kp * k.x(), p.y - kp * k.y(), p.z - kp * k.z()};
  unit_angle(dot(k, cross(p, q)), dot(p_perp, q), c, s);
  const Lane4 p2 = dot(p, p);
  return dot(p_perp, p_perp) > 1e-28 * (p2 > 1.0 ? p2 : splat(1.0));
}

}  // namespace armkin::detail::lane
