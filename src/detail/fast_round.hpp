#pragma once
// Rounding to integers without a library call: the baseline x86-64 build has no SSE4.1 round
// instruction, so std::floor, std::ceil and std::nearbyint are calls there. Internal to armkin.
#include <bit>
#include <cmath>
#include <cstdint>

namespace armkin::detail {

/// x rounded to the nearest integer (ties to even); any x (|x| >= 2^51 and NaN as nearbyint).
inline double round_even(double x) {
  constexpr double magic = 6755399441055744.0;  // 1.5 * 2^52: x + magic rounds x to an integer
  if (!(std::abs(x) < 2251799813685248.0)) return std::nearbyint(x);  // 2^51
  return (x + magic) - magic;
}

/// 1.0 if `flag`, else 0.0, without a branch (a select of constants can become one).
inline double one_if(bool flag) {
  const std::uint64_t mask = 0 - static_cast<std::uint64_t>(flag);
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(1.0) & mask);
}

/// The largest integer <= x (as std::floor), branch-free (round_even never gives -0.0, so
/// r - 0.0 is r).
inline double floor_fast(double x) {
  const double r = round_even(x);
  return r - one_if(r > x);
}

/// The smallest integer >= x (as std::ceil), branch-free as floor_fast.
inline double ceil_fast(double x) {
  const double r = round_even(x);
  return r + one_if(r < x);
}

}  // namespace armkin::detail
