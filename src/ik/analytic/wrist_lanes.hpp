#pragma once
// The spherical wrist of up to four arm branches at once, one branch per vector lane: subproblem
// 2 for q4 and q5, then q6, as cosines and sines. Only the regular case (two exact, distinct roots,
// axes 4 and 6 not aligned); the caller solves the other lanes one at a time. Internal to armkin.
#include <Eigen/Core>

namespace armkin::detail {

/// The wrist's unit axes and w6, a unit vector across h6 (family chain's root frame).
struct WristAxes {
  Eigen::Vector3d h4, h5, h6, w6;
};

/// Lane l: q4, q5, q6 with R(h4, q4) R(h5, q5) R(h6, q6) taking h6 to u and w6 to v.
struct WristLanes {
  double u[3][4], v[3][4];  ///< [x, y, z][lane]
};

/// Both roots of each regular lane, as the cosines and sines of q4, q5, q6.
struct WristLaneRoots {
  double c[4][2][3], s[4][2][3];  ///< [lane][root][joint 4, 5, 6]
  bool regular[4];  ///< solved here; else (singular, inexact, one root) left to the caller
};

/// Solves lanes 0..3 (unused lanes: any finite values; their `regular` is ignored).
/// `singular` and `exact` are the scalar path's thresholds: |h4 x u| below `singular` is a
/// singular wrist, a subproblem-2 gap above `exact` times the problem's scale is inexact.
void solve_wrist_lanes(const WristAxes& axes, const WristLanes& in, double singular, double exact,
                       WristLaneRoots& out);

}  // namespace armkin::detail
