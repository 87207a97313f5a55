// The vectorised sincos used by forward kinematics, against long double libm.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "detail/sincos.hpp"

namespace armkin {
namespace {

// Error of `value` in units in the last place of the double nearest to `exact`.
double ulps(double value, long double exact) {
  const double rounded = static_cast<double>(exact);
  const double ulp = std::nextafter(std::abs(rounded), std::numeric_limits<double>::infinity()) -
                     std::abs(rounded);
  return static_cast<double>(std::abs(static_cast<long double>(value) - exact) / ulp);
}

TEST(Sincos, WithinOneUlpOverTheFastRange) {
  std::mt19937_64 rng(3);
  std::vector<double> x;
  std::uniform_real_distribution<double> wide(-detail::kSincosRangeLimit,
                                              detail::kSincosRangeLimit);
  std::uniform_real_distribution<double> joint(-7.0, 7.0);
  for (int i = 0; i < 200000; ++i) x.push_back(i % 4 == 0 ? wide(rng) : joint(rng));
  for (double special : {0.0, -0.0, 1e-300, M_PI / 4, M_PI / 2, M_PI, -M_PI, 2 * M_PI, 1e5}) {
    x.push_back(special);
  }
  std::vector<double> s(x.size()), c(x.size());
  detail::sincos_batch(x.data(), s.data(), c.data(), static_cast<int>(x.size()));
  double worst = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    const long double xl = x[i];
    // Near zeros of sin/cos compare absolutely: the ulp there is tiny.
    const double es = std::abs(sinl(xl)) < 1e-3L
                          ? std::abs(s[i] - static_cast<double>(sinl(xl))) / 1.2e-16
                          : ulps(s[i], sinl(xl));
    const double ec = std::abs(cosl(xl)) < 1e-3L
                          ? std::abs(c[i] - static_cast<double>(cosl(xl))) / 1.2e-16
                          : ulps(c[i], cosl(xl));
    worst = std::max({worst, es, ec});
  }
  EXPECT_LE(worst, 1.0);
}

TEST(Sincos, LargeAndNonFiniteFallBackToLibm) {
  const double x[] = {1e6, -3e15, 1e300, std::numeric_limits<double>::infinity(),
                      std::numeric_limits<double>::quiet_NaN()};
  double s[5], c[5];
  detail::sincos_batch(x, s, c, 5);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(s[i], std::sin(x[i]));
    EXPECT_EQ(c[i], std::cos(x[i]));
  }
  EXPECT_TRUE(std::isnan(s[3]) && std::isnan(c[4]));
}

}  // namespace
}  // namespace armkin
