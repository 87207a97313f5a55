#pragma once
// 3-vectors and 3 x 3 matrices in vector registers (x, y, z and a zero), for the dynamics
// algorithms, of two types with the same operations: Lane4, one AVX register (for x86-64-v3
// code), and Pair, two 2-lane registers (SSE2, NEON; a Lane4 there lives on the stack). The
// algorithms are templates on the type. Storage is 4 doubles per vector (the 4th zero), 12 per
// matrix (its columns). Internal to armkin.
#include "lanes.hpp"

namespace armkin::detail {

typedef double Lane2 __attribute__((vector_size(16), aligned(8), may_alias));

/// (x, y, z, 0) as two 2-lane halves, for targets whose vectors hold 2 doubles (SSE2, NEON):
/// the 4-lane type there lives on the stack.
struct Pair {
  Lane2 lo, hi;
  Pair() = default;
  Pair(Lane2 l, Lane2 h) : lo(l), hi(h) {}
  Pair(double x, double y, double z, double w) : lo(Lane2{x, y}), hi(Lane2{z, w}) {}
  double operator[](int i) const { return i < 2 ? lo[i] : hi[i - 2]; }
};
/// Lane-wise arithmetic, as Lane4 has it built in.
[[gnu::always_inline]] inline Pair operator+(Pair a, Pair b) {
  return {a.lo + b.lo, a.hi + b.hi};
}
[[gnu::always_inline]] inline Pair operator-(Pair a, Pair b) {
  return {a.lo - b.lo, a.hi - b.hi};
}
[[gnu::always_inline]] inline Pair operator*(Pair a, Pair b) {
  return {a.lo * b.lo, a.hi * b.hi};
}
[[gnu::always_inline]] inline Pair operator*(Pair a, double s) {
  return {a.lo * s, a.hi * s};
}
[[gnu::always_inline]] inline Pair& operator+=(Pair& a, Pair b) {
  return a = a + b;
}
[[gnu::always_inline]] inline Pair& operator-=(Pair& a, Pair b) {
  return a = a - b;
}

/// A 3 x 3 matrix as its three columns.
template <class V>
struct Mat3 {
  V c0, c1, c2;
};

/// The 4 doubles at p as a V (load_v), a V stored there (store_v).
template <class V>
[[gnu::always_inline]] inline V load_v(const double* p);
template <>
[[gnu::always_inline]] inline Lane4 load_v<Lane4>(const double* p) {
  return load4(p);
}
[[gnu::always_inline]] inline void store_v(double* p, Lane4 v) {
  store4(p, v);
}
template <>
[[gnu::always_inline]] inline Pair load_v<Pair>(const double* p) {
  return {*reinterpret_cast<const Lane2*>(p), *reinterpret_cast<const Lane2*>(p + 2)};
}
[[gnu::always_inline]] inline void store_v(double* p, Pair v) {
  *reinterpret_cast<Lane2*>(p) = v.lo;
  *reinterpret_cast<Lane2*>(p + 2) = v.hi;
}
/// yzx, cross, cross_z, mul and dot of a Pair: as those of a Lane4 below.
[[gnu::always_inline]] inline Pair yzx(Pair a) {
  return {__builtin_shufflevector(a.lo, a.hi, 1, 2), __builtin_shufflevector(a.lo, a.hi, 0, 3)};
}
[[gnu::always_inline]] inline Pair cross(Pair a, Pair b) {
  return yzx(a * yzx(b) - yzx(a) * b);
}
[[gnu::always_inline]] inline Pair cross_z(Pair x, double r) {
  return {__builtin_shufflevector(x.lo, x.lo, 1, 0) * Lane2{r, -r}, Lane2{0.0, 0.0}};
}
[[gnu::always_inline]] inline Pair mul(const Mat3<Pair>& m, Pair x) {
  const Lane2 x0 = __builtin_shufflevector(x.lo, x.lo, 0, 0);
  const Lane2 x1 = __builtin_shufflevector(x.lo, x.lo, 1, 1);
  const Lane2 x2 = __builtin_shufflevector(x.hi, x.hi, 0, 0);
  return {m.c0.lo * x0 + m.c1.lo * x1 + m.c2.lo * x2, m.c0.hi * x0 + m.c1.hi * x1 + m.c2.hi * x2};
}
[[gnu::always_inline]] inline double dot(Pair a, Pair b) {
  const Pair p = a * b;
  return p.lo[0] + p.lo[1] + p.hi[0];
}

/// The 12 doubles at p as a matrix (load_mat3), a matrix stored there (store_mat3).
template <class V>
[[gnu::always_inline]] inline Mat3<V> load_mat3(const double* p) {
  return {load_v<V>(p), load_v<V>(p + 4), load_v<V>(p + 8)};
}
template <class V>
[[gnu::always_inline]] inline void store_mat3(double* p, const Mat3<V>& m) {
  store_v(p, m.c0);
  store_v(p + 4, m.c1);
  store_v(p + 8, m.c2);
}

/// (y, z, x, 0) of (x, y, z, 0) (one permute).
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

/// m x (for Lane4: the Pair overload above is the better match for a Pair).
template <class V>
[[gnu::always_inline]] inline V mul(const Mat3<V>& m, V x) {
  return m.c0 * x[0] + m.c1 * x[1] + m.c2 * x[2];
}

/// a . b.
[[gnu::always_inline]] inline double dot(Lane4 a, Lane4 b) {
  const Lane4 p = a * b;
  return p[0] + p[1] + p[2];
}

}  // namespace armkin::detail
