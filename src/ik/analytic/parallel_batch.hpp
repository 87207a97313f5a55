#pragma once
// Batches of the three-parallel family (the UR arms, read from the base): four targets at once,
// one per vector lane, from the pose to the preferred solution (every branch, then
// batch_choice.hpp's last steps). Only the regular case; the caller solves the other targets one
// at a time (AnalyticIk::solve_nearest). Internal to armkin.
#include <Eigen/Geometry>

#include "armkin/ik/analytic.hpp"
#include "batch_choice.hpp"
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
  BatchChoiceChain choice;
  Eigen::Isometry3d M_inv = Eigen::Isometry3d::Identity();
  double centre_d = 0.0;  ///< h2^T (centre - p1): subproblem 4 of q1
  double A5 = 0.0, B5 = 0.0, C5 = 0.0, r5 = 0.0;  ///< subproblem 4 of q5: h2^T R5 h6
  double phi3 = 0.0, phi5 = 0.0;  ///< q3 = phi3 +- a3, q5 = phi5 +- a5 (rad)
  /// |cos a| of the elbow beyond 1 + this: a miss solve_nearest does not follow either.
  double elbow_margin = 0.0;
  /// Whether the kernel serves this chain: the family read from the base, subproblems that turn
  /// with their angle, limits batch_choice_chain takes, spanning less than 6 pi where finite
  /// (solve_nearest keeps up to 4 copies of a joint: these have at most 3).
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
/// or misses clearly (no singular wrist or shoulder, no elbow stretched) and
/// lane::choose_nearest is sure of its answer.
void solve_parallel_batch(const ParallelBatchChain& chain, const BatchTargets& in,
                          BatchAnswers& out);

}  // namespace armkin::detail
