#include "batch_kernels.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "families.hpp"
#include "parallel_batch_kernel.hpp"
#include "spherical_batch_kernel.hpp"
#include "subproblems.hpp"

namespace armkin::detail {

#if ARMKIN_BATCH_VARIANTS
void solve_parallel_batch_v3(const ParallelBatchChain&, const BatchTargets&, BatchAnswers&);
void solve_parallel_batch_v4(const ParallelBatchChain&, const BatchTargets&, BatchAnswers&);
void solve_spherical_batch_v3(const SphericalBatchChain&, const BatchTargets&, BatchAnswers&);
void solve_spherical_batch_v4(const SphericalBatchChain&, const BatchTargets&, BatchAnswers&);
#endif

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
/// A wrist within this of singular (|h6 x R5^T h2| for the three-parallel family, |h4 x u| for
/// the spherical wrist; solve_nearest's thresholds are 1e-7 and 1e-9) is left to solve_nearest:
/// rounding could put it on either side, and the two closed forms' rounding grows apart there
/// (~1e-15 / this rad).
constexpr double kBatchSingular = 1e-5;
/// An elbow's miss (m) past which solve_nearest surely finds nothing on the exact chain, however
/// ideal the chain: it keeps a polished near miss within 1e-9 m of the target.
constexpr double kMissFloor = 1e-6;

/// How far (m) an elbow's miss of the ideal geometry may still reach the target on the exact
/// chain (solve_nearest follows misses up to kNearMiss): near a fold a miss grows as the square
/// root of the chain's gap to its ideal geometry (2e-4 m seen at 1e-5 m), here ten times that.
double elbow_reach_m(const AnalyticStructure& s, double reach_m) {
  if (!std::isfinite(s.ideal_gap_m)) return kNearMiss;
  return std::min(kNearMiss, kMissFloor + 10.0 * std::sqrt(s.ideal_gap_m * reach_m));
}

/// The parts of every chain, with its elbow.
BatchCommon batch_common(const AnalyticStructure& s, const ElbowTerms& elbow, double reach_m,
                         double rotation_slack) {
  BatchCommon ch;
  for (int i = 0; i < 6; ++i) ch.h[i] = s.h[i], ch.p[i] = s.p[i];
  ch.centre = s.centre;
  const Eigen::Isometry3d M_inv = s.M.inverse(Eigen::Isometry);
  for (int row = 0; row < 3; ++row) {
    for (int c = 0; c < 3; ++c) ch.M_inv_R[3 * row + c] = M_inv.linear()(row, c);
    ch.M_inv_t[row] = M_inv.translation()[row];
  }
  ch.centre_d = s.h[1].dot(s.centre - s.p[0]);
  ch.phi3 = std::atan2(elbow.s_phi, elbow.c_phi);
  // A miss of the elbow's subproblem 3 by delta (m) puts |cos a| beyond 1 by at most
  // delta (|p| + |q|) / r: beyond twice that for elbow_reach_m, the miss is surely farther.
  ch.elbow_margin = 2.0 * elbow_reach_m(s, reach_m) * (elbow.p.norm() + elbow.q.norm()) /
                    std::max(elbow.r, 1e-300);
  ch.reach_m = reach_m;
  ch.rotation_slack = rotation_slack;
  ch.choice = batch_choice_chain(s);
  return ch;
}

void solve_parallel_batch_baseline(const ParallelBatchChain& ch, const BatchTargets& in,
                                   BatchAnswers& out) {
  parallel_batch_kernel(ch, in, out);
}
void solve_spherical_batch_baseline(const SphericalBatchChain& ch, const BatchTargets& in,
                                    BatchAnswers& out) {
  spherical_batch_kernel(ch, in, out);
}

}  // namespace

BatchChoiceChain batch_choice_chain(const AnalyticStructure& s) {
  BatchChoiceChain ch;
  for (int j = 0; j < 6; ++j) {
    const double lo = s.lower[j], hi = s.upper[j];
    ch.lower[j] = lo;
    ch.upper[j] = hi;
    ch.continuous[j] = !std::isfinite(lo) || !std::isfinite(hi);
    ch.m_lo[j] = ch.continuous[j] ? 0.0 : std::ceil((lo - std::numbers::pi) / kTwoPi);
    ch.m_hi[j] = ch.continuous[j] ? 0.0 : std::floor((hi - std::numbers::pi) / kTwoPi);
    if (!ch.continuous[j]) {
      ch.usable = ch.usable && std::abs(lo) <= 1e6 && std::abs(hi) <= 1e6 && hi - lo < 3.0 * kTwoPi;
    }
    for (int r = 0; r < 3; ++r) ch.axes[3 * j + r] = s.h[j][r], ch.points[3 * j + r] = s.p[j][r];
  }
  for (int r = 0; r < 3; ++r) ch.Mt[r] = s.M.translation()[r];
  return ch;
}

BatchChain batch_chain(const AnalyticStructure& s, double reach_m, double rotation_slack) {
  BatchChain ch;
  ch.family = s.family;
  if (s.reversed) return ch;
  if (s.family == AnalyticFamily::three_parallel) {
    ParallelBatchChain& c = ch.parallel;
    c.k = parallel_constants(s, kBatchSingular);
    c.common = batch_common(s, c.k.elbow, reach_m, rotation_slack);
    const Subproblem4Terms q5 = subproblem4_terms(s.h[1], s.h[4], s.h[5]);
    c.A5 = q5.A;
    c.B5 = q5.B;
    c.C5 = q5.C;
    c.r5 = hypot_fast(c.A5, c.B5);
    c.phi5 = std::atan2(c.B5, c.A5);
    ch.usable = c.k.elbow.turns && c.r5 > 1e-9 && c.common.choice.usable;
  } else if (s.family == AnalyticFamily::spherical_wrist) {
    SphericalBatchChain& c = ch.spherical;
    c.elbow = elbow_terms(s.h[2], s.centre - s.p[2], s.p[1] - s.p[2]);
    c.w6 = perpendicular(s.h[5]);
    c.singular = kBatchSingular;
    c.common = batch_common(s, c.elbow, reach_m, rotation_slack);
    ch.usable = c.elbow.turns && c.common.choice.usable;
  }
  return ch;
}

std::vector<BatchVariant> batch_variants() {
  std::vector<BatchVariant> variants{
      {"baseline", solve_parallel_batch_baseline, solve_spherical_batch_baseline}};
#if ARMKIN_BATCH_VARIANTS
  // Eight lanes are one AVX-512 register in v4 (1.7x faster than v3's two AVX ones on a Zen 5
  // core). Both contract into fused multiply-adds.
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v3")) {
    variants.push_back({"x86-64-v3", solve_parallel_batch_v3, solve_spherical_batch_v3});
  }
  if (__builtin_cpu_supports("x86-64-v4")) {
    variants.push_back({"x86-64-v4", solve_parallel_batch_v4, solve_spherical_batch_v4});
  }
#endif
  return variants;
}

void solve_batch(const BatchChain& ch, const BatchTargets& in, BatchAnswers& out) {
  static const BatchVariant variant = batch_variants().back();
  if (ch.family == AnalyticFamily::three_parallel) {
    variant.parallel(ch.parallel, in, out);
  } else {
    variant.spherical(ch.spherical, in, out);
  }
}

}  // namespace armkin::detail
