// The listing of a closed form's solutions (src/ik/analytic/solution_set.cpp) against a plain
// reference: every +-2 pi copy of every joint within its limits (the closest one, invalid, when
// none is; the one nearest the reference for a continuous joint), every combination enumerated
// branch by branch with joint 0 fastest, std::stable_sort by (valid first, squared distance to
// the reference summed from joint 0, lexicographic q). Random branch sets of 1..16 branches with
// ties (equal distances, repeated values and branches), continuous and one-sided joints, joints
// with no copy within their limits, up to four copies a joint, and q orders of every fill path;
// the same result reused across solves of different sizes. Bits must agree, order and values.
// kCases random sets (~0.5 s in Release); raise kCases to soak.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "armkin/ik/result.hpp"
#include "ik/analytic/solution_set.hpp"

namespace armkin {
namespace {

using detail::ChainJoints;
using detail::PolishedBranch;

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * kPi;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kCases = 2000;

/// One joint's copies by the documented rule, found by scanning m.
struct Copies {
  std::vector<double> v;
  double excess = 0.0;
};

Copies reference_copies(double v, double lo, double hi, double ref) {
  Copies c;
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    c.v.push_back(v + kTwoPi * std::nearbyint((ref - v) / kTwoPi));
    return c;
  }
  double below = -kInf;
  for (double m = std::floor((lo - v) / kTwoPi) - 2.0; c.v.size() < 4; m += 1.0) {
    const double x = v + kTwoPi * m;
    if (x > hi) break;
    if (x < lo) below = x;
    if (x >= lo) c.v.push_back(x);
  }
  if (!c.v.empty()) return c;
  const double above = below + kTwoPi;  // the copy above the interval, as the library forms it
  const double excess_below = lo - below, excess_above = above - hi;
  c.v.push_back(excess_below <= excess_above ? below : above);
  c.excess = std::min(excess_below, excess_above);
  return c;
}

struct Case {
  std::vector<PolishedBranch> branches;
  double lower[6], upper[6], ref[6];
  int q_index[6];
  Eigen::VectorXd base;
};

std::vector<IkSolution> reference_solutions(const Case& c) {
  struct Entry {
    IkSolution s;
    double d2;
  };
  std::vector<Entry> all;
  for (const PolishedBranch& b : c.branches) {
    std::vector<Copies> joint;
    int worst = -1;
    double worst_excess = 0.0;
    for (int i = 0; i < 6; ++i) {
      joint.push_back(reference_copies(b.x[i], c.lower[i], c.upper[i], c.ref[i]));
      if (joint[i].excess > worst_excess) worst_excess = joint[i].excess, worst = i;
    }
    int index[6] = {};
    while (true) {
      Entry e;
      e.s.q = c.base;
      e.d2 = 0.0;
      for (int i = 0; i < 6; ++i) {
        const double q = joint[i].v[index[i]];
        e.s.q[c.q_index[i]] = q;
        e.d2 += (q - c.ref[i]) * (q - c.ref[i]);
      }
      e.s.valid = worst < 0;
      e.s.limit_joint = worst < 0 ? -1 : c.q_index[worst];
      e.s.limit_excess = worst_excess;
      e.s.singular = b.singular;
      e.s.position_error = b.position_error;
      e.s.orientation_error = b.orientation_error;
      all.push_back(e);
      int j = 0;
      while (j < 6 && ++index[j] == static_cast<int>(joint[j].v.size())) index[j++] = 0;
      if (j == 6) break;
    }
  }
  auto chain_q = [&](const Entry& e, int i) { return e.s.q[c.q_index[i]]; };
  std::stable_sort(all.begin(), all.end(), [&](const Entry& a, const Entry& b) {
    if (a.s.valid != b.s.valid) return a.s.valid;
    if (a.d2 != b.d2) return a.d2 < b.d2;
    for (int i = 0; i < 6; ++i) {
      if (chain_q(a, i) != chain_q(b, i)) return chain_q(a, i) < chain_q(b, i);
    }
    return false;
  });
  std::vector<IkSolution> out;
  for (Entry& e : all) out.push_back(std::move(e.s));
  return out;
}

std::uint64_t bits(double x) {
  return std::bit_cast<std::uint64_t>(x);
}

/// Empty when equal bit for bit; else where and how they differ.
std::string compare(const std::vector<IkSolution>& got, const std::vector<IkSolution>& want) {
  if (got.size() != want.size()) {
    return "count " + std::to_string(got.size()) + " vs " + std::to_string(want.size());
  }
  for (std::size_t k = 0; k < got.size(); ++k) {
    const IkSolution& a = got[k];
    const IkSolution& b = want[k];
    bool same = a.q.size() == b.q.size() && a.valid == b.valid && a.limit_joint == b.limit_joint &&
                bits(a.limit_excess) == bits(b.limit_excess) && a.singular == b.singular &&
                bits(a.position_error) == bits(b.position_error) &&
                bits(a.orientation_error) == bits(b.orientation_error);
    for (Eigen::Index i = 0; same && i < a.q.size(); ++i) same = bits(a.q[i]) == bits(b.q[i]);
    if (!same) return "solution " + std::to_string(k) + " of " + std::to_string(got.size());
  }
  return "";
}

/// A random set: each joint's limits of one kind (UR-like +-2 pi, +-pi, narrower than 2 pi,
/// +-4 pi: four copies, continuous, one-sided), values in (-pi, pi] with repeats across branches,
/// mirrored values about the reference (equal distances), repeated branches.
Case random_case(std::mt19937_64& rng, int n_branches) {
  auto uniform = [&](double a, double b) {
    return std::uniform_real_distribution<double>(a, b)(rng);
  };
  auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
  Case c;
  const bool big = pick(40) == 0;  // every joint with up to four copies: 4096 a branch
  if (big) n_branches = std::min(n_branches, 2);
  for (int i = 0; i < 6; ++i) {
    const int kind = big ? 4 : pick(7);
    double lo = -kTwoPi, hi = kTwoPi;
    if (kind == 1) lo = -kPi, hi = kPi;
    if (kind == 2) lo = uniform(-3.0, 1.0), hi = lo + uniform(0.2, 5.0);
    if (kind == 3) lo = -kInf, hi = kInf;
    if (kind == 4) lo = -4.0 * kPi + 0.01, hi = 4.0 * kPi;
    if (kind == 5) lo = pick(2) == 0 ? -kInf : -1.0, hi = lo == -kInf ? 2.0 : kInf;
    c.lower[i] = lo;
    c.upper[i] = hi;
  }
  const int ref_kind = pick(3);
  for (int i = 0; i < 6; ++i) {
    const bool finite = std::isfinite(c.lower[i]) && std::isfinite(c.upper[i]);
    c.ref[i] = ref_kind == 0             ? 0.0
               : ref_kind == 1 && finite ? 0.5 * (c.lower[i] + c.upper[i])
                                         : uniform(-2.0, 2.0);
  }
  for (int b = 0; b < n_branches; ++b) {
    PolishedBranch br;
    for (int i = 0; i < 6; ++i) br.x[i] = uniform(-kPi, kPi);
    if (b > 0) {
      const PolishedBranch& prev = c.branches[static_cast<std::size_t>(pick(b))];
      const int how = pick(6);
      if (how == 0) {
        br = prev;  // the same branch again (ties in distance and q: the earlier one first)
      } else if (how <= 2) {
        for (int i = 0; i < 6; ++i) {
          if (pick(2) == 0) br.x[i] = prev.x[i];  // repeated joint values
        }
      } else if (how == 3) {
        for (int i = 0; i < 6; ++i) {  // mirrored about the reference: equal distances
          br.x[i] = pick(2) == 0 ? prev.x[i] : 2.0 * c.ref[i] - prev.x[i];
          br.x[i] = std::clamp(br.x[i], -kPi + 1e-9, kPi);
        }
      }
    }
    br.position_error = pick(3) == 0 ? 0.0 : uniform(0.0, 1e-12);
    br.orientation_error = uniform(0.0, 1e-12);
    br.singular = pick(8) == 0;
    c.branches.push_back(br);
  }
  const int order = pick(4);
  int dof = 6;
  for (int i = 0; i < 6; ++i) {
    c.q_index[i] = order == 1 ? 5 - i : i;  // reversed chain
  }
  if (order == 2) {  // a locked joint 3 between the chain's joints 2 and 3
    dof = 7;
    for (int i = 3; i < 6; ++i) c.q_index[i] = i + 1;
  }
  if (order == 3) {  // no two chain neighbours next to each other in q
    const int spread[6] = {0, 2, 4, 1, 3, 5};
    std::copy(spread, spread + 6, c.q_index);
  }
  c.base = Eigen::VectorXd::Constant(dof, 0.25);
  return c;
}

void expect_matches_reference(const Case& c, std::vector<IkSolution>& out, int k) {
  const ChainJoints joints{c.lower, c.upper, c.q_index};
  detail::write_all_solutions(c.branches, joints, c.ref, c.base, out);
  const std::vector<IkSolution> want = reference_solutions(c);
  const std::string all = compare(out, want);
  EXPECT_EQ(all, "") << "case " << k << ", " << c.branches.size() << " branches";
  std::vector<IkSolution> nearest;
  detail::write_nearest_solution(c.branches, joints, c.ref, c.base, nearest);
  const std::vector<IkSolution> first(want.begin(), want.begin() + 1);
  EXPECT_EQ(compare(nearest, first), "") << "case " << k << " (nearest)";
}

TEST(AnalyticSolutionSet, EveryCopyInTheReferenceOrderBitForBit) {
  std::mt19937_64 rng(20261218);
  std::vector<IkSolution> out;  // reused: the sizes go up and down
  out.resize(3);
  out[1].q = Eigen::VectorXd::Zero(2);  // storage of another size
  for (int k = 0; k < kCases; ++k) {
    const Case c = random_case(rng, 1 + k % 16);
    expect_matches_reference(c, out, k);
    if (HasFailure()) return;
  }
}

TEST(AnalyticSolutionSet, EqualDistancesAndSkewedSpreads) {
  std::mt19937_64 rng(7);
  std::vector<IkSolution> out;
  // Every distance equal: 16 branches mirrored about the reference, continuous joints.
  Case equal;
  for (int i = 0; i < 6; ++i) equal.lower[i] = -kInf, equal.upper[i] = kInf, equal.ref[i] = 0.0;
  for (int i = 0; i < 6; ++i) equal.q_index[i] = i;
  equal.base = Eigen::VectorXd::Zero(6);
  const double a[6] = {0.3, -1.2, 2.5, 0.7, -0.1, 1.9};
  for (int b = 0; b < 16; ++b) {
    PolishedBranch br;
    for (int i = 0; i < 6; ++i) br.x[i] = (b >> (i % 4)) & 1 ? a[i] : -a[i];
    br.position_error = b;
    equal.branches.push_back(br);
  }
  expect_matches_reference(equal, out, 0);
  // Four tight clusters far apart: a joint limited to [-1e4, 1e4] keeps its four copies near
  // -1e4, the others (+-4 pi: four copies each) move the distance little, so each cluster
  // fills a few buckets and the insertion pass gives way to std::sort.
  Case skewed = random_case(rng, 2);
  for (int i = 0; i < 6; ++i) {
    skewed.lower[i] = -4.0 * kPi + 0.01, skewed.upper[i] = 4.0 * kPi, skewed.ref[i] = 0.0;
  }
  skewed.lower[0] = -1e4;
  skewed.upper[0] = 1e4;
  expect_matches_reference(skewed, out, 1);
  EXPECT_EQ(out.size(), 2u * 4096u);
  // No copy within the limits for any joint: every solution invalid.
  Case outside = random_case(rng, 9);
  for (int i = 0; i < 6; ++i) outside.lower[i] = 3.5, outside.upper[i] = 4.0;
  for (PolishedBranch& b : outside.branches) {
    for (double& x : b.x) x = std::clamp(x, -1.5, -1.0);  // x + 2 pi > 4.0
  }
  expect_matches_reference(outside, out, 2);
  ASSERT_EQ(out.size(), 9u);
  EXPECT_FALSE(out.front().valid);
}

// Once the largest set has been listed, smaller and larger ones (up to that size) reuse the
// storage: the q vectors of dropped solutions are kept per thread, not freed.
TEST(AnalyticSolutionSet, VaryingCountsAllocateNothingOnceWarm) {
  if (!testing::counts_allocations()) GTEST_SKIP() << "allocations are not counted in this build";
  std::mt19937_64 rng(3);
  std::vector<Case> cases;
  while (cases.size() < 40) {  // one q size: storage of another size is allocated again
    Case c = random_case(rng, 1 + static_cast<int>(cases.size()) % 16);
    std::vector<IkSolution> all;
    detail::write_all_solutions(c.branches, {c.lower, c.upper, c.q_index}, c.ref, c.base, all);
    // At most kMaxSpare (4096) spare vectors are kept per thread.
    if (c.base.size() == 6 && all.size() <= 1000) cases.push_back(std::move(c));
  }
  std::vector<IkSolution> out;
  for (const Case& c : cases) {  // warm: every size seen
    detail::write_all_solutions(c.branches, {c.lower, c.upper, c.q_index}, c.ref, c.base, out);
  }
  std::size_t largest = 0;
  for (const Case& c : cases) {
    detail::write_all_solutions(c.branches, {c.lower, c.upper, c.q_index}, c.ref, c.base, out);
    largest = std::max(largest, out.size());
  }
  out.reserve(largest);
  const long before = testing::thread_allocations();
  for (int round = 0; round < 3; ++round) {
    for (const Case& c : cases) {
      detail::write_all_solutions(c.branches, {c.lower, c.upper, c.q_index}, c.ref, c.base, out);
      detail::write_nearest_solution(c.branches, {c.lower, c.upper, c.q_index}, c.ref, c.base, out);
    }
  }
  EXPECT_EQ(testing::thread_allocations() - before, 0);
}

}  // namespace
}  // namespace armkin
