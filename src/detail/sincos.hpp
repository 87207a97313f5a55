#pragma once
// sin and cos of many angles at once, in a loop the compiler vectorises. Internal to armkin.
#include <bit>
#include <cmath>
#include <cstdint>

#include "fma.hpp"

namespace armkin::detail {

/// Largest |x| (rad) for which the three-part Cody-Waite reduction below is exact enough; larger
/// angles go to the C library.
inline constexpr double kSincosRangeLimit = 1.0e5;

/// sin and cos of one angle, branch-free, for the body of an `omp simd` loop: within 1 ulp of the
/// correctly rounded values for |x| <= kSincosRangeLimit (measured in tests against long double);
/// meaningless beyond (the caller sends those angles to the C library).
/// Reduction: x = k pi/2 + (r + r_tail) with |r| <= pi/4, pi/2 split as 33 + 53 bits so that k
/// times the first part is exact; then the classic minimax polynomials of degree 13 (sin) and 14
/// (cos), corrected for the tail. kFma: the multiply-adds fused (see madd): within 1 ulp too (the
/// tests measure both), not the same bits; kFma = false gives sincos_batch's bits.
template <bool kFma = false>
[[gnu::always_inline]] inline void sincos_one(double xi, double& s, double& c) {
  constexpr double two_over_pi = 6.36619772367581382433e-01;
  constexpr double pio2_1 = 1.57079632673412561417e+00;
  constexpr double pio2_1t = 6.07710050650619224932e-11;  // pi/2 - pio2_1
  constexpr double round_magic = 6755399441055744.0;      // 1.5 * 2^52: adds and rounds to integer
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  // Branch-free so that it vectorises: the quadrant comes from the low bits of the rounded
  // k (1.5 * 2^52 + k holds k in its mantissa), and selects and signs by bit masks.
  const double shifted = madd<kFma>(xi, two_over_pi, round_magic);
  const double k = shifted - round_magic;
  const double head = madd<kFma>(-k, pio2_1, xi);  // exact: k * pio2_1 is
  const double tail_part = k * pio2_1t;
  const double r = head - tail_part;
  const double r_tail = (head - r) - tail_part;
  const double z = r * r;
  const double v = z * r;
  const double ps = madd<kFma>(z, madd<kFma>(z, madd<kFma>(z, madd<kFma>(z, S6, S5), S4), S3), S2);
  const double sin_r =
      r - madd<kFma>(-v, S1, madd<kFma>(z, madd<kFma>(-v, ps, 0.5 * r_tail), -r_tail));
  const double pc =
      z * madd<kFma>(z,
                     madd<kFma>(z, madd<kFma>(z, madd<kFma>(z, madd<kFma>(z, C6, C5), C4), C3), C2),
                     C1);
  const double hz = 0.5 * z;
  const double w = 1.0 - hz;
  const double cos_r = w + (((1.0 - w) - hz) + madd<kFma>(z, pc, -(r * r_tail)));
  const std::uint64_t quadrant = std::bit_cast<std::uint64_t>(shifted) & 3u;
  const std::uint64_t swap = 0u - (quadrant & 1u);  // all ones in odd quadrants
  const std::uint64_t sin_bits = std::bit_cast<std::uint64_t>(sin_r);
  const std::uint64_t cos_bits = std::bit_cast<std::uint64_t>(cos_r);
  const std::uint64_t sin_sign = (quadrant & 2u) << 62;
  const std::uint64_t cos_sign = ((quadrant + 1u) & 2u) << 62;
  s = std::bit_cast<double>(((sin_bits & ~swap) | (cos_bits & swap)) ^ sin_sign);
  c = std::bit_cast<double>(((cos_bits & ~swap) | (sin_bits & swap)) ^ cos_sign);
}

/// s[i] = sin(x[i]), c[i] = cos(x[i]) for i < n: sincos_one for |x| <= kSincosRangeLimit, libm
/// beyond (and for non-finite x).
inline void sincos_batch(const double* x, double* s, double* c, int n) {
  std::uint64_t any_large = 0;
#pragma omp simd reduction(| : any_large)
  for (int i = 0; i < n; ++i) {
    const double xi = x[i];
    any_large |= static_cast<std::uint64_t>(!(std::abs(xi) <= kSincosRangeLimit));
    sincos_one(xi, s[i], c[i]);
  }
  if (any_large) {
    for (int i = 0; i < n; ++i) {
      if (!(std::abs(x[i]) <= kSincosRangeLimit)) {
        s[i] = std::sin(x[i]);
        c[i] = std::cos(x[i]);
      }
    }
  }
}

}  // namespace armkin::detail
