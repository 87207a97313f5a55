#include "parallel_batch.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "families.hpp"
#include "parallel_batch_kernel.hpp"
#include "subproblems.hpp"

namespace armkin::detail {

#if ARMKIN_BATCH_VARIANTS
void solve_parallel_batch_v3(const ParallelBatchChain& chain, const BatchTargets& in,
                             BatchAnswers& out);
void solve_parallel_batch_v4(const ParallelBatchChain& chain, const BatchTargets& in,
                             BatchAnswers& out);
#endif

BatchChoiceChain batch_choice_chain(const AnalyticStructure& s) {
  BatchChoiceChain ch;
  for (int j = 0; j < 6; ++j) {
    const double lo = s.lower[j], hi = s.upper[j];
    ch.lower[j] = lo;
    ch.upper[j] = hi;
    ch.continuous[j] = !std::isfinite(lo) || !std::isfinite(hi);
    ch.m_lo[j] = ch.continuous[j] ? 0.0 : std::ceil((lo - std::numbers::pi) / kTwoPi);
    ch.m_hi[j] = ch.continuous[j] ? 0.0 : std::floor((hi - std::numbers::pi) / kTwoPi);
    if (!ch.continuous[j]) ch.usable = ch.usable && std::abs(lo) <= 1e6 && std::abs(hi) <= 1e6;
    for (int r = 0; r < 3; ++r) ch.axes[3 * j + r] = s.h[j][r], ch.points[3 * j + r] = s.p[j][r];
  }
  for (int r = 0; r < 3; ++r) ch.Mt[r] = s.M.translation()[r];
  return ch;
}

ParallelBatchChain parallel_batch_chain(const AnalyticStructure& s, double reach_m,
                                        double rotation_slack) {
  ParallelBatchChain ch;
  ch.reach_m = reach_m;
  ch.rotation_slack = rotation_slack;
  // A hundred times solve_nearest's threshold of a singular wrist: a target near it, which
  // rounding could put on either side, and where the two closed forms' rounding grows apart
  // (~1e-15 / |h6 x R5^T h2| rad), is left to solve_nearest.
  ch.k = parallel_constants(s, 100.0 * kSingularFromRoot);
  ch.choice = batch_choice_chain(s);
  ch.centre = s.centre;
  const Eigen::Isometry3d M_inv = s.M.inverse(Eigen::Isometry);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) ch.M_inv_R[3 * r + c] = M_inv.linear()(r, c);
    ch.M_inv_t[r] = M_inv.translation()[r];
  }
  ch.centre_d = s.h[1].dot(s.centre - s.p[0]);
  const Eigen::Vector3d kxp = s.h[4].cross(s.h[5]);
  ch.A5 = -s.h[1].dot(s.h[4].cross(kxp));
  ch.B5 = s.h[1].dot(kxp);
  ch.C5 = s.h[1].dot(s.h[4]) * s.h[4].dot(s.h[5]);
  ch.r5 = hypot_fast(ch.A5, ch.B5);
  ch.phi5 = std::atan2(ch.B5, ch.A5);
  ch.phi3 = std::atan2(ch.k.s_phi, ch.k.c_phi);
  // A miss of the elbow's subproblem 3 by delta (m) puts |cos a| beyond 1 by at least
  // delta r / (|P| + |Q|); solve_nearest follows a miss up to kNearMiss, twice that is sure.
  ch.elbow_margin =
      2.0 * kNearMiss * (ch.k.P.norm() + ch.k.Q.norm()) / std::max(ch.k.r, 1e-300);
  ch.usable = s.family == AnalyticFamily::three_parallel && !s.reversed && ch.k.turns &&
              ch.r5 > 1e-9 && ch.choice.usable;
  for (int j = 0; j < 6; ++j) {
    ch.usable = ch.usable && (ch.choice.continuous[j] || s.upper[j] - s.lower[j] < 3.0 * kTwoPi);
  }
  return ch;
}

namespace {

void solve_parallel_batch_baseline(const ParallelBatchChain& ch, const BatchTargets& in,
                                   BatchAnswers& out) {
  parallel_batch_kernel(ch, in, out);
}

}  // namespace

std::vector<ParallelBatchVariant> parallel_batch_variants() {
  std::vector<ParallelBatchVariant> variants{{"baseline", solve_parallel_batch_baseline}};
#if ARMKIN_BATCH_VARIANTS
  // Eight lanes are one AVX-512 register in v4 (1.7x faster than v3's two AVX ones on a Zen 5
  // core). Both contract into fused multiply-adds.
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v3")) variants.push_back({"x86-64-v3", solve_parallel_batch_v3});
  if (__builtin_cpu_supports("x86-64-v4")) variants.push_back({"x86-64-v4", solve_parallel_batch_v4});
#endif
  return variants;
}

void solve_parallel_batch(const ParallelBatchChain& ch, const BatchTargets& in, BatchAnswers& out) {
  static const auto solve = parallel_batch_variants().back().solve;
  solve(ch, in, out);
}

}  // namespace armkin::detail
