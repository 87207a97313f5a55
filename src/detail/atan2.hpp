#pragma once
// atan2 of one pair, branch-free, for the body of an `omp simd` loop. Internal to armkin.
#include <bit>
#include <cmath>
#include <cstdint>

#include "fma.hpp"

namespace armkin::detail {

/// atan(t) = t + t^3 g(t^2) for |t| <= tan(pi/8): g as a degree-10 polynomial in s = t^2, the
/// minimax (absolute error) fit on [0, tan^2(pi/8) (1 + 2^-30)] of src/detail/atan2_fit.py (Remez
/// in exact rational arithmetic against the series of g). With these double coefficients
/// |g - poly| <= 4.1e-17, so the polynomial adds at most 7e-18 relative error to atan(t).
inline constexpr double kAtanPoly[11] = {
    -0.3333333333333333,  0.19999999999995777, -0.14285714284715656, 0.11111111018911234,
    -0.09090904716299426, 0.07692186192119733, -0.06664551143040733, 0.05858473913701427,
    -0.05087057961950959, 0.0392757227791637,  -0.019228204957076337};

/// c ? a : b by bit masks. Both sides are computed first (a select between computations that may
/// raise FP flags is not if-converted under -ftrapping-math, and the loop would not vectorise
/// without AVX-512 masks).
[[gnu::always_inline]] inline double select_bits(bool c, double a, double b) {
  const std::uint64_t m = 0 - static_cast<std::uint64_t>(c);
  return std::bit_cast<double>((std::bit_cast<std::uint64_t>(a) & m) |
                               (std::bit_cast<std::uint64_t>(b) & ~m));
}

/// The same for 64-bit integers.
[[gnu::always_inline]] inline std::uint64_t select_bits_u64(bool c, std::uint64_t a,
                                                            std::uint64_t b) {
  const std::uint64_t m = 0 - static_cast<std::uint64_t>(c);
  return (a & m) | (b & ~m);
}

/// atan2(y, x) in two steps, so that a caller can share one division between several: the
/// reduction to t = num / den with |t| <= tan(pi/8), then the polynomial and the reconstruction.
struct Atan2Reduced {
  double num, den;       ///< t = num / den
  double k;              ///< the angle is k pi/4 + (-1)^flip atan(t), then signed as y
  std::uint64_t flip;    ///< the sign bit (bit 63) that flips atan(t)
  std::uint64_t y_sign;  ///< y's sign bit
};

/// The octant reduction: n = min(|x|, |y|) <= d = max; atan(n/d) = pi/4 + atan((n - d)/(n + d))
/// when n/d > tan(pi/8); the angle is then K pi/4 +- atan(t), K in 0..4.
[[gnu::always_inline]] inline Atan2Reduced atan2_reduce(double y, double x) {
  constexpr double kTanPi8 = 0.41421356237309504880;
  constexpr std::uint64_t kSign = std::uint64_t{1} << 63;
  const double ax = std::abs(x), ay = std::abs(y);
  const bool swap = ay > ax;
  const double n = select_bits(swap, ax, ay);
  const double d = select_bits(swap, ay, ax);
  const bool upper = n > kTanPi8 * d;
  const bool x_negative = std::bit_cast<std::int64_t>(x) < 0;  // -0 included
  // atan(n/d) = c pi/4 + atan(t) (c = 1 when upper); swapped: pi/2 - that; x negative: pi - that.
  // So K = upper ? (x_negative ? 3 : 1) : (swap ? 2 : (x_negative ? 4 : 0)), and atan(t) flips
  // sign when exactly one of swap and x_negative holds.
  Atan2Reduced r;
  r.num = n - select_bits(upper, d, 0.0);  // n - d or n, exactly n when not upper
  r.den = d + select_bits(upper, n, 0.0);
  r.k = select_bits(upper, select_bits(x_negative, 3.0, 1.0),
                    select_bits(swap, 2.0, select_bits(x_negative, 4.0, 0.0)));
  r.flip = (std::bit_cast<std::uint64_t>(x) ^ select_bits_u64(swap, kSign, 0)) & kSign;
  r.y_sign = std::bit_cast<std::uint64_t>(y) & kSign;
  return r;
}

/// The angle of a reduction, given t = num / den (to a few ulp). kFma: fused multiply-adds in the
/// polynomial (see madd); a little more accurate, not the same bits.
template <bool kFma = false>
[[gnu::always_inline]] inline double atan2_finish(const Atan2Reduced& r, double t) {
  constexpr double kPio4Hi = 7.85398163397448278999e-01;  // pi/4 rounded: 50 significant bits
  constexpr double kPio4Lo = 3.06161699786838301793e-17;  // pi/4 - kPio4Hi
  const double s = t * t;
  const double* c = kAtanPoly;
  double g = c[10];
  for (int j = 9; j >= 0; --j) g = madd<kFma>(s, g, c[j]);  // Horner, unrolled by the compiler
  const double p = madd<kFma>(t, s * g, t);                 // atan(t), |p| <= pi/8
  const double signed_p = std::bit_cast<double>(std::bit_cast<std::uint64_t>(p) ^ r.flip);
  const double angle = madd<kFma>(r.k, kPio4Hi, madd<kFma>(r.k, kPio4Lo, signed_p));  // >= +0
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(angle) | r.y_sign);
}

/// atan2(y, x) in [-pi, pi], branch-free; the same conventions as std::atan2 for signed zeros
/// (atan2(+-0, x >= +0) = +-0, atan2(+-0, x <= -0) = +-pi). Domain: x, y finite, 1e-300 <=
/// max(|x|, |y|) <= DBL_MAX / 2 (the smaller may be anything down to 0; below, tan(pi/8) times
/// the larger rounds to a subnormal and the octant test may miss; elsewhere the value is
/// meaningless: the caller filters those pairs out).
/// Within 2.5 ulp of the exact value, with or without kFma (tests/test_atan2.cpp measures it
/// against long double atan2l over the whole exponent range). pi/4 is split in two so that K
/// times its head is exact.
template <bool kFma = false>
[[gnu::always_inline]] inline double atan2_one(double y, double x) {
  const Atan2Reduced r = atan2_reduce(y, x);
  return atan2_finish<kFma>(r, r.num / r.den);
}

}  // namespace armkin::detail
