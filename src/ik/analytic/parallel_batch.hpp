#pragma once
// Batches of the three-parallel family (the UR arms, read from the base): eight targets at once,
// one per vector lane, from the pose to the preferred solution (every branch, then
// batch_choice.hpp's last steps). Only the regular case; the caller solves the other targets one
// at a time (AnalyticIk::solve_nearest). Internal to armkin.
#include <Eigen/Geometry>
#include <vector>

#include "armkin/ik/analytic.hpp"
#include "batch_choice.hpp"
#include "parallel_roots.hpp"

namespace armkin::detail {

/// Eight lanes.
inline constexpr int kBatchLanes = 8;

/// What the kernel reads of one chain, computed once. Only types whose layout is the same for
/// every instruction set (no Eigen::Isometry3d: the kernel is compiled for several, see
/// parallel_batch_kernel.hpp).
struct ParallelBatchChain {
  ParallelConstants k;
  BatchChoiceChain choice;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< axes 5 and 6's meeting point, m
  double M_inv_R[9] = {}, M_inv_t[3] = {};           ///< M^-1, row-major rotation
  double centre_d = 0.0;  ///< h2^T (centre - p1): subproblem 4 of q1
  double A5 = 0.0, B5 = 0.0, C5 = 0.0, r5 = 0.0;  ///< subproblem 4 of q5: h2^T R5 h6
  double phi3 = 0.0, phi5 = 0.0;  ///< q3 = phi3 +- a3, q5 = phi5 +- a5 (rad)
  /// |cos a| of the elbow beyond 1 + this: a miss solve_nearest does not follow either.
  double elbow_margin = 0.0;
  double reach_m = 0.0;        ///< a target farther from joint 1's point is left to the caller
  double rotation_slack = 0.0;  ///< ... and one with max |R^T R - I| above this, or det <= 0
  /// Whether the kernel serves this chain: the family read from the base, subproblems that turn
  /// with their angle, limits batch_choice_chain takes, spanning less than 6 pi where finite
  /// (solve_nearest keeps up to 4 copies of a joint: these have at most 3).
  bool usable = false;
};

/// The kernel's view of the chain s, with the reach bound and rotation tolerance of the targets it
/// takes.
ParallelBatchChain parallel_batch_chain(const AnalyticStructure& s, double reach_m,
                                        double rotation_slack);

/// Lane l's target pose T_root_tip (rotation R, row-major, and translation t, m) and reference
/// (chain order, rad: the seed clamped as AnalyticIk does, or mid-limits), a row of lanes each.
struct BatchTargets {
  double R[9][kBatchLanes], t[3][kBatchLanes];
  double ref[6][kBatchLanes];
};

/// Lane l's preferred solution: q[j][l] for chain joint j (rad) where bit l of `solved` is set.
struct BatchAnswers {
  double q[6][kBatchLanes];
  unsigned solved = 0;
};

/// Solves the eight lanes. A lane is solved when its target is a rotation (to rotation_slack)
/// within the reach bound, every subproblem has two exact, regular roots
/// or misses clearly (no singular wrist or shoulder, no elbow stretched) and
/// lane::choose_nearest is sure of its answer.
void solve_parallel_batch(const ParallelBatchChain& chain, const BatchTargets& in,
                          BatchAnswers& out);

/// One compiled variant of the kernel (tests compare them).
struct ParallelBatchVariant {
  const char* name;  ///< "baseline", "x86-64-v3" or "x86-64-v4"
  void (*solve)(const ParallelBatchChain&, const BatchTargets&, BatchAnswers&);
};
/// The variants this build has and this processor runs, the baseline first; solve_parallel_batch
/// calls the last.
std::vector<ParallelBatchVariant> parallel_batch_variants();

}  // namespace armkin::detail
