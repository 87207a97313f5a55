#pragma once
// The kernel of the three-parallel family's batches (batch_kernels.hpp), compiled in one
// translation unit per instruction set: batch_kernels.cpp (the baseline), batch_kernels_v3.cpp and
// batch_kernels_v4.cpp (-march=x86-64-v3 and v4, where GCC builds for x86-64). A whole translation
// unit for the instruction set, not a target attribute: GCC then lowers the 512-bit vector
// operations for it (with a target attribute it lowers some of them lane by lane). Its functions
// have internal linkage, and everything it calls is inlined (no out-of-line copy of a shared
// inline function compiled for AVX-512). Internal to armkin.
#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <numbers>

#include "batch_choice.hpp"
#include "batch_kernels.hpp"
#include "batch_lanes.hpp"
#include "lane_vec3.hpp"
#include "parallel_roots.hpp"

namespace armkin::detail {
namespace {

/// The angles the kernel takes by atan2 (the others are sums of them): per target, phi1 and a1,
/// a5 of each q1 root, and per (q1, q5) combination q6, theta, a3 and q2 of both q3 roots.
constexpr int kParallelA5 = lane::kFirstJointAtan2, kParallelCombination = kParallelA5 + 2;
constexpr int kParallelAtan2 = kParallelCombination + 4 * 5;

/// The three-parallel family's kernel.
[[gnu::always_inline]] inline void parallel_batch_kernel(const ParallelBatchChain& ch,
                                                         const BatchTargets& in,
                                                         BatchAnswers& out) {
  using namespace lane;
  using L = Lane8v;
  using Mask = MaskOf<L>;
  const BatchCommon& common = ch.common;
  const Eigen::Vector3d& h1 = common.h[0];
  const Eigen::Vector3d& h2 = common.h[1];
  const TargetLanes<L> target = load_targets<L>(common, in);
  const PoseT<L>& G = target.G;
  Mask regular = target.regular;
  // What atan2 takes: y[k], x[k].
  L y[kParallelAtan2], x[kParallelAtan2];
  const FirstJoint<L> a1 = first_joint(common, G, regular, y, x);
  // q5: h2^T R(h5, q5) h6 = (R1 h2)^T GR h6, for each q1; then the rest of each (q1, q5).
  const V3T<L> GR_h6 = times(G, splat_as<L>(common.h[5]));
  LaneBranches<L> br;
  for (int i1 = 0; i1 < 2; ++i1) {
    const L c1 = a1.c[i1], s1 = a1.s[i1];
    const L d5 = dot(rotate(h1, c1, s1, splat_as<L>(h2)), GR_h6);
    const TwoRoots<L> a5 = two_roots(splat_as<L>(ch.A5), splat_as<L>(ch.B5), splat_as<L>(ch.r5),
                                     d5 - ch.C5, 1e-9, regular);
    y[kParallelA5 + i1] = a5.sina, x[kParallelA5 + i1] = a5.cosa;
    for (int i5 = 0; i5 < 2; ++i5) {
      ParallelRoots<L> roots;
      parallel_roots(ch.k, G, c1, s1, a5.c[i5], a5.s[i5], roots);
      // The elbow reaches or misses (elbow_reach); between the two, or with a singular wrist (q6,
      // and the elbow's reach, free), solve_nearest decides.
      const auto [reaches, misses] = elbow_reach(common, roots.cosa);
      regular &= roots.wrist_regular & ((reaches & roots.regular) | misses);
      const int n = kParallelCombination + 5 * (2 * i1 + i5);
      y[n] = roots.s[0][5], x[n] = roots.c[0][5];
      y[n + 1] = roots.st, x[n + 1] = roots.ct;
      y[n + 2] = roots.sina, x[n + 2] = roots.cosa;
      for (int root = 0; root < 2; ++root) {
        const int b = 4 * i1 + 2 * i5 + root;  // solve_three_parallel's order
        br.exists[b] = reaches;
        for (int j = 0; j < 6; ++j) br.c[b][j] = roots.c[root][j], br.s[b][j] = roots.s[root][j];
        y[n + 3 + root] = roots.s[root][1], x[n + 3 + root] = roots.c[root][1];
      }
    }
  }
  // The angles (unit pairs but (B1, A1): in atan2_one's domain as r > 1e-9).
  L angle[kParallelAtan2];
  atan2_lanes(y, x, angle, kParallelAtan2);
  // Each branch's joints in (-pi, pi]: q1 = -(phi1 +- a1), q5 = phi5 +- a5, q3 = phi3 +- a3,
  // q4 = sign4 (theta - q2 - sign3 q3).
  for (int i1 = 0; i1 < 2; ++i1) {
    const L q1 = first_joint_angle(angle, i1);
    for (int i5 = 0; i5 < 2; ++i5) {
      const L a5 = i5 == 0 ? angle[kParallelA5 + i1] : -angle[kParallelA5 + i1];
      const L q5 = wrap_lanes(ch.phi5 + a5);
      const int n = kParallelCombination + 5 * (2 * i1 + i5);
      for (int root = 0; root < 2; ++root) {
        L* q = br.x[4 * i1 + 2 * i5 + root];
        const L q3 = wrap_lanes(common.phi3 + (root == 0 ? angle[n + 2] : -angle[n + 2]));
        const L q2 = angle[n + 3 + root];
        q[0] = q1;
        q[1] = half_open(q2);
        q[2] = q3;
        q[3] = wrap_lanes(ch.k.sign4 * (angle[n + 1] - q2 - ch.k.sign3 * q3));
        q[4] = q5;
        q[5] = half_open(angle[n]);
      }
    }
  }
  answer_lanes(common, br, target, regular, in, out);
}

}  // namespace
}  // namespace armkin::detail
