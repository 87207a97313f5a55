#pragma once
// The kernel of solve_parallel_batch (parallel_batch.hpp), compiled in one translation unit per
// instruction set: parallel_batch.cpp (the baseline), parallel_batch_v3.cpp and
// parallel_batch_v4.cpp (-march=x86-64-v3 and v4, where GCC builds for x86-64). A whole
// translation unit for the instruction set, not a target attribute: GCC then lowers the 512-bit
// vector operations for it (with a target attribute it lowers some of them lane by lane). Its
// functions have internal linkage, and everything it calls is inlined (no out-of-line copy of a
// shared inline function compiled for AVX-512). Internal to armkin.
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "batch_choice.hpp"
#include "lane_vec3.hpp"
#include "parallel_batch.hpp"
#include "parallel_roots.hpp"
#include "scalar_math.hpp"

namespace armkin::detail {
namespace {

using namespace lane;

using L = Lane8v;
using Mask = MaskOf<L>;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// Both roots theta = phi +- a of A cos + B sin = d, as (cos, sin), where |cos a| = |d / r| < 1
/// (else the lane is not regular); r = |(A, B)|, as detail::subproblem4. cos a and sin a >= 0
/// too, for the angle.
struct TwoRoots {
  L c[2], s[2];
  L cosa, sina;
};
[[gnu::always_inline]] inline TwoRoots two_roots(L A, L B, L r, L d, Mask& regular) {
  TwoRoots out;
  regular &= r > 1e-9;
  const L inv_r = 1.0 / (r > 1e-9 ? r : splat_as<L>(1.0));
  out.cosa = d * inv_r;
  regular &= (out.cosa < 1.0) & (out.cosa > -1.0);
  const L sin2 = (1.0 - out.cosa) * (1.0 + out.cosa);
  out.sina = sqrt_lanes(sin2 > 0.0 ? sin2 : splat_as<L>(0.0));
  const L c_phi = A * inv_r, s_phi = B * inv_r;
  out.c[0] = c_phi * out.cosa - s_phi * out.sina;
  out.s[0] = s_phi * out.cosa + c_phi * out.sina;
  out.c[1] = c_phi * out.cosa + s_phi * out.sina;
  out.s[1] = s_phi * out.cosa - c_phi * out.sina;
  return out;
}

/// The angles the kernel takes by atan2 (the others are sums of them): per target, phi1 and a1,
/// a5 of each q1 root, and per (q1, q5) combination q6, theta, a3 and q2 of both q3 roots.
constexpr int kAtan2 = 4 + 4 * 5;
constexpr int kPhi1 = 0, kA1 = 1, kA5 = 2, kCombination = 4;


/// solve_parallel_batch's kernel.
[[gnu::always_inline]] inline void parallel_batch_kernel(const ParallelBatchChain& ch,
                                                         const BatchTargets& in,
                                                         BatchAnswers& out) {
  const ParallelConstants& s = ch.k;
  const Eigen::Vector3d& h1 = s.h[0];
  const Eigen::Vector3d& h2 = s.h[1];
  // G = T M^-1 and the target, a lane each.
  PoseT<L> G;
  L TR[9], Tt[3];
  for (int k = 0; k < 9; ++k) TR[k] = load8(in.R[k]);
  for (int r = 0; r < 3; ++r) Tt[r] = load8(in.t[r]);
  const double* Ri = ch.M_inv_R;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      G.R[3 * r + c] = TR[3 * r] * Ri[c] + TR[3 * r + 1] * Ri[3 + c] + TR[3 * r + 2] * Ri[6 + c];
    }
    G.t[r] = TR[3 * r] * ch.M_inv_t[0] + TR[3 * r + 1] * ch.M_inv_t[1] +
             TR[3 * r + 2] * ch.M_inv_t[2] + Tt[r];
  }
  // A rotation to rounding (max |R^T R - I| and det > 0, as solve_impl takes it without
  // projecting it), within reach of joint 1's point.
  Mask regular = Mask{} == Mask{};
  for (int a = 0; a < 3; ++a) {
    for (int b = a; b < 3; ++b) {
      const L d = TR[a] * TR[b] + TR[3 + a] * TR[3 + b] + TR[6 + a] * TR[6 + b];
      regular &= abs_lanes(a == b ? d - 1.0 : d) <= ch.rotation_slack;
    }
  }
  const L det = TR[0] * (TR[4] * TR[8] - TR[5] * TR[7]) - TR[1] * (TR[3] * TR[8] - TR[5] * TR[6]) +
                TR[2] * (TR[3] * TR[7] - TR[4] * TR[6]);
  regular &= det > 0.0;
  const V3T<L> from_joint1{Tt[0] - s.p[0].x(), Tt[1] - s.p[0].y(), Tt[2] - s.p[0].z()};
  regular &= dot(from_joint1, from_joint1) <= ch.reach_m * ch.reach_m;
  // What atan2 takes: y[k], x[k].
  L y[kAtan2], x[kAtan2];
  // q1 = -theta, h2^T R(h1, theta) (G centre - p1) = h2^T (centre - p1) (subproblem 4).
  const V3T<L> p = apply(G, splat_as<L>(ch.centre)) - s.p[0];
  const V3T<L> kxp = cross(h1, p);
  const L A1 = -dot(h2, cross(h1, kxp)), B1 = dot(h2, kxp);
  const L C1 = h2.dot(h1) * dot(h1, p);
  const TwoRoots a1 = two_roots(A1, B1, sqrt_lanes(A1 * A1 + B1 * B1), ch.centre_d - C1, regular);
  y[kPhi1] = B1, x[kPhi1] = A1;
  y[kA1] = a1.sina, x[kA1] = a1.cosa;
  // q5: h2^T R(h5, q5) h6 = (R1 h2)^T GR h6, for each q1; then the rest of each (q1, q5).
  const V3T<L> GR_h6 = times(G, splat_as<L>(s.h[5]));
  LaneBranches<L> br;
  for (int i1 = 0; i1 < 2; ++i1) {
    const L c1 = a1.c[i1], s1 = -a1.s[i1];
    const L d5 = dot(rotate(h1, c1, s1, splat_as<L>(h2)), GR_h6);
    const TwoRoots a5 = two_roots(splat_as<L>(ch.A5), splat_as<L>(ch.B5), splat_as<L>(ch.r5), d5 - ch.C5, regular);
    y[kA5 + i1] = a5.sina, x[kA5 + i1] = a5.cosa;
    for (int i5 = 0; i5 < 2; ++i5) {
      ParallelRoots<L> roots;
      parallel_roots(ch.k, G, c1, s1, a5.c[i5], a5.s[i5], roots);
      // The elbow reaches (two roots), or misses by more than solve_nearest follows (none);
      // between the two, or with a singular wrist (q6, and the elbow's reach, free), solve_nearest
      // decides.
      const Mask reaches = (roots.cosa < 1.0) & (roots.cosa > -1.0);
      const Mask misses = abs_lanes(roots.cosa) > 1.0 + ch.elbow_margin;
      regular &= roots.wrist_regular & ((reaches & roots.regular) | misses);
      const int n = kCombination + 5 * (2 * i1 + i5);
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
  // The angles, in one vector pass (unit pairs but (B1, A1): atan2_one's domain as r > 1e-9).
  L angle[kAtan2];
  {
    const double* __restrict ys = reinterpret_cast<const double*>(y);
    const double* __restrict xs = reinterpret_cast<const double*>(x);
    double* __restrict a = reinterpret_cast<double*>(angle);
#pragma omp simd
    for (int i = 0; i < kAtan2 * kBatchLanes; ++i) a[i] = atan2_one(ys[i], xs[i]);
  }
  // Each branch's joints in (-pi, pi]: q1 = -(phi1 +- a1), q5 = phi5 +- a5, q3 = phi3 +- a3,
  // q4 = sign4 (theta - q2 - sign3 q3).
  for (int i1 = 0; i1 < 2; ++i1) {
    const L sign = i1 == 0 ? splat_as<L>(1.0) : splat_as<L>(-1.0);
    const L q1 = wrap_lanes(-(angle[kPhi1] + sign * angle[kA1]));
    for (int i5 = 0; i5 < 2; ++i5) {
      const L q5 = wrap_lanes(ch.phi5 + (i5 == 0 ? angle[kA5 + i1] : -angle[kA5 + i1]));
      const int n = kCombination + 5 * (2 * i1 + i5);
      for (int root = 0; root < 2; ++root) {
        L* q = br.x[4 * i1 + 2 * i5 + root];
        const L q3 = wrap_lanes(ch.phi3 + (root == 0 ? angle[n + 2] : -angle[n + 2]));
        const L q2 = angle[n + 3 + root];
        q[0] = q1;
        q[1] = q2 <= -std::numbers::pi ? q2 + kTwoPi : q2;
        q[2] = q3;
        q[3] = wrap_lanes(ch.k.sign4 * (angle[n + 1] - q2 - ch.k.sign3 * q3));
        q[4] = q5;
        q[5] = angle[n] <= -std::numbers::pi ? angle[n] + kTwoPi : angle[n];
      }
    }
  }
  L ref[6];
  for (int j = 0; j < 6; ++j) ref[j] = load8(in.ref[j]);
  out.solved = choose_nearest(ch.choice, br, ref, G.R, Tt, regular, out.q);
}

}  // namespace
}  // namespace armkin::detail
