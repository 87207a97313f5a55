#pragma once
// Scalar atan2, sin/cos and hypot for the closed forms: armkin's branch-free kernels where their
// domain holds (a few ulp, no library call), the C library outside it. Internal to armkin.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "../../detail/atan2.hpp"
#include "../../detail/fast_round.hpp"
#include "../../detail/sincos.hpp"

namespace armkin::detail {

/// atan2(y, x) within 2.5 ulp (atan2_one), std::atan2 outside its domain (tiny, huge, non-finite).
inline double atan2_fast(double y, double x) {
  const double m = std::max(std::abs(x), std::abs(y));
  return m >= 1e-300 && m <= 1e300 ? atan2_one(y, x) : std::atan2(y, x);
}

/// sin and cos of t within 1 ulp (sincos_one), the C library beyond |t| = 1e5.
inline void sincos_fast(double t, double& s, double& c) {
  if (std::abs(t) <= kSincosRangeLimit) {
    sincos_one(t, s, c);
  } else {
    s = std::sin(t);
    c = std::cos(t);
  }
}

/// sqrt(a^2 + b^2) without the library's care for overflow where none can happen.
inline double hypot_fast(double a, double b) {
  return std::abs(a) < 1e150 && std::abs(b) < 1e150 ? std::sqrt(a * a + b * b) : std::hypot(a, b);
}

/// a in (-pi, pi]. The values come from atan2 and a few Newton steps, so one rounded multiple
/// of 2 pi is exact enough (std::remainder, exact for any size, cost a quarter of a solve).
inline double wrap_angle(double a) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  a -= kTwoPi * round_even(a * (1.0 / kTwoPi));
  if (a <= -std::numbers::pi) a += kTwoPi;
  if (a > std::numbers::pi) a -= kTwoPi;
  return a;
}

}  // namespace armkin::detail
