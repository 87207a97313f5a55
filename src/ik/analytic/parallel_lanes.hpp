#pragma once
// The three-parallel family (UR) below joints 1 and 5, four (q1, q5) combinations at once, one
// per vector lane: q6, the turn of the parallel joints, q3 (both roots), q2 and q4, as cosines
// and sines. Only the regular case (wrist not singular, q3 with two exact roots, every subproblem
// 1 off its axis); the caller solves the other lanes one at a time. Internal to armkin.
#include <Eigen/Geometry>

#include "armkin/ik/analytic.hpp"

namespace armkin::detail {

/// What the lanes share: the family chain, the target G = T_root_tip M^-1, u2 (a unit vector
/// across h2), the signs of axes 3 and 4 against axis 2.
struct ParallelProblem {
  const AnalyticStructure* chain = nullptr;
  Eigen::Isometry3d G = Eigen::Isometry3d::Identity();
  Eigen::Vector3d u2 = Eigen::Vector3d::UnitX();
  double sign3 = 1.0, sign4 = 1.0;
  double singular = 0.0;  ///< |h6 x R5^T h2| below this: wrist singular (left to the caller)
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
