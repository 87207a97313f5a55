// Fuzz target "rrp_ik": the closed form of the RRP arm and its batch version, with fuzzed
// parameters (sometimes absurd), targets aimed at its edge cases (base axis, shoulder, inner and
// outer boundary within 1e-12) or anywhere (NaN, inf, huge, denormal), and seeds.
#include <fmt/format.h>

#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "../fuzz_input.hpp"
#include "../fuzz_targets.hpp"
#include "armkin/error.hpp"
#include "armkin/ik/rrp.hpp"
#include "armkin/ik/rrp_batch.hpp"
#include "ik_checks.hpp"

namespace armkin::fuzz {

namespace {

RrpParameters fuzzed_parameters(FuzzInput& in) {
  RrpParameters p;
  const int changes = in.integer(0, 8);
  for (int i = 0; i < changes; ++i) {
    switch (in.integer(0, 7)) {
      case 0:
        p.L1 = in.any_double(p.L1);
        break;
      case 1:
        p.L2 = in.any_double(p.L2);
        break;
      case 2:
        p.theta1_lower = in.any_double(p.theta1_lower, 10.0);
        break;
      case 3:
        p.theta1_upper = in.any_double(p.theta1_upper, 10.0);
        break;
      case 4:
        p.theta2_lower = in.any_double(p.theta2_lower, 10.0);
        break;
      case 5:
        p.theta2_upper = in.any_double(p.theta2_upper, 10.0);
        break;
      case 6:
        p.d_lower = in.any_double(-p.L2, 1.0);
        break;
      default:
        p.d_upper = in.any_double(p.d_upper, 1.0);
        break;
    }
  }
  return p;
}

/// A target aimed at one of the arm's edge cases, or anywhere.
Eigen::Vector3d fuzzed_target(FuzzInput& in, const RrpParameters& p) {
  const double reach_lo = p.L2 + p.d_lower, reach_hi = p.L2 + p.d_upper;
  const double azimuth = in.uniform(-std::numbers::pi, std::numbers::pi);
  const double elevation = in.uniform(-std::numbers::pi / 2, std::numbers::pi / 2);
  auto around_shoulder = [&](double r) {
    return Eigen::Vector3d(r * std::cos(elevation) * std::cos(azimuth),
                           r * std::cos(elevation) * std::sin(azimuth),
                           p.L1 + r * std::sin(elevation));
  };
  switch (in.integer(0, 6)) {
    case 0:  // anywhere at all
      return {in.any_double(), in.any_double(), in.any_double()};
    case 1:  // on (or within a few ulps of) the base axis
      return {in.any_double(0.0, 1e-11), in.any_double(0.0, 1e-11), in.any_double(p.L1)};
    case 2:  // at (or next to) the shoulder
      return {in.any_double(0.0, 1e-11), in.any_double(0.0, 1e-11), in.any_double(p.L1, 1e-11)};
    case 3:  // on the outer boundary, within 1e-12 relative
      return around_shoulder(reach_hi * (1.0 + in.uniform(-2e-12, 2e-12)));
    case 4:  // on the inner boundary
      return around_shoulder(reach_lo * (1.0 + in.uniform(-2e-12, 2e-12)));
    case 5:  // inside the workspace
      return around_shoulder(in.uniform(reach_lo, reach_hi));
    default:  // a huge or tiny radius
      return around_shoulder(in.any_double(reach_hi, 1e300));
  }
}

}  // namespace

void fuzz_rrp_ik(const std::uint8_t* data, std::size_t size) {
  FuzzInput in(data, size);
  const RrpParameters p = fuzzed_parameters(in);
  std::optional<RrpIk> ik;
  try {
    ik.emplace(p);
  } catch (const Error&) {
    return;  // absurd parameters are refused, with a message
  }
  const int n = in.integer(1, 8);
  std::vector<double> x(n), y(n), z(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d target = fuzzed_target(in, p);
    x[i] = target.x();
    y[i] = target.y();
    z[i] = target.z();
    std::optional<Eigen::Vector3d> seed;
    if (in.flag()) seed = Eigen::Vector3d(in.any_double(), in.any_double(), in.any_double());
    const IkResult result = ik->solve(target, seed);
    check_rrp_result(*ik, result, target);
  }

  // The batch gives the status of solve() and its first solution: bit for bit where the batch
  // falls back to solve(), within 1e-12 on its vectorised fast path (src/ik/rrp_batch_kernels.cpp:
  // its atan2 and hypot are not std's; angles relative to themselves, d relative to the reach,
  // as RrpBatch.AgreesWithScalarSolveEverywhere checks).
  auto close = [](double a, double b, double scale) { return std::abs(a - b) <= 1e-12 * scale; };
  std::vector<double> t1(n), t2(n), d(n);
  std::vector<IkStatus> status(n);
  rrp_ik_batch(*ik, Columns3{x, y, z}, MutableColumns3{t1, t2, d}, status);
  for (int i = 0; i < n; ++i) {
    const IkResult r = ik->solve(Eigen::Vector3d(x[i], y[i], z[i]));
    const std::string where = fmt::format("rrp_ik_batch row {} ({}, {}, {})", i, x[i], y[i], z[i]);
    expect(status[i] == r.status, fmt::format("{}: status {}, solve says {}", where,
                                              to_string(status[i]), to_string(r.status)));
    const Eigen::Vector3d q(t1[i], t2[i], d[i]);
    expect(q.allFinite(), where + ": a non-finite joint value");
    if (r.solutions.empty()) {
      expect(q.isZero(0.0), where + ": joints not 0 without a solution");
    } else {
      const Eigen::Vector3d sq = r.solutions.front().q;
      expect(close(q[0], sq[0], std::abs(sq[0])) && close(q[1], sq[1], std::abs(sq[1])) &&
                 close(q[2], sq[2], std::abs(p.L2 + sq[2])),
             fmt::format("{}: batch q ({}, {}, {}) differs from solve ({}, {}, {})", where, q[0],
                         q[1], q[2], sq[0], sq[1], sq[2]));
    }
  }
}

}  // namespace armkin::fuzz
