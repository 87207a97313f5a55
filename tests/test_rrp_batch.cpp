// The vectorised RRP batch path (src/ik/rrp_batch_kernels.cpp) against the scalar one: the
// status of RrpIk::solve(target) and its first solution within 1e-12 for every point of millions
// of random and adversarial targets, over several arms; FK against rrp_tool_position; and every
// compiled instruction-set variant against the others.
#include <gtest/gtest.h>

#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "armkin/ik/rrp.hpp"
#include "armkin/ik/rrp_batch.hpp"
#include "armkin/robots/rrp.hpp"
#include "detail/sincos.hpp"
#include "ik/rrp_batch_kernels.hpp"

namespace armkin {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kBound = 1e-12;  // the batch path's promise, relative

long points_per_arm() {
  const char* value = std::getenv("ARMKIN_RRP_BATCH_POINTS");
  return value ? std::strtol(value, nullptr, 10) : 300'000;
}

struct Targets {
  std::vector<double> x, y, z;
  void add(double a, double b, double c) { x.push_back(a), y.push_back(b), z.push_back(c); }
  void add_polar(const RrpParameters& p, double theta1, double theta2, double radius) {
    add(-radius * std::cos(theta2) * std::sin(theta1), radius * std::cos(theta2) * std::cos(theta1),
        p.L1 + radius * std::sin(theta2));
  }
  size_t size() const { return x.size(); }
};

// Random targets in and around the workspace, then the adversarial ones: on and near the base
// axis, on the reach boundaries and the joint limits to the last bits, tiny and huge, signed
// zeros, non-finite.
Targets targets_for(const RrpParameters& p, long random_count, std::uint64_t seed) {
  Targets t;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double reach_lo = p.L2 + p.d_lower, reach_hi = p.L2 + p.d_upper;
  const double span = std::max(std::abs(reach_lo), std::abs(reach_hi));
  const double tol = RrpIk::kTolerance * std::max(1.0, reach_hi);
  auto angle = [&] { return -4.0 + 8.0 * u(rng); };
  for (long i = 0; i < random_count; ++i) {
    if (i % 3 == 2) {  // a box around the shoulder
      t.add(span * (2.4 * u(rng) - 1.2), span * (2.4 * u(rng) - 1.2),
            p.L1 + span * (2.4 * u(rng) - 1.2));
    } else {  // a shell around the reach
      t.add_polar(p, angle(), angle(), reach_lo + (reach_hi - reach_lo) * (1.2 * u(rng) - 0.1));
    }
  }
  const double tiny[] = {0.0,
                         -0.0,
                         5e-324,
                         -5e-324,
                         1e-300,
                         -1e-300,
                         1e-13,
                         -1e-13,
                         tol,
                         -tol,
                         tol * (1 + 1e-15),
                         tol * (1 - 1e-15),
                         tol * (1 + 1e-13),
                         tol * (1 + 2e-14),
                         -tol * (1 + 2e-14)};
  // On and near the base axis, at radii across the reach.
  for (double a : tiny) {
    for (double b : tiny) {
      for (double dz : {0.0, -0.0, 0.5 * reach_hi, -0.5 * reach_hi, reach_lo, reach_hi, 1e-300}) {
        t.add(a, b, p.L1 + dz);
        t.add(a, 0.5 * reach_hi + b, p.L1 + dz);
      }
    }
  }
  // The reach boundaries to the last bits (and the tolerance band around them).
  for (double radius : {reach_lo, reach_hi, reach_lo - tol, reach_hi + tol, -reach_lo}) {
    for (int k = -40; k <= 40; ++k) {
      const double r = radius * (1.0 + k * 1e-16) + (k % 3) * 1e-17;
      t.add_polar(p, angle(), angle(), r);
      t.add_polar(p, angle(), angle(), std::nextafter(r, k < 0 ? -kInf : kInf));
    }
  }
  // The joint limits (and +-pi, +-pi/2) to the last bits, inside the reach.
  const double mid = 0.5 * (reach_lo + reach_hi);
  const double edges1[] = {p.theta1_lower, p.theta1_upper, kPi, -kPi, 0.0};
  const double edges2[] = {p.theta2_lower, p.theta2_upper, kPi / 2, -kPi / 2, 0.0};
  for (int k = -30; k <= 30; ++k) {
    const double e = k * 2e-16;
    for (double a : edges1) t.add_polar(p, a + e, 0.3 * angle(), mid);
    for (double b : edges2) t.add_polar(p, angle(), b + e, mid);
    for (double a : edges1) {
      for (double b : edges2) t.add_polar(p, a + e, b - e, mid);
    }
  }
  // Tiny and huge targets, and where squares overflow.
  for (double scale :
       {1e-300, 1e-160, 1e-20, 1e20, 1e150, 1e154, 1.3e154, 1.4e154, 1e200, 1e300, DBL_MAX}) {
    for (int k = 0; k < 20; ++k) {
      t.add_polar(p, angle(), angle(), scale * (0.5 + u(rng)));
      t.add(scale * (2 * u(rng) - 1), scale * (2 * u(rng) - 1), scale * (2 * u(rng) - 1));
    }
  }
  // Signed zeros and non-finite coordinates.
  const double special[] = {0.0, -0.0, kNaN, kInf, -kInf, 0.4, -0.4, p.L1};
  for (double a : special) {
    for (double b : special) {
      for (double c : special) t.add(a, b, c);
    }
  }
  return t;
}

double relative(double value, double reference, double magnitude) {
  return std::abs(value - reference) / std::max(magnitude, DBL_MIN);
}

struct Worst {
  double angle = 0.0, d = 0.0;
  size_t fast = 0, points = 0;
};

// rrp_ik_batch against solve() at every target: the same status, joints 0 without a solution,
// else the first solution within kBound (angles relative to themselves, d to max(|d|, |L2 + d|)).
Worst check_ik_batch(const RrpIk& ik, const Targets& t) {
  const size_t n = t.size();
  std::vector<double> q1(n), q2(n), qd(n);
  std::vector<IkStatus> status(n);
  rrp_ik_batch(ik, {t.x, t.y, t.z}, {q1, q2, qd}, status);
  Worst worst;
  worst.points = n;
  int failures = 0;
  for (size_t i = 0; i < n && failures < 10; ++i) {
    const IkResult r = ik.solve(Eigen::Vector3d(t.x[i], t.y[i], t.z[i]));
    const std::string where = "target (" + std::to_string(t.x[i]) + ", " + std::to_string(t.y[i]) +
                              ", " + std::to_string(t.z[i]) + ") #" + std::to_string(i);
    if (status[i] != r.status) {
      ADD_FAILURE() << where << ": batch " << to_string(status[i]) << ", solve "
                    << to_string(r.status);
      ++failures;
      continue;
    }
    if (r.solutions.empty()) {
      if (!(q1[i] == 0.0 && q2[i] == 0.0 && qd[i] == 0.0)) {
        ADD_FAILURE() << where << ": joints not 0 without a solution";
        ++failures;
      }
      continue;
    }
    const Eigen::VectorXd& s = r.solutions.front().q;
    const double e1 = relative(q1[i], s[0], std::abs(s[0]));
    const double e2 = relative(q2[i], s[1], std::abs(s[1]));
    const double ed =
        relative(qd[i], s[2], std::max(std::abs(s[2]), std::abs(ik.parameters().L2 + s[2])));
    if (!(e1 <= kBound && e2 <= kBound && ed <= kBound)) {
      ADD_FAILURE() << where << ": batch (" << q1[i] << ", " << q2[i] << ", " << qd[i]
                    << ") vs solve (" << s[0] << ", " << s[1] << ", " << s[2] << ")";
      ++failures;
    }
    worst.angle = std::max({worst.angle, e1, e2});
    worst.d = std::max(worst.d, ed);
  }
  // How many the fast path decided (so that the comparison above covers it).
  if (ik.canonical()) {
    detail::rrp_ik_kernel(detail::rrp_simd_selected(), detail::rrp_ik_fast(ik.parameters()),
                          t.x.data(), t.y.data(), t.z.data(), q1.data(), q2.data(), qd.data(),
                          status.data(), n);
    for (IkStatus s : status) worst.fast += s != detail::kRrpIkPending;
  }
  return worst;
}

std::vector<std::pair<std::string, RrpParameters>> arms() {
  std::vector<std::pair<std::string, RrpParameters>> out;
  out.emplace_back("default", RrpParameters{});
  RrpParameters limited;  // limits inside the circle, so that outside_limits happens
  limited.theta1_lower = -2.5, limited.theta1_upper = 2.0;
  limited.theta2_lower = -0.3, limited.theta2_upper = 1.2;
  limited.d_lower = 0.05;
  out.emplace_back("limited", limited);
  RrpParameters reversing;  // the boom may pass through the shoulder: four branches
  reversing.d_lower = -0.9;
  reversing.theta2_lower = -kPi, reversing.theta2_upper = kPi;
  out.emplace_back("reversing", reversing);
  RrpParameters turns;  // several turns of theta1: solve() lists the lowest representation
  turns.theta1_lower = -3 * kPi, turns.theta1_upper = 0.5;
  out.emplace_back("turns", turns);
  RrpParameters tiny;  // smaller than the tolerance
  tiny.L1 = 1e-9, tiny.L2 = 2e-13, tiny.d_lower = 0.0, tiny.d_upper = 5e-13;
  out.emplace_back("tiny", tiny);
  RrpParameters huge;
  huge.L1 = 1e6, huge.L2 = 3e7, huge.d_lower = 1e3, huge.d_upper = 5e7;
  out.emplace_back("huge", huge);
  RrpParameters flat;  // L1 = 0, L2 = 0, theta2 only upwards from 0
  flat.L1 = 0.0, flat.L2 = 0.0, flat.d_lower = 0.0, flat.d_upper = 1.0;
  flat.theta2_lower = 0.0;
  out.emplace_back("flat", flat);
  return out;
}

TEST(RrpBatchVectorised, AgreesWithScalarSolveOnMillionsOfTargets) {
  double worst_angle = 0.0, worst_d = 0.0;
  size_t points = 0, fast = 0;
  std::uint64_t seed = 100;
  for (const auto& [name, p] : arms()) {
    SCOPED_TRACE(name);
    const RrpIk ik(p);
    const Worst w = check_ik_batch(ik, targets_for(p, points_per_arm(), ++seed));
    worst_angle = std::max(worst_angle, w.angle);
    worst_d = std::max(worst_d, w.d);
    points += w.points;
    fast += w.fast;
    std::cout << "  " << name << ": " << w.points << " targets, " << w.fast
              << " by the fast path; worst relative error angle " << w.angle << ", d " << w.d
              << "\n";
    // (The "turns" and "tiny" arms have next to no fast-path point: theta1's first turn lies
    // below -pi, and the whole arm within the tolerance of its axis.)
    if (name != "turns" && name != "tiny") {
      EXPECT_GT(w.fast, w.points / 4) << "the fast path is not exercised";
    }
  }
  RecordProperty("worst_relative_angle", std::to_string(worst_angle));
  RecordProperty("worst_relative_d", std::to_string(worst_d));
  std::cout << "  all: " << points << " targets, " << fast << " by the fast path ("
            << to_string(detail::rrp_simd_selected()) << "); worst relative error angle "
            << worst_angle << ", d " << worst_d << "\n";
  EXPECT_LE(worst_angle, kBound);
  EXPECT_LE(worst_d, kBound);
}

TEST(RrpBatchVectorised, NonCanonicalArmsGoToTheScalarSolverExactly) {
  RrpStructure structure;
  structure.T_root_base.translation() = Eigen::Vector3d(0.1, -0.2, 0.05);
  structure.theta2_offset = 0.1;
  const RrpIk ik(structure);
  ASSERT_FALSE(ik.canonical());
  const Targets t = targets_for(structure.parameters, 2000, 7);
  const size_t n = t.size();
  std::vector<double> q1(n), q2(n), qd(n);
  std::vector<IkStatus> status(n);
  rrp_ik_batch(ik, {t.x, t.y, t.z}, {q1, q2, qd}, status);
  for (size_t i = 0; i < n; ++i) {
    const IkResult r = ik.solve(Eigen::Vector3d(t.x[i], t.y[i], t.z[i]));
    ASSERT_EQ(status[i], r.status) << i;
    const Eigen::Vector3d q(q1[i], q2[i], qd[i]);
    ASSERT_EQ(
        q, r.solutions.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(r.solutions.front().q))
        << i;
  }
}

// Configurations for FK: in and far beyond the joint ranges, the sincos range limit, non-finite.
void fk_configurations(std::vector<double>& t1, std::vector<double>& t2, std::vector<double>& d) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 1'000'000; ++i) {
    const double scale = i % 10 == 0 ? 1e5 : 4.0;
    t1.push_back(scale * u(rng)), t2.push_back(scale * u(rng)), d.push_back(0.5 * u(rng));
  }
  const double special[] = {0.0,     -0.0,  1e5,   -1e5, std::nextafter(1e5, 2e5),
                            1e6,     1e300, kNaN,  kInf, -kInf,
                            kPi / 2, kPi,   1e-300};
  for (double a : special) {
    for (double b : special) {
      for (double c : {0.0, 0.2, -0.3, 1e300, kNaN})
        t1.push_back(a), t2.push_back(b), d.push_back(c);
    }
  }
}

TEST(RrpBatchVectorised, ForwardKinematicsWithinTheBoundOfTheScalarClosedForm) {
  for (const auto& [name, p] : arms()) {
    SCOPED_TRACE(name);
    std::vector<double> t1, t2, d;
    fk_configurations(t1, t2, d);
    const size_t n = t1.size();
    std::vector<double> x(n), y(n), z(n);
    rrp_fk_batch(p, {t1, t2, d}, {x, y, z});
    double worst = 0.0;
    int failures = 0;
    for (size_t i = 0; i < n && failures < 10; ++i) {
      const Eigen::Vector3d e = rrp_tool_position(p, Eigen::Vector3d(t1[i], t2[i], d[i]));
      const double reach = std::abs(p.L2 + d[i]);
      const double err = std::max({relative(x[i], e.x(), reach), relative(y[i], e.y(), reach),
                                   relative(z[i], e.z(), std::abs(p.L1) + reach)});
      const bool nan_ok = std::isnan(x[i]) == std::isnan(e.x()) &&
                          std::isnan(y[i]) == std::isnan(e.y()) &&
                          std::isnan(z[i]) == std::isnan(e.z());
      if (!nan_ok || (e.allFinite() && !(err <= kBound))) {
        ADD_FAILURE() << "q (" << t1[i] << ", " << t2[i] << ", " << d[i] << "): batch (" << x[i]
                      << ", " << y[i] << ", " << z[i] << ") vs (" << e.transpose() << ")";
        ++failures;
      }
      if (e.allFinite()) worst = std::max(worst, err);
    }
    std::cout << "  " << name << ": FK worst relative error " << worst << "\n";
    EXPECT_LE(worst, kBound);
  }
}

// Every variant this processor runs: the same statuses; AVX2 and AVX-512 the same bits (both
// fuse through std::fma, nothing else is fused); the baseline (no FMA) within a few ulp.
TEST(RrpBatchVectorised, InstructionSetVariantsAgree) {
  using detail::RrpSimd;
  std::vector<RrpSimd> variants;
  for (RrpSimd s : {RrpSimd::baseline, RrpSimd::avx2, RrpSimd::avx512}) {
    if (detail::rrp_simd_supported(s)) variants.push_back(s);
  }
  std::cout << "  variants run here:";
  for (RrpSimd s : variants) std::cout << " " << to_string(s);
  std::cout << " (selected: " << to_string(detail::rrp_simd_selected()) << ")\n";
  ASSERT_EQ(variants.back(), detail::rrp_simd_selected());
  auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  for (const auto& [name, p] : arms()) {
    SCOPED_TRACE(name);
    const Targets t = targets_for(p, 20000, 5);
    const size_t n = t.size();
    const detail::RrpIkFast fast = detail::rrp_ik_fast(p);
    std::vector<double> t1, t2, d;
    fk_configurations(t1, t2, d);
    const size_t m = t1.size();
    struct Out {
      std::vector<double> q1, q2, qd, x, y, z;
      std::vector<IkStatus> status;
      bool large = false;
    };
    std::vector<Out> out(variants.size());
    for (size_t v = 0; v < variants.size(); ++v) {
      Out& o = out[v];
      o.q1.resize(n), o.q2.resize(n), o.qd.resize(n), o.status.resize(n);
      o.x.resize(m), o.y.resize(m), o.z.resize(m);
      detail::rrp_ik_kernel(variants[v], fast, t.x.data(), t.y.data(), t.z.data(), o.q1.data(),
                            o.q2.data(), o.qd.data(), o.status.data(), n);
      o.large = detail::rrp_fk_kernel(variants[v], p, t1.data(), t2.data(), d.data(), o.x.data(),
                                      o.y.data(), o.z.data(), m);
    }
    const Out& ref = out.back();
    for (size_t v = 0; v + 1 < variants.size(); ++v) {
      const Out& o = out[v];
      const bool same_bits = variants[v] != RrpSimd::baseline;  // both fused
      EXPECT_EQ(o.large, ref.large);
      int failures = 0;
      for (size_t i = 0; i < n && failures < 5; ++i) {
        const bool ok =
            o.status[i] == ref.status[i] &&
            (same_bits ? bits(o.q1[i]) == bits(ref.q1[i]) && bits(o.q2[i]) == bits(ref.q2[i]) &&
                             bits(o.qd[i]) == bits(ref.qd[i])
                       : relative(o.q1[i], ref.q1[i], std::abs(ref.q1[i])) <= 1e-15 &&
                             relative(o.q2[i], ref.q2[i], std::abs(ref.q2[i])) <= 1e-15 &&
                             std::abs(o.qd[i] - ref.qd[i]) <=
                                 1e-15 * (std::abs(ref.qd[i]) + std::abs(p.L2)));
        if (!ok) {
          ADD_FAILURE() << to_string(variants[v]) << " vs " << to_string(variants.back())
                        << " IK at target #" << i;
          ++failures;
        }
      }
      for (size_t i = 0; i < m && failures < 5; ++i) {
        if (!(std::abs(t1[i]) <= detail::kSincosRangeLimit &&
              std::abs(t2[i]) <= detail::kSincosRangeLimit)) {
          continue;  // left to libm by the caller
        }
        const double scale = std::abs(p.L1) + std::abs(p.L2 + d[i]);
        const double ex = o.x[i] - ref.x[i], ey = o.y[i] - ref.y[i], ez = o.z[i] - ref.z[i];
        const bool ok =
            same_bits ? bits(o.x[i]) == bits(ref.x[i]) && bits(o.y[i]) == bits(ref.y[i]) &&
                            bits(o.z[i]) == bits(ref.z[i])
                      : (std::isnan(scale) ||
                         std::max({std::abs(ex), std::abs(ey), std::abs(ez)}) <= 2e-15 * scale);
        if (!ok) {
          ADD_FAILURE() << to_string(variants[v]) << " vs " << to_string(variants.back())
                        << " FK at configuration #" << i;
          ++failures;
        }
      }
    }
  }
}

}  // namespace
}  // namespace armkin
