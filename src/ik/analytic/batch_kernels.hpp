#pragma once
// Batches of the closed forms read from the base, eight targets at once, one per vector lane,
// from the pose to the preferred solution (every branch, then batch_choice.hpp's last steps): the
// three-parallel family (the UR arms; parallel_batch_kernel.hpp) and the spherical wrist
// (spherical_batch_kernel.hpp). Only the regular case; the caller solves the other targets one at
// a time (AnalyticIk::solve_nearest). Internal to armkin.
#include <Eigen/Geometry>
#include <vector>

#include "armkin/ik/analytic.hpp"
#include "batch_choice.hpp"
#include "parallel_roots.hpp"

namespace armkin::detail {

/// Eight lanes.
inline constexpr int kBatchLanes = 8;

// What the kernels read of a chain, computed once. Only types whose layout is the same for every
// instruction set (no Eigen::Isometry3d: the kernels are compiled for several, see
// parallel_batch_kernel.hpp).

/// The targets every kernel takes, and the parts of every chain: M^-1, joint 1's subproblem 4,
/// the elbow's subproblem 3, the limits and residual chain.
struct BatchCommon {
  Eigen::Vector3d h[6], p[6];  ///< the chain's axes and points (root frame, m)
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< the point subproblem 4 of q1 aims at, m
  double M_inv_R[9] = {}, M_inv_t[3] = {};           ///< M^-1, row-major rotation
  double centre_d = 0.0;                             ///< h2^T (centre - p1): subproblem 4 of q1
  double phi3 = 0.0;                                 ///< q3 = phi3 +- a3 (rad)
  /// |cos a| of the elbow beyond 1 + this: a miss solve_nearest does not follow either.
  double elbow_margin = 0.0;
  double reach_m = 0.0;         ///< a target farther from joint 1's point is left to the caller
  double rotation_slack = 0.0;  ///< ... and one with max |R^T R - I| above this, or det <= 0
  BatchChoiceChain choice;
};

/// The three-parallel family: centre is axes 5 and 6's meeting point.
struct ParallelBatchChain {
  BatchCommon common;
  ParallelConstants k;
  double A5 = 0.0, B5 = 0.0, C5 = 0.0, r5 = 0.0;  ///< subproblem 4 of q5: h2^T R5 h6
  double phi5 = 0.0;                              ///< q5 = phi5 +- a5 (rad)
};

/// The spherical wrist: centre is the wrist centre.
struct SphericalBatchChain {
  BatchCommon common;
  ElbowTerms elbow;                               ///< |R3 (centre - p3) - (p2 - p3)| = |v - p2|
  Eigen::Vector3d w6 = Eigen::Vector3d::UnitX();  ///< a unit vector across h6
  double singular = 0.0;  ///< |h4 x R3^T R2^T R1^T GR h6| below this: wrist singular
};

/// The kernel of one chain: its family's, or none (usable false).
struct BatchChain {
  AnalyticFamily family = AnalyticFamily::three_parallel;
  /// Whether a kernel serves this chain: the family read from the base (three parallel axes or
  /// a spherical wrist), subproblems that turn with their angle, limits batch_choice_chain
  /// takes, spanning less than 6 pi where finite (solve_nearest keeps up to 4 copies of a joint:
  /// these have at most 3).
  bool usable = false;
  ParallelBatchChain parallel;
  SphericalBatchChain spherical;
};

/// The kernel's view of the chain s, with the reach bound and rotation tolerance of the targets it
/// takes.
BatchChain batch_chain(const AnalyticStructure& s, double reach_m, double rotation_slack);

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
/// within the reach bound, every subproblem has two exact, regular roots or misses clearly (no
/// singular wrist or shoulder, no elbow stretched) and lane::choose_nearest is sure of its
/// answer.
void solve_batch(const BatchChain& chain, const BatchTargets& in, BatchAnswers& out);

/// One compiled variant of the kernels (tests compare them).
struct BatchVariant {
  const char* name;  ///< "baseline", "x86-64-v3" or "x86-64-v4"
  void (*parallel)(const ParallelBatchChain&, const BatchTargets&, BatchAnswers&);
  void (*spherical)(const SphericalBatchChain&, const BatchTargets&, BatchAnswers&);
};
/// The variants this build has and this processor runs, the baseline first; solve_batch calls the
/// last.
std::vector<BatchVariant> batch_variants();

}  // namespace armkin::detail
