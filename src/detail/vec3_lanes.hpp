#pragma once
// 3-vectors and 3 x 3 matrices in Lane4 registers (x, y, z and a zero), for the dynamics
// algorithms: one AVX register per vector in an x86-64-v3 clone, two SSE2 registers otherwise.
// Storage is 4 doubles per vector (the 4th zero), 12 per matrix (its columns). Internal to armkin.
#include "lanes.hpp"

namespace armkin::detail {

/// A 3 x 3 matrix as its three columns.
struct Mat3Lanes {
  Lane4 c0, c1, c2;
};

[[gnu::always_inline]] inline Mat3Lanes load_mat3(const double* p) {
  return {load4(p), load4(p + 4), load4(p + 8)};
}
[[gnu::always_inline]] inline void store_mat3(double* p, const Mat3Lanes& m) {
  store4(p, m.c0);
  store4(p + 4, m.c1);
  store4(p + 8, m.c2);
}

/// (y, z, x, 0) of (x, y, z, 0). Built from the lanes, not by __builtin_shuffle: the same
/// permute in the AVX clone, and the baseline's SSE2 code goes through the stack far less.
[[gnu::always_inline]] inline Lane4 yzx(Lane4 a) {
  return Lane4{a[1], a[2], a[0], a[3]};
}

/// a x b.
[[gnu::always_inline]] inline Lane4 cross(Lane4 a, Lane4 b) {
  return yzx(a * yzx(b) - yzx(a) * b);
}

/// x x (0, 0, r) = (r y, -r x, 0).
[[gnu::always_inline]] inline Lane4 cross_z(Lane4 x, double r) {
  const Lane4 yx = {x[1], x[0], x[3], x[3]};
  return yx * (Lane4{1.0, -1.0, 1.0, 1.0} * r);
}

/// m x.
[[gnu::always_inline]] inline Lane4 mul(const Mat3Lanes& m, Lane4 x) {
  return m.c0 * x[0] + m.c1 * x[1] + m.c2 * x[2];
}

/// a . b.
[[gnu::always_inline]] inline double dot(Lane4 a, Lane4 b) {
  const Lane4 p = a * b;
  return p[0] + p[1] + p[2];
}

}  // namespace armkin::detail
