#pragma once
// The kernel of the spherical wrist's batches (batch_kernels.hpp), compiled once per instruction
// set as parallel_batch_kernel.hpp is (see there). The same steps as solve_spherical
// (families.cpp): q1, the elbow q3, q2, then the wrist. Internal to armkin.
#include <Eigen/Geometry>
#include <cstring>
#include <numbers>

#include "batch_choice.hpp"
#include "batch_kernels.hpp"
#include "batch_lanes.hpp"
#include "lane_vec3.hpp"
#include "subproblems.hpp"
#include "wrist_roots.hpp"

namespace armkin::detail {
namespace {

/// The angles the kernel takes by atan2: per target phi1, a1 and a3 of each q1 root, and per
/// arm branch (q1, q3) q2 and q4, q5, q6 of both wrist roots.
constexpr int kSphericalA3 = lane::kFirstJointAtan2, kSphericalArm = kSphericalA3 + 2;
constexpr int kSphericalAtan2 = kSphericalArm + 4 * 7;

/// The spherical wrist's kernel.
[[gnu::always_inline]] inline void spherical_batch_kernel(const SphericalBatchChain& ch,
                                                          const BatchTargets& in,
                                                          BatchAnswers& out) {
  using namespace lane;
  using L = Lane8v;
  using Mask = MaskOf<L>;
  const BatchCommon& common = ch.common;
  const Eigen::Vector3d* h = common.h;
  const Eigen::Vector3d* p = common.p;
  const TargetLanes<L> target = load_targets<L>(common, in);
  const PoseT<L>& G = target.G;
  Mask regular = target.regular;
  L y[kSphericalAtan2], x[kSphericalAtan2];
  const FirstJoint<L> a1 = first_joint(common, G, regular, y, x);
  // What the wrist must do: take h6 to GR h6 and w6 to GR w6.
  const V3T<L> u0 = times(G, splat_as<L>(h[5])), v0 = times(G, splat_as<L>(ch.w6));
  const WristAxes axes{h[3], h[4], h[5], ch.w6};
  LaneBranches<L> br;
  for (int i1 = 0; i1 < 2; ++i1) {
    const L c1 = a1.c[i1], s1 = a1.s[i1];
    const V3T<L> v = rotate_back(h[0], c1, s1, a1.target - p[0]) + p[0];
    const V3T<L> u1 = rotate_back(h[0], c1, s1, u0), v1 = rotate_back(h[0], c1, s1, v0);
    // q3: |R3 (centre - p3) - (p2 - p3)| = |v - p2| (subproblem 3).
    const V3T<L> vp2 = v - p[1];
    const ElbowRoots<L> elbow = elbow_roots(ch.elbow, dot(vp2, vp2));
    const auto [reaches, misses] = elbow_reach(common, elbow.cosa);
    y[kSphericalA3 + i1] = elbow.sina, x[kSphericalA3 + i1] = elbow.cosa;
    for (int i3 = 0; i3 < 2; ++i3) {
      const L c3 = elbow.c[i3], s3 = elbow.s[i3];
      // q2: subproblem 1 about h2 from R3 (centre - p3) + p3 to v.
      const V3T<L> r3W = rotate(h[2], c3, s3, splat_as<L>(ch.elbow.p)) + p[2];
      L c2, s2;
      Mask arm = subproblem1_angle(h[1], r3W - p[1], vp2, c2, s2);
      const V3T<L> u = rotate_back(h[2], c3, s3, rotate_back(h[1], c2, s2, u1));
      const V3T<L> w = rotate_back(h[2], c3, s3, rotate_back(h[1], c2, s2, v1));
      const WristRoots<L> wrist = wrist_roots(axes, u, w, ch.singular, kSubproblem2Exact);
      arm &= wrist.regular;
      // The elbow reaches or misses (elbow_reach); between the two, solve_nearest decides.
      regular &= (reaches & arm) | misses;
      const int n = kSphericalArm + 7 * (2 * i1 + i3);
      y[n] = s2, x[n] = c2;
      for (int root = 0; root < 2; ++root) {
        const int b = 4 * i1 + 2 * i3 + root;  // solve_spherical's order
        br.exists[b] = reaches;
        const L cs[3][2] = {{c1, s1}, {c2, s2}, {c3, s3}};
        for (int j = 0; j < 3; ++j) {
          br.c[b][j] = cs[j][0], br.s[b][j] = cs[j][1];
          br.c[b][3 + j] = wrist.c[root][j], br.s[b][3 + j] = wrist.s[root][j];
          y[n + 1 + 3 * root + j] = wrist.s[root][j], x[n + 1 + 3 * root + j] = wrist.c[root][j];
        }
      }
    }
  }
  L angle[kSphericalAtan2];
  atan2_lanes(y, x, angle, kSphericalAtan2);
  // q1 = -(phi1 +- a1), q3 = phi3 +- a3, the others as atan2 gives them.
  for (int i1 = 0; i1 < 2; ++i1) {
    const L q1 = first_joint_angle(angle, i1);
    for (int i3 = 0; i3 < 2; ++i3) {
      const L a3 = i3 == 0 ? angle[kSphericalA3 + i1] : -angle[kSphericalA3 + i1];
      const L q3 = wrap_lanes(common.phi3 + a3);
      const int n = kSphericalArm + 7 * (2 * i1 + i3);
      for (int root = 0; root < 2; ++root) {
        L* q = br.x[4 * i1 + 2 * i3 + root];
        q[0] = q1;
        q[1] = half_open(angle[n]);
        q[2] = q3;
        for (int j = 0; j < 3; ++j) q[3 + j] = half_open(angle[n + 1 + 3 * root + j]);
      }
    }
  }
  answer_lanes(common, br, target, regular, in, out);
}

}  // namespace
}  // namespace armkin::detail
