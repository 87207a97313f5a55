#pragma once
// a * b + c with or without a fused multiply-add, chosen at compile time. Internal to armkin.
#include <cmath>

namespace armkin::detail {

/// kFma: std::fma (one rounding; the FMA instruction where the function is compiled for it, a
/// correctly rounded libm call elsewhere), else a * b + c (two roundings; the project builds the
/// kernels with -ffp-contract=off so that the compiler never fuses them itself). Either way the
/// result is fully specified by IEEE 754, the same on every processor.
template <bool kFma>
[[gnu::always_inline]] inline double madd(double a, double b, double c) {
  if constexpr (kFma) {
    return std::fma(a, b, c);
  } else {
    return a * b + c;
  }
}

}  // namespace armkin::detail
