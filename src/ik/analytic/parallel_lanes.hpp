#pragma once
// The three-parallel family (UR) below joints 1 and 5, four (q1, q5) combinations at once, one
// per vector lane: q6, the turn of the parallel joints, q3 (both roots), q2 and q4, as cosines
// and sines. Only the regular case (wrist not singular, q3 with two exact roots, every subproblem
// 1 off its axis); the caller solves the other lanes one at a time. Internal to armkin.
#include <Eigen/Geometry>

#include "armkin/ik/analytic.hpp"
#include "parallel_roots.hpp"

namespace armkin::detail {

/// What the lanes share: the chain's constants and the target G = T_root_tip M^-1.
struct ParallelProblem {
  ParallelConstants k;
  Eigen::Isometry3d G = Eigen::Isometry3d::Identity();
};

/// Lane l: cosine and sine of q1 and q5.
struct ParallelLanes {
  double c1[4], s1[4], c5[4], s5[4];
};

/// Both q3 roots of each regular lane: the six joints' cosines and sines.
struct ParallelLaneRoots {
  double c[4][2][6], s[4][2][6];  ///< [lane][root][joint]
  bool regular[4];
};

void solve_parallel_lanes(const ParallelProblem& problem, const ParallelLanes& in,
                          ParallelLaneRoots& out);

}  // namespace armkin::detail
