#pragma once
// The first steps of the batch kernels, a target per lane: the target as lanes (G = T M^-1, the
// checks of its rotation and reach) and subproblem 4's two roots. Include only from the kernels'
// translation units: everything is inlined. Internal to armkin.
#include <Eigen/Core>
#include <cstring>
#include <numbers>

#include "batch_choice.hpp"
#include "batch_kernels.hpp"
#include "lane_vec3.hpp"
#include "scalar_math.hpp"

namespace armkin::detail::lane {

/// Each lane's target: G = T M^-1, T's rotation (row-major) and translation, and whether it is a
/// rotation to rounding (max |R^T R - I| and det > 0, as solve_impl takes it without projecting
/// it) within reach of joint 1's point.
template <class L>
struct TargetLanes {
  PoseT<L> G;
  L TR[9], Tt[3];
  MaskOf<L> regular;
};

template <class L>
[[gnu::always_inline]] inline TargetLanes<L> load_targets(const BatchCommon& ch,
                                                          const BatchTargets& in) {
  TargetLanes<L> out;
  L* TR = out.TR;
  for (int k = 0; k < 9; ++k) std::memcpy(&TR[k], in.R[k], sizeof(L));
  for (int r = 0; r < 3; ++r) std::memcpy(&out.Tt[r], in.t[r], sizeof(L));
  const double* Ri = ch.M_inv_R;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      out.G.R[3 * r + c] =
          TR[3 * r] * Ri[c] + TR[3 * r + 1] * Ri[3 + c] + TR[3 * r + 2] * Ri[6 + c];
    }
    out.G.t[r] = TR[3 * r] * ch.M_inv_t[0] + TR[3 * r + 1] * ch.M_inv_t[1] +
                 TR[3 * r + 2] * ch.M_inv_t[2] + out.Tt[r];
  }
  MaskOf<L> regular = MaskOf<L>{} == MaskOf<L>{};
  for (int a = 0; a < 3; ++a) {
    for (int b = a; b < 3; ++b) {
      const L d = TR[a] * TR[b] + TR[3 + a] * TR[3 + b] + TR[6 + a] * TR[6 + b];
      regular &= abs_lanes(a == b ? d - 1.0 : d) <= ch.rotation_slack;
    }
  }
  const L det = TR[0] * (TR[4] * TR[8] - TR[5] * TR[7]) - TR[1] * (TR[3] * TR[8] - TR[5] * TR[6]) +
                TR[2] * (TR[3] * TR[7] - TR[4] * TR[6]);
  regular &= det > 0.0;
  const V3T<L> from_joint1{out.Tt[0] - ch.p[0].x(), out.Tt[1] - ch.p[0].y(),
                           out.Tt[2] - ch.p[0].z()};
  regular &= dot(from_joint1, from_joint1) <= ch.reach_m * ch.reach_m;
  out.regular = regular;
  return out;
}

/// Two roots phi +- a with |cos a| within this of 1 (a fold: a stretched elbow, say; the roots
/// within 3e-4 rad) are left to solve_nearest: rounding there decides whether it sees one root or
/// two (1e-12 apart in cos a seen, near a singular wrist).
inline constexpr double kBatchFold = 1e-8;

/// Both roots theta = phi +- a of A cos + B sin = d, as (cos, sin), where |cos a| = |d / r| <
/// 1 - kBatchFold and r = |(A, B)| > r_min (else the lane is not regular), as
/// detail::subproblem4. cos a and sin a >= 0 too, for the angle.
template <class L>
struct TwoRoots {
  L c[2], s[2];
  L cosa, sina;
};
template <class L>
[[gnu::always_inline]] inline TwoRoots<L> two_roots(L A, L B, L r, L d, double r_min,
                                                    MaskOf<L>& regular) {
  TwoRoots<L> out;
  regular &= r > r_min;
  const L inv_r = 1.0 / (r > r_min ? r : splat_as<L>(1.0));
  out.cosa = d * inv_r;
  regular &= abs_lanes(out.cosa) < 1.0 - kBatchFold;
  const L sin2 = (1.0 - out.cosa) * (1.0 + out.cosa);
  out.sina = sqrt_lanes(sin2 > 0.0 ? sin2 : splat_as<L>(0.0));
  const L c_phi = A * inv_r, s_phi = B * inv_r;
  out.c[0] = c_phi * out.cosa - s_phi * out.sina;
  out.s[0] = s_phi * out.cosa + c_phi * out.sina;
  out.c[1] = c_phi * out.cosa + s_phi * out.sina;
  out.s[1] = s_phi * out.cosa - c_phi * out.sina;
  return out;
}

/// Whether an elbow with this cos a reaches the target with two roots apart (kBatchFold), or
/// misses it by more than solve_nearest follows (BatchCommon::elbow_margin): between the two,
/// solve_nearest decides.
template <class L>
struct ElbowReach {
  MaskOf<L> reaches, misses;
};
template <class L>
[[gnu::always_inline]] inline ElbowReach<L> elbow_reach(const BatchCommon& ch, L cosa) {
  const L a = abs_lanes(cosa);
  return {a<1.0 - kBatchFold, a> 1.0 + ch.elbow_margin};
}

/// The first two pairs a kernel gives atan2 are joint 1's: phi1 and a1, q1 = -(phi1 +- a1).
inline constexpr int kFirstJointAtan2 = 2;

/// The roots of joint 1 (q1 = -theta, h2^T R(h1, theta) (G centre - p1) = h2^T (centre - p1)):
/// cosines and sines, and into y[0, 2), x[0, 2) the pairs (phi1 as (B, A), a1) whose angles
/// first_joint_angle takes. A centre within 1e-5 m of axis 1 (solve_nearest: 1e-9, a free joint)
/// is left to it, as is any threshold the two could round to either side.
template <class L>
struct FirstJoint {
  L c[2], s[2];
  V3T<L> target;  ///< G centre
};
template <class L>
[[gnu::always_inline]] inline FirstJoint<L> first_joint(const BatchCommon& ch, const PoseT<L>& G,
                                                        MaskOf<L>& regular, L* y, L* x) {
  const Eigen::Vector3d& h1 = ch.h[0];
  const Eigen::Vector3d& h2 = ch.h[1];
  FirstJoint<L> out;
  out.target = apply(G, splat_as<L>(ch.centre));
  const V3T<L> p = out.target - ch.p[0];
  const V3T<L> kxp = cross(h1, p);
  const L A = -dot(h2, cross(h1, kxp)), B = dot(h2, kxp);
  const L C = h2.dot(h1) * dot(h1, p);
  const TwoRoots<L> a = two_roots(A, B, sqrt_lanes(A * A + B * B), ch.centre_d - C, 1e-5, regular);
  for (int i = 0; i < 2; ++i) out.c[i] = a.c[i], out.s[i] = -a.s[i];
  y[0] = B, x[0] = A;
  y[1] = a.sina, x[1] = a.cosa;
  return out;
}

/// q1 of root i1 in (-pi, pi], from the angles of first_joint's pairs.
template <class L>
[[gnu::always_inline]] inline L first_joint_angle(const L* angle, int i1) {
  return wrap_lanes(-(angle[0] + (i1 == 0 ? angle[1] : -angle[1])));
}

/// x[i] := atan2(y[i], x[i]) of n lane vectors in one vector pass (atan2_one's domain: max(|x|,
/// |y|) within [1e-300, 1e300]).
/// GCC vectorises the loop; clang (the fuzz build) does not, and says so.
#if defined(__clang__)
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wpass-failed"
#endif
template <class L>
[[gnu::always_inline]] inline void atan2_lanes(const L* y, const L* x, L* angle, int n) {
  const double* __restrict ys = reinterpret_cast<const double*>(y);
  const double* __restrict xs = reinterpret_cast<const double*>(x);
  double* __restrict a = reinterpret_cast<double*>(angle);
#pragma omp simd
  for (int i = 0; i < n * kWidth<L>; ++i) a[i] = atan2_one(ys[i], xs[i]);
}
#if defined(__clang__)
#pragma clang diagnostic pop
#endif

/// The last steps (lane::choose_nearest) with each lane's reference.
template <class L>
[[gnu::always_inline]] inline void answer_lanes(const BatchCommon& ch, const LaneBranches<L>& br,
                                                const TargetLanes<L>& target, MaskOf<L> regular,
                                                const BatchTargets& in, BatchAnswers& out) {
  L ref[6];
  for (int j = 0; j < 6; ++j) std::memcpy(&ref[j], in.ref[j], sizeof(L));
  out.solved = choose_nearest(ch.choice, br, ref, target.G.R, target.Tt, regular, out.q);
}

/// atan2's -pi as pi: an angle in (-pi, pi].
template <class L>
[[gnu::always_inline]] inline L half_open(L a) {
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

}  // namespace armkin::detail::lane
