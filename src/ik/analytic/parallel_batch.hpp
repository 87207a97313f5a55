#pragma once
// Batches of the three-parallel family (the UR arms, read from the base): four targets at once,
// one per vector lane, from the pose to the preferred solution (every branch, the residual check
// of the nearest, its +-2 pi copies within limits). Only the regular case; the caller solves the
// other targets one at a time (AnalyticIk::solve_nearest). Internal to armkin.
#include <Eigen/Geometry>

#include "armkin/ik/analytic.hpp"
#include "parallel_roots.hpp"

namespace armkin::detail {

/// Four lanes.
inline constexpr int kBatchLanes = 4;

/// What the kernel needs of one chain, computed once: its own copy of the structure (the
/// constants point into it: neither copied nor moved once built).
struct ParallelBatchChain {
  explicit ParallelBatchChain(const AnalyticStructure& structure);
  ParallelBatchChain(const ParallelBatchChain&) = delete;
  ParallelBatchChain& operator=(const ParallelBatchChain&) = delete;

  AnalyticStructure s;
  ParallelConstants k;
  Eigen::Isometry3d M_inv = Eigen::Isometry3d::Identity();
  double centre_d = 0.0;  ///< h2^T (centre - p1): subproblem 4 of q1
  double A5 = 0.0, B5 = 0.0, C5 = 0.0, r5 = 0.0;  ///< subproblem 4 of q5: h2^T R5 h6
  /// |cos a| of the elbow beyond 1 + this: a miss solve_nearest does not follow either.
  double elbow_margin = 0.0;
  double axes[18], points[18], Mt[3];               ///< the residual check's chain
  bool continuous[6];  ///< a joint without two finite limits: its copy nearest the reference
  /// Whether the kernel serves this chain: the family read from the base, subproblems that turn
  /// with their angle, and finite limits within 1e6 rad spanning less than 6 pi (3 copies).
  bool usable = false;
};

/// Lane l's target pose T_root_tip and reference (chain order, rad: the seed clamped as
/// AnalyticIk does, or mid-limits).
struct BatchTargets {
  const Eigen::Isometry3d* T[kBatchLanes];
  double ref[6][kBatchLanes];
};

/// Lane l's preferred solution (chain order, rad) where solved[l].
struct BatchAnswers {
  double q[kBatchLanes][6];
  bool solved[kBatchLanes];
};

/// Solves the four lanes. A lane is solved when every subproblem has two exact, regular roots
/// (no singular wrist or shoulder, no elbow stretched), its nearest branch reaches the target on
/// the exact chain without polishing, has a copy of every joint within limits, and lies apart
/// from the other branches and from ties (so that solve_nearest, which decides those cases,
/// would pick it too).
void solve_parallel_batch(const ParallelBatchChain& chain, const BatchTargets& in,
                          BatchAnswers& out);

}  // namespace armkin::detail
