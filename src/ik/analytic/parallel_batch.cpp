#include "parallel_batch.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "families.hpp"
#include "scalar_math.hpp"
#include "lane_vec3.hpp"
#include "parallel_roots.hpp"
#include "residual_lanes.hpp"
#include "subproblems.hpp"

namespace armkin::detail {

using namespace lane;

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr int kBranches = 8;
/// Another branch within this (rad, every joint) of the nearest: solve_nearest may have merged
/// the two (or polished one), so the lane is left to it.
constexpr double kApart = 1e-6;
/// Distances to the reference within this relative gap, or a joint's copies within this of
/// equally near (rad): a tie solve_nearest decides (lexicographic order), left to it.
constexpr double kTieRelative = 1e-12;
constexpr double kTieCopy = 1e-9;

/// The two roots theta of A cos + B sin = d as (cos, sin), where |d / r| < 1 (else the lane is
/// not regular); r = |(A, B)|, as detail::subproblem4.
[[gnu::always_inline]] inline void two_roots(Lane4 A, Lane4 B, Lane4 r, Lane4 d, Lane4 (&c)[2],
                                             Lane4 (&s)[2], Mask4& regular) {
  regular &= r > 1e-9;
  const Lane4 inv_r = 1.0 / (r > 1e-9 ? r : splat(1.0));
  const Lane4 cq = d * inv_r;
  regular &= (cq < 1.0) & (cq > -1.0);
  const Lane4 sin2 = (1.0 - cq) * (1.0 + cq);
  const Lane4 sa = sqrt4(sin2 > 0.0 ? sin2 : splat(0.0));
  const Lane4 c_phi = A * inv_r, s_phi = B * inv_r;
  c[0] = c_phi * cq - s_phi * sa;
  s[0] = s_phi * cq + c_phi * sa;
  c[1] = c_phi * cq + s_phi * sa;
  s[1] = s_phi * cq - c_phi * sa;
}

[[gnu::always_inline]] inline Lane4 abs4(Lane4 v) {
  return v < 0.0 ? -v : v;
}

/// x rounded to the nearest integer, ties to even, for |x| < 2^51 (detail::round_even).
[[gnu::always_inline]] inline Lane4 round4(Lane4 x) {
  constexpr double magic = 6755399441055744.0;
  return (x + magic) - magic;
}
[[gnu::always_inline]] inline Lane4 ceil4(Lane4 x) {
  const Lane4 r = round4(x);
  return r < x ? r + 1.0 : r;
}

}  // namespace

ParallelBatchChain::ParallelBatchChain(const AnalyticStructure& structure) : s(structure) {
  k = parallel_constants(s, kSingularFromRoot);
  M_inv = s.M.inverse(Eigen::Isometry);
  centre_d = s.h[1].dot(s.centre - s.p[0]);
  const Eigen::Vector3d kxp = s.h[4].cross(s.h[5]);
  A5 = -s.h[1].dot(s.h[4].cross(kxp));
  B5 = s.h[1].dot(kxp);
  C5 = s.h[1].dot(s.h[4]) * s.h[4].dot(s.h[5]);
  r5 = hypot_fast(A5, B5);
  // A miss of the elbow's subproblem 3 by delta (m) puts |cos a| beyond 1 by at least
  // delta r / (|P| + |Q|); solve_nearest follows a miss up to kNearMiss, twice that is sure.
  elbow_margin = 2.0 * kNearMiss * (k.P.norm() + k.Q.norm()) / std::max(k.r, 1e-300);
  for (int i = 0; i < 6; ++i) {
    for (int r = 0; r < 3; ++r) axes[3 * i + r] = s.h[i][r], points[3 * i + r] = s.p[i][r];
  }
  for (int r = 0; r < 3; ++r) Mt[r] = s.M.translation()[r];
  usable = s.family == AnalyticFamily::three_parallel && !s.reversed && k.turns && r5 > 1e-9;
  for (int j = 0; j < 6; ++j) {
    const double lo = s.lower[j], hi = s.upper[j];
    continuous[j] = !std::isfinite(lo) || !std::isfinite(hi);
    if (!continuous[j]) {
      usable = usable && std::abs(lo) <= 1e6 && std::abs(hi) <= 1e6 && hi - lo < 3.0 * kTwoPi;
    }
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
    const Eigen::Isometry3d Gl = *in.T[l] * ch.M_inv;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) G.R[3 * r + c][l] = Gl.linear()(r, c);
      G.t[r][l] = Gl.translation()[r];
      Tt[r][l] = in.T[l]->translation()[r];
    }
  }
  // q1 = -theta, h2^T R(h1, theta) (G centre - p1) = h2^T (centre - p1) (subproblem 4).
  const V3 p = apply(G, splat(s.centre)) - s.p[0];
  const V3 kxp = cross(h1, p);
  const Lane4 A1 = -dot(h2, cross(h1, kxp)), B1 = dot(h2, kxp);
  const Lane4 C1 = h2.dot(h1) * dot(h1, p);
  Mask4 regular = Mask4{} == Mask4{};
  Lane4 c1[2], s1[2];
  two_roots(A1, B1, sqrt4(A1 * A1 + B1 * B1), ch.centre_d - C1, c1, s1, regular);
  s1[0] = -s1[0];
  s1[1] = -s1[1];
  // q5: h2^T R(h5, q5) h6 = (R1 h2)^T GR h6, for each q1; then the rest of each (q1, q5).
  const V3 GR_h6 = times(G, splat(s.h[5]));
  Lane4 C[kBranches][6], S[kBranches][6];
  Mask4 exists[kBranches];
  for (int i1 = 0; i1 < 2; ++i1) {
    const Lane4 d5 = dot(rotate(h1, c1[i1], s1[i1], splat(h2)), GR_h6);
    Lane4 c5[2], s5[2];
    two_roots(splat(ch.A5), splat(ch.B5), splat(ch.r5), d5 - ch.C5, c5, s5, regular);
    for (int i5 = 0; i5 < 2; ++i5) {
      Lane4 c[2][6], sn[2][6], cosa;
      Mask4 combination;
      parallel_roots(ch.k, G, c1[i1], s1[i1], c5[i5], s5[i5], c, sn, combination, cosa);
      // The elbow reaches (two roots), or misses by more than solve_nearest follows (none);
      // between the two, solve_nearest decides.
      const Mask4 reaches = (cosa < 1.0) & (cosa > -1.0);
      const Mask4 misses = abs4(cosa) > 1.0 + ch.elbow_margin;
      regular &= (reaches & combination) | misses;
      for (int root = 0; root < 2; ++root) {
        const int b = 4 * i1 + 2 * i5 + root;  // solve_three_parallel's order
        exists[b] = reaches;
        for (int j = 0; j < 6; ++j) C[b][j] = c[root][j], S[b][j] = sn[root][j];
      }
    }
  }
  // Angles in (-pi, pi] (detail::wrap_angle of atan2's), in one vector pass (|c| or |s| >=
  // 1/sqrt 2: atan2_one's domain).
  Lane4 X[kBranches][6];
  {
    const double* __restrict c = reinterpret_cast<const double*>(C);
    const double* __restrict sn = reinterpret_cast<const double*>(S);
    double* __restrict x = reinterpret_cast<double*>(X);
#pragma omp simd
    for (int i = 0; i < kBranches * 6 * kBatchLanes; ++i) x[i] = atan2_one(sn[i], c[i]);
  }
  // Each branch's copy nearest the reference (write_nearest_solution's rule: each joint's nearest
  // copy within limits, ties to the smaller), its squared distance; +inf without one.
  Lane4 ref[6];
  for (int j = 0; j < 6; ++j) ref[j] = load4(in.ref[j]);
  const Lane4 inf = splat(std::numeric_limits<double>::infinity());
  Lane4 Q[kBranches][6], d2[kBranches];
  Mask4 tie = Mask4{};
  for (int b = 0; b < kBranches; ++b) {
    Lane4 d = splat(0.0);
    Mask4 valid = Mask4{} == Mask4{};
    for (int j = 0; j < 6; ++j) {
      Lane4& x = X[b][j];
      x = x <= -std::numbers::pi ? x + kTwoPi : x;
      Lane4 q;
      if (ch.continuous[j]) {
        const Lane4 t = (ref[j] - x) * (1.0 / kTwoPi);
        const Lane4 m = round4(t);
        tie |= abs4(t - m) > 0.5 - kTieCopy;
        q = x + kTwoPi * m;
      } else {
        const double lo = s.lower[j], hi = s.upper[j];
        const Lane4 m = ceil4((lo - x) * (1.0 / kTwoPi));
        q = x + kTwoPi * m;
        tie |= q < lo;  // the division rounded across an integer
        valid &= q <= hi;
        Lane4 best = abs4(q - ref[j]);
        for (int copy = 1; copy < 3; ++copy) {
          const Lane4 next = x + kTwoPi * (m + copy);
          const Lane4 gap = abs4(next - ref[j]);
          const Mask4 within = next <= hi;
          tie |= within & (abs4(gap - best) < kTieCopy);
          const Mask4 take = within & (gap < best);
          q = take ? next : q;
          best = take ? gap : best;
        }
      }
      Q[b][j] = q;
      d += (q - ref[j]) * (q - ref[j]);
    }
    d2[b] = valid & exists[b] ? d : inf;
  }
  // The nearest branch, its joints gathered.
  Lane4 best_d = inf, best_b = splat(-1.0);
  for (int b = 0; b < kBranches; ++b) {
    const Mask4 take = d2[b] < best_d;
    best_b = take ? splat(b) : best_b;
    best_d = take ? d2[b] : best_d;
  }
  regular &= best_d < inf;
  Lane4 Cb[6], Sb[6], Xb[6], Qb[6];
  for (int j = 0; j < 6; ++j) Cb[j] = Sb[j] = Xb[j] = Qb[j] = splat(0.0);
  for (int b = 0; b < kBranches; ++b) {
    const Mask4 is = best_b == b;
    for (int j = 0; j < 6; ++j) {
      Cb[j] = is ? C[b][j] : Cb[j];
      Sb[j] = is ? S[b][j] : Sb[j];
      Xb[j] = is ? X[b][j] : Xb[j];
      Qb[j] = is ? Q[b][j] : Qb[j];
    }
  }
  // Ties of distance, and branches next to the nearest.
  for (int b = 0; b < kBranches; ++b) {
    const Mask4 other = best_b != b;
    tie |= other & (d2[b] <= best_d * (1.0 + kTieRelative));
    Mask4 near = other;
    for (int j = 0; j < 6; ++j) {
      const Lane4 gap = abs4(X[b][j] - Xb[j]);
      near &= (gap < kApart) | (kTwoPi - gap < kApart);
    }
    tie |= near;
  }
  // The nearest on the exact chain, as solve_impl accepts it without polishing.
  Lane4 pos2, sin2, cosine;
  residual_lanes(ch.axes, ch.points, ch.Mt, G.R, Tt, Sb, Cb, pos2, sin2, cosine);
  regular &= (pos2 + sin2 <= 1e-26) & (cosine > 0.0);
  regular &= ~tie;
  for (int l = 0; l < kBatchLanes; ++l) {
    out.solved[l] = regular[l] != 0;
    for (int j = 0; j < 6; ++j) out.q[l][j] = Qb[j][l];
  }
}

}  // namespace armkin::detail
