// The branch-free math kernels of the RRP batch path against long double libm: atan2_one (with
// and without FMA) and sincos_one with FMA (sincos_one without FMA is sincos_batch:
// test_sincos.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "detail/atan2.hpp"
#include "detail/sincos.hpp"

namespace armkin {
namespace {

// Error of `value` in units in the last place of the double nearest to `exact` (the smallest
// subnormal where that is 0).
double ulps(double value, long double exact) {
  const double rounded = static_cast<double>(exact);
  double ulp = std::nextafter(std::abs(rounded), std::numeric_limits<double>::infinity()) -
               std::abs(rounded);
  if (!(ulp > 0.0)) ulp = std::numeric_limits<double>::denorm_min();
  return static_cast<double>(std::abs(static_cast<long double>(value) - exact) / ulp);
}

// Pairs over the whole exponent range (the smaller one down to subnormals) and the unit circle,
// with the octant and pi/8 switches.
std::vector<std::pair<double, double>> atan2_inputs(int n) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> e(-1070, 1020);
  std::vector<std::pair<double, double>> out;
  for (int i = 0; i < n; ++i) {
    double y = 0, x = 0;
    switch (i % 4) {
      case 0:
        y = u(rng), x = u(rng);
        break;
      case 1:
        y = std::ldexp(u(rng), e(rng)), x = std::ldexp(u(rng), e(rng));
        break;
      case 2: {  // both of one magnitude
        const int k = e(rng);
        y = std::ldexp(u(rng), k), x = std::ldexp(u(rng), k);
        break;
      }
      default: {  // near the switches: |y| / |x| around tan(pi/8), 1 and 1 / tan(pi/8)
        const double ratios[] = {0.41421356237309503, 0.41421356237309509, 1.0, 2.414213562373095};
        const double base = ratios[i / 4 % 4] * (1.0 + 1e-15 * u(rng));
        x = u(rng);
        y = (i / 16 % 2 ? -1 : 1) * base * x;
        if (i / 32 % 2) std::swap(x, y);
      }
    }
    if (std::max(std::abs(x), std::abs(y)) < 1e-300) continue;  // outside atan2_one's domain
    out.emplace_back(y, x);
  }
  return out;
}

template <bool kFma>
double worst_atan2_ulps(const std::vector<std::pair<double, double>>& in) {
  double worst = 0.0;
  for (const auto& [y, x] : in) {
    worst = std::max(worst, ulps(detail::atan2_one<kFma>(y, x), atan2l(y, x)));
  }
  return worst;
}

TEST(Atan2Kernel, WithinTwoAndAHalfUlp) {
  const std::vector<std::pair<double, double>> in = atan2_inputs(2'000'000);
  const double plain = worst_atan2_ulps<false>(in), fused = worst_atan2_ulps<true>(in);
  RecordProperty("worst_ulp_plain", std::to_string(plain));
  RecordProperty("worst_ulp_fma", std::to_string(fused));
  EXPECT_LE(plain, 2.5);
  EXPECT_LE(fused, 2.5);
}

TEST(Atan2Kernel, SignedZerosAndAxesAsStdAtan2) {
  const double values[] = {0.0, -0.0, 1.0, -1.0, 5e-324, -5e-324, 1e-300, 1e300, -1e300, 0.3};
  for (double y : values) {
    for (double x : values) {
      if (std::max(std::abs(x), std::abs(y)) < 1e-300) continue;
      const double expected = std::atan2(y, x);
      for (double got : {detail::atan2_one<false>(y, x), detail::atan2_one<true>(y, x)}) {
        EXPECT_LE(ulps(got, atan2l(y, x)), 2.5) << y << " " << x;
        EXPECT_EQ(std::signbit(got), std::signbit(expected)) << y << " " << x;
        if (expected == 0.0 || std::abs(expected) == std::numbers::pi ||
            std::abs(expected) == std::numbers::pi / 2) {
          EXPECT_EQ(got, expected) << y << " " << x;
        }
      }
    }
  }
}

TEST(SincosKernel, FusedWithinOneUlpOverTheFastRange) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> wide(-detail::kSincosRangeLimit,
                                              detail::kSincosRangeLimit);
  std::uniform_real_distribution<double> joint(-7.0, 7.0);
  double worst = 0.0;
  for (int i = 0; i < 400000; ++i) {
    const double x = i % 4 == 0 ? wide(rng) : joint(rng);
    double s, c;
    detail::sincos_one<true>(x, s, c);
    const long double xl = x;
    // Near zeros of sin/cos compare absolutely: the ulp there is tiny.
    const double es = std::abs(sinl(xl)) < 1e-3L
                          ? std::abs(s - static_cast<double>(sinl(xl))) / 1.2e-16
                          : ulps(s, sinl(xl));
    const double ec = std::abs(cosl(xl)) < 1e-3L
                          ? std::abs(c - static_cast<double>(cosl(xl))) / 1.2e-16
                          : ulps(c, cosl(xl));
    worst = std::max({worst, es, ec});
  }
  RecordProperty("worst_ulp_fma", std::to_string(worst));
  EXPECT_LE(worst, 1.0);
}

TEST(SincosKernel, UnfusedIsSincosBatchBitForBit) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  std::vector<double> x(1000), s(x.size()), c(x.size());
  for (double& v : x) v = u(rng);
  detail::sincos_batch(x.data(), s.data(), c.data(), static_cast<int>(x.size()));
  for (size_t i = 0; i < x.size(); ++i) {
    double si, ci;
    detail::sincos_one(x[i], si, ci);
    ASSERT_EQ(std::bit_cast<std::uint64_t>(si), std::bit_cast<std::uint64_t>(s[i])) << x[i];
    ASSERT_EQ(std::bit_cast<std::uint64_t>(ci), std::bit_cast<std::uint64_t>(c[i])) << x[i];
  }
}

}  // namespace
}  // namespace armkin
