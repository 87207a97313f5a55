#include "parallel_batch.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "batch_choice.hpp"
#include "families.hpp"
#include "lane_vec3.hpp"
#include "parallel_roots.hpp"
#include "scalar_math.hpp"
#include "subproblems.hpp"

namespace armkin::detail {

using namespace lane;

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// Both roots theta = phi +- a of A cos + B sin = d, as (cos, sin), where |cos a| = |d / r| < 1
/// (else the lane is not regular); r = |(A, B)|, as detail::subproblem4. cos a and sin a >= 0
/// too, for the angle.
struct TwoRoots {
  Lane4 c[2], s[2];
  Lane4 cosa, sina;
};
[[gnu::always_inline]] inline TwoRoots two_roots(Lane4 A, Lane4 B, Lane4 r, Lane4 d,
                                                 Mask4& regular) {
  TwoRoots out;
  regular &= r > 1e-9;
  const Lane4 inv_r = 1.0 / (r > 1e-9 ? r : splat(1.0));
  out.cosa = d * inv_r;
  regular &= (out.cosa < 1.0) & (out.cosa > -1.0);
  const Lane4 sin2 = (1.0 - out.cosa) * (1.0 + out.cosa);
  out.sina = sqrt4(sin2 > 0.0 ? sin2 : splat(0.0));
  const Lane4 c_phi = A * inv_r, s_phi = B * inv_r;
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

}  // namespace

BatchChoiceChain batch_choice_chain(const AnalyticStructure& s) {
  BatchChoiceChain ch;
  for (int j = 0; j < 6; ++j) {
    const double lo = s.lower[j], hi = s.upper[j];
    ch.lower[j] = lo;
    ch.upper[j] = hi;
    ch.continuous[j] = !std::isfinite(lo) || !std::isfinite(hi);
    ch.m_lo[j] = ch.continuous[j] ? 0.0 : std::ceil((lo - std::numbers::pi) / kTwoPi);
    ch.m_hi[j] = ch.continuous[j] ? 0.0 : std::floor((hi - std::numbers::pi) / kTwoPi);
    if (!ch.continuous[j]) ch.usable = ch.usable && std::abs(lo) <= 1e6 && std::abs(hi) <= 1e6;
    for (int r = 0; r < 3; ++r) ch.axes[3 * j + r] = s.h[j][r], ch.points[3 * j + r] = s.p[j][r];
  }
  for (int r = 0; r < 3; ++r) ch.Mt[r] = s.M.translation()[r];
  return ch;
}

ParallelBatchChain::ParallelBatchChain(const AnalyticStructure& structure) : s(structure) {
  k = parallel_constants(s, kSingularFromRoot);
  choice = batch_choice_chain(s);
  M_inv = s.M.inverse(Eigen::Isometry);
  centre_d = s.h[1].dot(s.centre - s.p[0]);
  const Eigen::Vector3d kxp = s.h[4].cross(s.h[5]);
  A5 = -s.h[1].dot(s.h[4].cross(kxp));
  B5 = s.h[1].dot(kxp);
  C5 = s.h[1].dot(s.h[4]) * s.h[4].dot(s.h[5]);
  r5 = hypot_fast(A5, B5);
  phi5 = std::atan2(B5, A5);
  phi3 = std::atan2(k.s_phi, k.c_phi);
  // A miss of the elbow's subproblem 3 by delta (m) puts |cos a| beyond 1 by at least
  // delta r / (|P| + |Q|); solve_nearest follows a miss up to kNearMiss, twice that is sure.
  elbow_margin = 2.0 * kNearMiss * (k.P.norm() + k.Q.norm()) / std::max(k.r, 1e-300);
  usable = s.family == AnalyticFamily::three_parallel && !s.reversed && k.turns && r5 > 1e-9 &&
           choice.usable;
  for (int j = 0; j < 6; ++j) {
    usable = usable && (choice.continuous[j] || s.upper[j] - s.lower[j] < 3.0 * kTwoPi);
  }
}

ARMKIN_CLONES void solve_parallel_batch(const ParallelBatchChain& ch, const BatchTargets& in,
                                        BatchAnswers& out) {
  const AnalyticStructure& s = ch.s;
  const Eigen::Vector3d& h1 = s.h[0];
  const Eigen::Vector3d& h2 = s.h[1];
  // G = T M^-1 and the target's translation, a lane each.
  Pose G;
  Lane4 Tt[3];
  for (int l = 0; l < kBatchLanes; ++l) {
    const Eigen::Matrix3d& R = in.T[l]->linear();
    const Eigen::Vector3d& t = in.T[l]->translation();
    const Eigen::Matrix3d& Ri = ch.M_inv.linear();
    const Eigen::Vector3d& ti = ch.M_inv.translation();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        G.R[3 * r + c][l] = R(r, 0) * Ri(0, c) + R(r, 1) * Ri(1, c) + R(r, 2) * Ri(2, c);
      }
      G.t[r][l] = R(r, 0) * ti[0] + R(r, 1) * ti[1] + R(r, 2) * ti[2] + t[r];
      Tt[r][l] = t[r];
    }
  }
  // What atan2 takes: y[k], x[k].
  Lane4 y[kAtan2], x[kAtan2];
  // q1 = -theta, h2^T R(h1, theta) (G centre - p1) = h2^T (centre - p1) (subproblem 4).
  const V3 p = apply(G, splat(s.centre)) - s.p[0];
  const V3 kxp = cross(h1, p);
  const Lane4 A1 = -dot(h2, cross(h1, kxp)), B1 = dot(h2, kxp);
  const Lane4 C1 = h2.dot(h1) * dot(h1, p);
  Mask4 regular = Mask4{} == Mask4{};
  const TwoRoots a1 = two_roots(A1, B1, sqrt4(A1 * A1 + B1 * B1), ch.centre_d - C1, regular);
  y[kPhi1] = B1, x[kPhi1] = A1;
  y[kA1] = a1.sina, x[kA1] = a1.cosa;
  // q5: h2^T R(h5, q5) h6 = (R1 h2)^T GR h6, for each q1; then the rest of each (q1, q5).
  const V3 GR_h6 = times(G, splat(s.h[5]));
  LaneBranches br;
  for (int i1 = 0; i1 < 2; ++i1) {
    const Lane4 c1 = a1.c[i1], s1 = -a1.s[i1];
    const Lane4 d5 = dot(rotate(h1, c1, s1, splat(h2)), GR_h6);
    const TwoRoots a5 = two_roots(splat(ch.A5), splat(ch.B5), splat(ch.r5), d5 - ch.C5, regular);
    y[kA5 + i1] = a5.sina, x[kA5 + i1] = a5.cosa;
    for (int i5 = 0; i5 < 2; ++i5) {
      ParallelRoots roots;
      parallel_roots(ch.k, G, c1, s1, a5.c[i5], a5.s[i5], roots);
      // The elbow reaches (two roots), or misses by more than solve_nearest follows (none);
      // between the two, solve_nearest decides.
      const Mask4 reaches = (roots.cosa < 1.0) & (roots.cosa > -1.0);
      const Mask4 misses = abs4(roots.cosa) > 1.0 + ch.elbow_margin;
      regular &= (reaches & roots.regular) | misses;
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
  Lane4 angle[kAtan2];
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
    const Lane4 sign = i1 == 0 ? splat(1.0) : splat(-1.0);
    const Lane4 q1 = wrap4(-(angle[kPhi1] + sign * angle[kA1]));
    for (int i5 = 0; i5 < 2; ++i5) {
      const Lane4 q5 = wrap4(ch.phi5 + (i5 == 0 ? angle[kA5 + i1] : -angle[kA5 + i1]));
      const int n = kCombination + 5 * (2 * i1 + i5);
      for (int root = 0; root < 2; ++root) {
        Lane4* q = br.x[4 * i1 + 2 * i5 + root];
        const Lane4 q3 = wrap4(ch.phi3 + (root == 0 ? angle[n + 2] : -angle[n + 2]));
        const Lane4 q2 = angle[n + 3 + root];
        q[0] = q1;
        q[1] = q2 <= -std::numbers::pi ? q2 + kTwoPi : q2;
        q[2] = q3;
        q[3] = wrap4(ch.k.sign4 * (angle[n + 1] - q2 - ch.k.sign3 * q3));
        q[4] = q5;
        q[5] = angle[n] <= -std::numbers::pi ? angle[n] + kTwoPi : angle[n];
      }
    }
  }
  Lane4 ref[6];
  for (int j = 0; j < 6; ++j) ref[j] = load4(in.ref[j]);
  choose_nearest(ch.choice, br, ref, G.R, Tt, regular, out.q, out.solved);
}

}  // namespace armkin::detail
