#pragma once
// The last steps of the batch kernels, targets in vector lanes: from the candidate branches
// of each lane to its preferred solution (each branch's copies nearest the reference within the
// limits, the nearest branch, its residual check on the exact chain), with the cases that
// solve_nearest decides otherwise (ties, merged branches, polishing) left to it. Include only from
// the kernels' translation units (one per instruction set): everything is inlined. Internal to
// armkin.
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

#include "armkin/ik/analytic.hpp"
#include "lane_vec3.hpp"
#include "residual_lanes.hpp"

namespace armkin::detail {

/// Most branches of one target in a batch kernel (2 x 2 x 2).
inline constexpr int kLaneBranches = 8;

/// What the last steps read of a chain: its joint limits, in the form the copy rule uses, and
/// the exact chain of the residual check.
struct BatchChoiceChain {
  double lower[6], upper[6];
  bool continuous[6];  ///< not two finite limits: the copy nearest the reference
  /// For x in (-pi, pi], the first copy x + 2 pi m within the lower limit has m = m_lo or m_lo + 1,
  /// the last within the upper limit m = m_hi or m_hi + 1.
  double m_lo[6], m_hi[6];
  double axes[18], points[18], Mt[3];
  /// Finite limits within 1e6 rad of 0 spanning less than 6 pi (solve_nearest keeps up to 4
  /// copies of a joint: these have at most 3); a continuous joint: any.
  bool usable = true;
};

/// The limits and residual chain of s (the exact chain, read from the base).
BatchChoiceChain batch_choice_chain(const AnalyticStructure& s);

namespace lane {

/// The candidate branches of a target per lane: each joint's cosine and sine (the residual check's
/// input) and angle in (-pi, pi] (the solution's), and where each branch exists.
template <class L>
struct LaneBranches {
  L c[kLaneBranches][6], s[kLaneBranches][6], x[kLaneBranches][6];
  MaskOf<L> exists[kLaneBranches];
};

template <class L>
[[gnu::always_inline]] inline L abs_lanes(L v) {
  return v < 0.0 ? -v : v;
}

/// x rounded to the nearest integer, ties to even, for |x| < 2^51 (detail::round_even).
template <class L>
[[gnu::always_inline]] inline L round_lanes(L x) {
  constexpr double magic = 6755399441055744.0;
  return (x + magic) - magic;
}

/// a in (-pi, pi] for |a| < 2^50 (detail::wrap_angle).
template <class L>
[[gnu::always_inline]] inline L wrap_lanes(L a) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  a -= two_pi * round_lanes(a * (1.0 / two_pi));
  a = a <= -std::numbers::pi ? a + two_pi : a;
  return a > std::numbers::pi ? a - two_pi : a;
}

/// Lane l's preferred solution into q[j][l] (chain joint j, rad), bit l of the answer set where
/// the lane is regular
/// (`regular`: the closed form's own conditions) and the answer is sure to be solve_nearest's:
/// a branch with every joint within limits, nearest the reference ref (the squared distance of
/// each joint's nearest copy, as write_nearest_solution), apart from every other branch (1e-6
/// rad) and from ties (1e-12 relative, 1e-9 rad between a joint's copies), reaching the target
/// on the exact chain without polishing (solve_impl's test). GR = R_T M_R^T, Tt: the target's
/// rotation against the tip's at q = 0, and its translation.
template <class L>
[[gnu::always_inline]] inline unsigned choose_nearest(const BatchChoiceChain& ch,
                                                      const LaneBranches<L>& br, const L* ref,
                                                      const L* GR, const L* Tt, MaskOf<L> regular,
                                                      double (*q)[kWidth<L>]) {
  using Mask = MaskOf<L>;
  constexpr double two_pi = 2.0 * std::numbers::pi;
  constexpr double kApart = 1e-6, kTieRelative = 1e-12, kTieCopy = 1e-9;
  const L inf = splat_as<L>(std::numeric_limits<double>::infinity());
  L Q[kLaneBranches][6], d2[kLaneBranches];
  Mask tie = Mask{};
  for (int b = 0; b < kLaneBranches; ++b) {
    L d = splat_as<L>(0.0);
    Mask valid = br.exists[b];
    for (int j = 0; j < 6; ++j) {
      const L x = br.x[b][j];
      // The copy nearest the reference, clamped to those within the limits (the distance is
      // convex in the copy's index); a tie of two copies is left to solve_nearest.
      const L t = (ref[j] - x) * (1.0 / two_pi);
      L m = round_lanes(t);
      tie |= br.exists[b] & (abs_lanes(t - m) > 0.5 - kTieCopy);
      if (!ch.continuous[j]) {
        const double lo = ch.lower[j], hi = ch.upper[j];
        const L lo0 = splat_as<L>(ch.m_lo[j]), hi0 = splat_as<L>(ch.m_hi[j]);
        const L m_lo = x + two_pi * lo0 >= lo ? lo0 : lo0 + 1.0;
        const L m_hi = x + two_pi * (hi0 + 1.0) <= hi ? hi0 + 1.0 : hi0;
        const Mask has = m_lo <= m_hi;
        m = m < m_lo ? m_lo : m;
        m = m > m_hi ? m_hi : m;
        const L copy = x + two_pi * m;
        const Mask within = (copy >= lo) & (copy <= hi);
        tie |= br.exists[b] & has & ~within;  // rounding at a limit
        valid &= has;
        Q[b][j] = copy;
      } else {
        Q[b][j] = x + two_pi * m;
      }
      d += (Q[b][j] - ref[j]) * (Q[b][j] - ref[j]);
    }
    d2[b] = valid ? d : inf;
  }
  // The nearest branch, its joints gathered.
  L best_d = inf, best_b = splat_as<L>(-1.0);
  for (int b = 0; b < kLaneBranches; ++b) {
    const Mask take = d2[b] < best_d;
    best_b = take ? splat_as<L>(b) : best_b;
    best_d = take ? d2[b] : best_d;
  }
  regular &= best_d < inf;
  L Cb[6], Sb[6], Xb[6], Qb[6];
  for (int j = 0; j < 6; ++j) Cb[j] = Sb[j] = Xb[j] = Qb[j] = splat_as<L>(0.0);
  for (int b = 0; b < kLaneBranches; ++b) {
    const Mask is = best_b == b;
    for (int j = 0; j < 6; ++j) {
      Cb[j] = is ? br.c[b][j] : Cb[j];
      Sb[j] = is ? br.s[b][j] : Sb[j];
      Xb[j] = is ? br.x[b][j] : Xb[j];
      Qb[j] = is ? Q[b][j] : Qb[j];
    }
  }
  // Ties of distance, and branches next to the nearest (solve_nearest merges those).
  for (int b = 0; b < kLaneBranches; ++b) {
    const Mask other = best_b != b;
    tie |= other & (d2[b] <= best_d * (1.0 + kTieRelative));
    Mask near = other & br.exists[b];
    for (int j = 0; j < 6; ++j) {
      const L gap = abs_lanes(br.x[b][j] - Xb[j]);
      near &= (gap < kApart) | (two_pi - gap < kApart);
    }
    tie |= near;
  }
  // The nearest on the exact chain, as solve_impl accepts a branch without polishing.
  L pos2, sin2, cosine;
  residual_lanes(ch.axes, ch.points, ch.Mt, GR, Tt, Sb, Cb, pos2, sin2, cosine);
  regular &= (pos2 + sin2 <= 1e-26) & (cosine > 0.0);
  regular &= ~tie;
  for (int j = 0; j < 6; ++j) std::memcpy(q[j], &Qb[j], sizeof(L));
  unsigned solved = 0;
  for (int l = 0; l < kWidth<L>; ++l) solved |= regular[l] != 0 ? 1u << l : 0u;
  return solved;
}

}  // namespace lane
}  // namespace armkin::detail
