#pragma once
// Rounding to integers without a library call: the baseline x86-64 build has no SSE4.1 round
// instruction, so std::floor, std::ceil and std::nearbyint are calls there. Internal to armkin.
#include <cmath>

namespace armkin::detail {

/// x rounded to the nearest integer (ties to even); any x (|x| >= 2^51 and NaN as nearbyint).
inline double round_even(double x) {
  constexpr double magic = 6755399441055744.0;  // 1.5 * 2^52: x + magic rounds x to an integer
  if (!(std::abs(x) < 2251799813685248.0)) return std::nearbyint(x);  // 2^51
  return (x + magic) - magic;
}

/// The largest integer <= x (as std::floor).
inline double floor_fast(double x) {
  const double r = round_even(x);
  return r > x ? r - 1.0 : r;
}

/// The smallest integer >= x (as std::ceil).
inline double ceil_fast(double x) {
  const double r = round_even(x);
  return r < x ? r + 1.0 : r;
}

}  // namespace armkin::detail
