#pragma once
// The three-parallel family's steps below joints 1 and 5 in vector lanes, written once for two
// kernels: lanes of four (q1, q5) combinations of one target (parallel_lanes.cpp, the pose G
// shared) and lanes of targets (parallel_batch_kernel.hpp, a pose per lane). The same formulas as
// solve_parallel_combination (families.cpp). Include only from the kernels' translation units
// (ARMKIN_CLONES or per instruction set): everything is inlined. Internal to armkin.
#include <Eigen/Geometry>
#include <cmath>

#include "armkin/ik/analytic.hpp"
#include "lane_vec3.hpp"

namespace armkin::detail {

/// What the lanes share: the family chain's axes and points, u2 (a unit vector across h2), the
/// signs of axes 3 and 4 against axis 2, the singular threshold, and subproblem 3 of q3 (the
/// elbow: |R3 (p4 - p3) - (p2 - p3)|). Only types whose layout is the same for every instruction
/// set (parallel_batch_kernel.hpp).
struct ParallelConstants {
  Eigen::Vector3d h[6], p[6];
  Eigen::Vector3d u2 = Eigen::Vector3d::UnitX();
  double sign3 = 1.0, sign4 = 1.0;
  double singular = 0.0;  ///< |h6 x R5^T h2| below this: wrist singular (left to the caller)
  ElbowTerms elbow;       ///< not turning: left to the caller
};

/// The constants of the chain s (three-parallel family).
ParallelConstants parallel_constants(const AnalyticStructure& s, double singular);

namespace lane {

/// One (q1, q5) combination per lane, both roots of q3: the six joints' cosines and sines; theta
/// (the parallel joints' turn) and a (q3 = phi +- a, root 0 +) as cosines and sines; which lanes
/// are regular (wrist not singular, every subproblem 1 off its axis, the chain's q3 turns). Both
/// roots exist (exactly) where |cos a| < 1; the lane's values are meaningless elsewhere.
template <class L>
struct ParallelRoots {
  L c[2][6], s[2][6];  ///< [root][joint]
  L ct, st;            ///< theta = q2 + sign3 q3 + sign4 q4
  L cosa, sina;        ///< sina >= 0
  MaskOf<L> regular;
  /// The part of `regular` that does not depend on the elbow: the wrist not singular, q6's and
  /// theta's subproblem 1 off its axis (a singular wrist frees q6, and the elbow's reach with it).
  MaskOf<L> wrist_regular;
};

/// The roots of each lane's (q1, q5). G: the target T_root_tip M^-1, an Eigen::Isometry3d for
/// all lanes or a lane::Pose.
template <class L, class PoseG>
[[gnu::always_inline]] inline void parallel_roots(const ParallelConstants& k, const PoseG& G, L c1,
                                                  L s1, L c5, L s5, ParallelRoots<L>& out) {
  MaskOf<L>& regular = out.regular;
  L& ct = out.ct;
  L& st = out.st;
  L& cosa = out.cosa;
  const ParallelConstants& ch = k;
  const Eigen::Vector3d& h2 = ch.h[1];
  const V3T<L> H2 = splat_as<L>(h2);
  // g2 = GR^T R1 h2; pv = R5^T h2 (axis 6 along it: singular).
  const V3T<L> g2 = times_transposed(G, rotate(ch.h[0], c1, s1, H2));
  const V3T<L> pv = rotate_back(ch.h[4], c5, s5, H2);
  const V3T<L> h6_pv = cross(ch.h[5], pv);
  regular = dot(h6_pv, h6_pv) >= k.singular * k.singular;
  // q6 = -(subproblem 1 about h6 from pv to g2).
  L c6, s6;
  regular &= subproblem1_angle(ch.h[5], pv, g2, c6, s6);
  s6 = -s6;
  // theta = q2 + sign3 q3 + sign4 q4 takes u2 to R1^T GR R6^T R5^T u2.
  const V3T<L> R234_u2 = rotate_back(
      ch.h[0], c1, s1,
      times(G, rotate_back(ch.h[5], c6, s6, rotate_back(ch.h[4], c5, s5, splat_as<L>(k.u2)))));
  regular &= subproblem1_angle(h2, splat_as<L>(k.u2), R234_u2, ct, st);
  out.wrist_regular = regular;
  // e2 e3 p4 from the target: G e6^-1 e5^-1 p4, then e1^-1.
  const V3T<L> b5 =
      rotate_back(ch.h[4], c5, s5, splat_as<L>(Eigen::Vector3d(ch.p[3] - ch.p[4]))) + ch.p[4];
  const V3T<L> b6 = rotate_back(ch.h[5], c6, s6, b5 - ch.p[5]) + ch.p[5];
  const V3T<L> Y = rotate_back(ch.h[0], c1, s1, apply(G, b6) - ch.p[0]) + ch.p[0];
  // q3: |R3 (p4 - p3) - (p2 - p3)| = |Y - p2|.
  const V3T<L> Yp1 = Y - ch.p[1];
  const ElbowRoots<L> elbow = elbow_roots(k.elbow, dot(Yp1, Yp1));
  cosa = elbow.cosa;
  out.sina = elbow.sina;
  for (int root = 0; root < 2; ++root) {
    const L c3 = elbow.c[root], s3 = elbow.s[root];
    // q2: subproblem 1 about h2 from e3 p4 to Y.
    const V3T<L> r3p4 = rotate(ch.h[2], c3, s3, splat_as<L>(k.elbow.p)) + ch.p[2];
    L c2, s2;
    regular &= subproblem1_angle(h2, r3p4 - ch.p[1], Yp1, c2, s2);
    // q4 = sign4 (theta - q2 - sign3 q3).
    const L s3_signed = k.sign3 * s3;
    const L c_d = ct * c2 + st * s2, s_d = st * c2 - ct * s2;
    const L cs[6][2] = {
        {c1, s1}, {c2, s2},
        {c3, s3}, {c_d * c3 + s_d * s3_signed, k.sign4 * (s_d * c3 - c_d * s3_signed)},
        {c5, s5}, {c6, s6}};
    for (int j = 0; j < 6; ++j) {
      out.c[root][j] = cs[j][0];
      out.s[root][j] = cs[j][1];
    }
  }
  if (!k.elbow.turns) regular = MaskOf<L>{};
}

}  // namespace lane
}  // namespace armkin::detail
