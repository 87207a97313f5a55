#include "armkin/ik/rrp_batch.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "armkin/error.hpp"

namespace armkin {

namespace {

void check_sizes(std::size_t n, std::size_t m, std::size_t k, const char* what) {
  if (m != n || k != n) {
    throw Error(fmt::format("{}: expected columns of equal length, got {}, {} and {}", what, n, m,
                            k));
  }
}

}  // namespace

void rrp_fk_batch(const RrpParameters& p, Columns3 q, MutableColumns3 out) {
  const std::size_t n = q.size();
  check_sizes(n, q.b.size(), q.c.size(), "rrp_fk_batch input");
  check_sizes(n, out.size(), out.b.size(), "rrp_fk_batch output");
  check_sizes(n, out.c.size(), n, "rrp_fk_batch output");
  for (std::size_t i = 0; i < n; ++i) {
    const double reach = p.L2 + q.c[i];
    const double horizontal = reach * std::cos(q.b[i]);
    out.a[i] = -horizontal * std::sin(q.a[i]);
    out.b[i] = horizontal * std::cos(q.a[i]);
    out.c[i] = p.L1 + reach * std::sin(q.b[i]);
  }
}

void rrp_ik_batch(const RrpIk& ik, Columns3 target, MutableColumns3 q,
                  std::span<IkStatus> status) {
  const std::size_t n = target.size();
  check_sizes(n, target.b.size(), target.c.size(), "rrp_ik_batch input");
  check_sizes(n, q.size(), q.b.size(), "rrp_ik_batch output");
  check_sizes(n, q.c.size(), status.size(), "rrp_ik_batch output");
  const RrpParameters& p = ik.parameters();
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  const double reach_lo = p.L2 + p.d_lower;
  const double reach_hi = p.L2 + p.d_upper;
  const double tol = RrpIk::kTolerance * std::max(1.0, reach_hi);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = target.a[i], y = target.b[i], z = target.c[i];
    const double h = std::hypot(x, y);
    const double dz = z - p.L1;
    const double r = std::hypot(h, dz);
    const double theta1 = std::atan2(-x, y);
    const double theta2 = std::atan2(dz, h);
    const double d = r - p.L2;
    // Fast path: off the axis, strictly inside the reach, and the principal branch in limits in
    // the representation solve() lists first (the lowest one within the limits).
    if (ik.canonical() && h > tol && r > reach_lo && r < reach_hi &&
        theta1 > -std::numbers::pi && theta1 >= p.theta1_lower && theta1 <= p.theta1_upper &&
        theta1 - kTwoPi < p.theta1_lower - 1e-12 && theta2 >= p.theta2_lower &&
        theta2 <= p.theta2_upper && theta2 - kTwoPi < p.theta2_lower - 1e-12) {
      q.a[i] = theta1;
      q.b[i] = theta2;
      q.c[i] = d;
      status[i] = IkStatus::solved;
      continue;
    }
    const IkResult result = ik.solve(Eigen::Vector3d(x, y, z));
    status[i] = result.status;
    if (result.solutions.empty()) {
      q.a[i] = q.b[i] = q.c[i] = 0.0;
    } else {
      const Eigen::VectorXd& s = result.solutions.front().q;
      q.a[i] = s[0];
      q.b[i] = s[1];
      q.c[i] = s[2];
    }
  }
}

}  // namespace armkin
