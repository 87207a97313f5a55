// The closed forms of the 6R families: spherical wrist, three parallel axes, spherical wrist with
// an intersecting shoulder (its arm in solve_intersecting.cpp). Every joint as a (cos, sin) pair;
// the regular wrists and the UR family's lower joints four at a time in vector lanes
// (wrist_lanes.cpp, parallel_lanes.cpp).
#include "families.hpp"

#include <cmath>

#include "../../detail/lanes.hpp"
#include "intersecting.hpp"
#include "parallel_lanes.hpp"
#include "scalar_math.hpp"
#include "wrist_lanes.hpp"

namespace armkin::detail {

namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// Below this |sin| the free pair of a singular wrist is one joint (the first takes the seed).
constexpr double kSingular = 1e-9;

/// |a - b| around the circle, for a, b within a few turns.
double circle_gap(double a, double b) {
  return std::abs(wrap_angle(a - b));
}

/// Tracking follows one root of a subproblem only when the other lies farther from the seed by
/// more than this (rad); else both (near a singularity the two meet, and the seed's noise could
/// pick the wrong one): the nearest of the branches followed is the answer.
constexpr double kTrackMargin = 0.2;

/// The roots [begin, end) of a subproblem to follow: all, or when tracking the one whose joint
/// value sign * theta lies clearly nearest the reference value.
struct Roots {
  int begin, end;
};
Roots pick(double gap0, double gap1, int count, bool track) {
  if (!track || count < 2 || std::abs(gap0 - gap1) <= kTrackMargin) return {0, count};
  return gap1 < gap0 ? Roots{1, 2} : Roots{0, 1};
}
Roots follow(const Angles& a, double sign, double ref, bool track) {
  if (!track || a.count < 2) return {0, a.count};
  return pick(circle_gap(sign * a.angle(0), ref), circle_gap(sign * a.angle(1), ref), a.count,
              track);
}

/// Joint 1's angles (as -theta of subproblem 4); when the target lies on axis 1 every angle
/// solves it: joint 1 takes the seed's value (gap -1 marks it).
Angles first_joint(Angles a, const Reference& ref) {
  if (a.count == 0 && a.exact) {
    a.count = 1;
    a.c[0] = ref.c(0);
    a.s[0] = -ref.s(0);
    a.gap = -1.0;
  }
  return a;
}

/// Joint i := root r of a, or (sign -1) its negative.
void set_joint(double* c, double* s, int i, const Angles& a, int r, double sign = 1.0) {
  c[i] = a.c[r];
  s[i] = sign * a.s[r];
}

/// Joint i := the reference's value.
void set_reference(double* c, double* s, int i, const Reference& ref) {
  c[i] = ref.c(i);
  s[i] = ref.s(i);
}

/// What the wrist must do, as two vectors: Rw h6 and Rw w6 (w6 across h6), Rw the rotation
/// R(h4, q4) R(h5, q5) R(h6, q6) it must make.
struct WristTarget {
  Vec3 u, v;
};

/// The wrist target in the root frame (GR h6, GR w6), before joints 1..3 are taken off.
WristTarget wrist_target(const AnalyticStructure& s, const Mat3& GR, const Vec3& w6) {
  return {GR * s.h[5], GR * w6};
}

/// The wrist target with joint i (axis k, cosine c, sine s) taken off: R_i^T u, R_i^T v.
WristTarget take_off(const WristTarget& w, const Vec3& k, double c, double s) {
  return {rotate_back(k, c, s, w.u), rotate_back(k, c, s, w.v)};
}

/// Wrist: q4, q5, q6 that make the wrist target `w` (joints 1..3 taken off); joints 0..2 of c, s
/// set already. w6: the unit vector across h6 of w.
void solve_wrist(const AnalyticStructure& s, const WristTarget& w, const Vec3& w6,
                 const Reference& ref, double* c, double* sn, Branches& out) {
  const Vec3& h4 = s.h[3];
  const Vec3& h5 = s.h[4];
  const Vec3& h6 = s.h[5];
  const Vec3& u = w.u;
  // q6 once q4 and q5 are set: the angle about h6 from w6 to R5^T R4^T v (= R6 w6).
  auto finish = [&](bool singular) {
    const Vec3 v6 = rotate_back(h5, c[4], sn[4], rotate_back(h4, c[3], sn[3], w.v));
    unit_angle(h6.dot(w6.cross(v6)), w6.dot(v6), c[5], sn[5]);
    out.add(c, sn, singular);
  };
  if (h4.cross(u).norm() < kSingular) {
    // R5 h6 along h4: q4 and q6 turn about one line; q4 takes the seed's value.
    set_reference(c, sn, 3, ref);
    const Angles a5 = subproblem1(h5, h6, rotate_back(h4, c[3], sn[3], u));
    if (!usable(a5, out.orientation_gap)) return;
    set_joint(c, sn, 4, a5, 0);
    finish(true);
    return;
  }
  const AnglePairs a = subproblem2(h4, h5, u, h6);
  if (!usable(a, out.orientation_gap)) return;
  auto gap = [&](int i) {
    return std::max(circle_gap(-a.first.angle(i), ref.q[3]),
                    circle_gap(a.second.angle(i), ref.q[4]));
  };
  const Roots pair = out.track && a.count == 2 ? pick(gap(0), gap(1), 2, true) : Roots{0, a.count};
  for (int i = pair.begin; i < pair.end; ++i) {
    set_joint(c, sn, 3, a.first, i, -1.0);
    set_joint(c, sn, 4, a.second, i);
    finish(false);
  }
}

/// An arm branch before its wrist: joints 1..3 (cosines and sines), the wrist target with them
/// taken off, and whether a shoulder joint took the seed's value.
struct ArmBranch {
  double c[3], s[3];
  WristTarget w;
  bool free = false;
};
/// At most four arm branches (2 x 2).
constexpr int kMaxArms = 4;

/// The wrists of n arm branches, in their order: the regular ones four at a time in vector lanes
/// (solve_wrist_lanes), the others (and all when tracking) by solve_wrist.
void solve_wrists(const AnalyticStructure& s, const ArmBranch* arms, int n, const Vec3& w6,
                  const Reference& ref, Branches& out) {
  WristLaneRoots roots;
  const bool lanes = !out.track && n > 1;
  if (lanes) {
    WristLanes in;
    for (int l = 0; l < 4; ++l) {
      const WristTarget& w = arms[l < n ? l : n - 1].w;
      for (int r = 0; r < 3; ++r) {
        in.u[r][l] = w.u[r];
        in.v[r][l] = w.v[r];
      }
    }
    solve_wrist_lanes({s.h[3], s.h[4], s.h[5], w6}, in, kSingular, kSubproblem2Exact, roots);
  }
  for (int i = 0; i < n; ++i) {
    double c[6], sn[6];
    std::copy(arms[i].c, arms[i].c + 3, c);
    std::copy(arms[i].s, arms[i].s + 3, sn);
    out.shoulder_free = arms[i].free;  // marks this arm branch's solutions singular
    if (!lanes || !roots.regular[i]) {
      solve_wrist(s, arms[i].w, w6, ref, c, sn, out);
      continue;
    }
    for (int root = 0; root < 2; ++root) {
      std::copy(roots.c[i][root], roots.c[i][root] + 3, c + 3);
      std::copy(roots.s[i][root], roots.s[i][root] + 3, sn + 3);
      out.add(c, sn, false);
    }
  }
}

void solve_spherical(const AnalyticStructure& s, const Eigen::Isometry3d& G, const Reference& ref,
                     Branches& out) {
  const Vec3 Wt = G * s.centre;
  const Angles a1 =
      first_joint(subproblem4(s.h[1], s.h[0], Wt - s.p[0], s.h[1].dot(s.centre - s.p[0])), ref);
  if (!usable(a1, out.position_gap)) return;
  out.shoulder_free = a1.gap < 0.0;
  const Vec3 w6 = perpendicular(s.h[5]);
  const WristTarget w0 = wrist_target(s, G.linear(), w6);
  ArmBranch arms[kMaxArms];
  int n = 0;
  double c[6], sn[6];
  const Roots r1 = follow(a1, -1.0, ref.q[0], out.track);
  for (int i1 = r1.begin; i1 < r1.end; ++i1) {
    set_joint(c, sn, 0, a1, i1, -1.0);
    const Vec3 v = s.p[0] + rotate_back(s.h[0], c[0], sn[0], Wt - s.p[0]);
    const WristTarget w1 = take_off(w0, s.h[0], c[0], sn[0]);
    const Angles a3 = subproblem3(s.h[2], s.centre - s.p[2], s.p[1] - s.p[2], (v - s.p[1]).norm());
    if (!usable(a3, out.position_gap)) continue;
    const Roots r3 = follow(a3, 1.0, ref.q[2], out.track);
    for (int i3 = r3.begin; i3 < r3.end; ++i3) {
      set_joint(c, sn, 2, a3, i3);
      const Vec3 r3W = s.p[2] + rotate(s.h[2], c[2], sn[2], s.centre - s.p[2]);
      const Angles a2 = subproblem1_angle(s.h[1], r3W - s.p[1], v - s.p[1]);
      if (a2.count) {
        set_joint(c, sn, 1, a2, 0);
      } else {
        set_reference(c, sn, 1, ref);
      }
      ArmBranch& arm = arms[n++];
      std::copy(c, c + 3, arm.c);
      std::copy(sn, sn + 3, arm.s);
      arm.w = take_off(take_off(w1, s.h[1], c[1], sn[1]), s.h[2], c[2], sn[2]);
      arm.free = out.shoulder_free;
    }
  }
  solve_wrists(s, arms, n, w6, ref, out);
}

/// The three-parallel family below joints 1 and 5 (c, sn hold them): q6, the turn of the parallel
/// joints, q3, q2, q4; one (q1, q5) combination, its branches added in order.
void solve_parallel_combination(const ParallelProblem& problem, const Reference& ref, double* c,
                                double* sn, Branches& out) {
  const ParallelConstants& k = problem.k;
  const Vec3& h2 = k.h[1];
  const Eigen::Isometry3d& G = problem.G;
  const Vec3& u2 = k.u2;
  const Vec3 g2 = G.linear().transpose() * rotate(k.h[0], c[0], sn[0], h2);
  const Vec3 pv = rotate_back(k.h[4], c[4], sn[4], h2);
  // h2 along axis 6: q6 turns with q2 + q3 + q4, and takes the seed's value.
  const bool singular = k.h[5].cross(pv).norm() < k.singular;
  const Angles a6 = singular ? Angles{} : subproblem1_angle(k.h[5], pv, g2);
  if (a6.count) {
    set_joint(c, sn, 5, a6, 0, -1.0);
  } else {
    set_reference(c, sn, 5, ref);
  }
  // theta = q2 + sign3 q3 + sign4 q4, the turn of the three parallel joints: it takes u2 to
  // R1^T GR R6^T R5^T u2.
  const Vec3 R234_u2 = rotate_back(
      k.h[0], c[0], sn[0],
      G.linear() * rotate_back(k.h[5], c[5], sn[5], rotate_back(k.h[4], c[4], sn[4], u2)));
  const Angles at = subproblem1_angle(h2, u2, R234_u2);
  // e2 e3 p4 from the target: G e6^-1 e5^-1 p4, then e1^-1.
  const Vec3 b5 = k.p[4] + rotate_back(k.h[4], c[4], sn[4], k.p[3] - k.p[4]);
  const Vec3 b6 = k.p[5] + rotate_back(k.h[5], c[5], sn[5], b5 - k.p[5]);
  const Vec3 Y = k.p[0] + rotate_back(k.h[0], c[0], sn[0], G * b6 - k.p[0]);
  const Angles a3 = subproblem3(k.h[2], k.p[3] - k.p[2], k.p[1] - k.p[2], (Y - k.p[1]).norm());
  if (!usable(a3, out.position_gap)) return;
  const Roots r3 = follow(a3, 1.0, ref.q[2], out.track);
  for (int i3 = r3.begin; i3 < r3.end; ++i3) {
    set_joint(c, sn, 2, a3, i3);
    const Vec3 r3p4 = k.p[2] + rotate(k.h[2], c[2], sn[2], k.p[3] - k.p[2]);
    const Angles a2 = subproblem1_angle(h2, r3p4 - k.p[1], Y - k.p[1]);
    if (a2.count) {
      set_joint(c, sn, 1, a2, 0);
    } else {
      set_reference(c, sn, 1, ref);
    }
    // q4 = sign4 (theta - q2 - sign3 q3), as cosines and sines of differences.
    const double s3 = k.sign3 * sn[2];
    const double c_d = at.c[0] * c[1] + at.s[0] * sn[1];  // theta - q2
    const double s_d = at.s[0] * c[1] - at.c[0] * sn[1];
    c[3] = c_d * c[2] + s_d * s3;
    sn[3] = k.sign4 * (s_d * c[2] - c_d * s3);
    out.add(c, sn, singular);
  }
}

void solve_three_parallel(const AnalyticStructure& s, const Eigen::Isometry3d& G,
                          const Reference& ref, Branches& out) {
  const Vec3& h2 = s.h[1];
  const Angles a1 =
      first_joint(subproblem4(h2, s.h[0], G * s.centre - s.p[0], h2.dot(s.centre - s.p[0])), ref);
  if (!usable(a1, out.position_gap)) return;
  out.shoulder_free = a1.gap < 0.0;
  ParallelProblem problem;
  problem.k = parallel_constants(s, kSingularFromRoot);
  problem.G = G;
  const Vec3 GR_h6 = G.linear() * s.h[5];
  // The (q1, q5) combinations, in order.
  double c1[4], s1[4], c5[4], s5[4];
  int n = 0;
  bool exact = true;
  const Roots r1 = follow(a1, -1.0, ref.q[0], out.track);
  for (int i1 = r1.begin; i1 < r1.end; ++i1) {
    const double c = a1.c[i1], sn = -a1.s[i1];
    const Angles a5 = subproblem4(h2, s.h[4], s.h[5], rotate(s.h[0], c, sn, h2).dot(GR_h6));
    if (!usable(a5, out.orientation_gap)) continue;
    exact = exact && a5.exact;
    const Roots r5 = follow(a5, 1.0, ref.q[4], out.track);
    for (int i5 = r5.begin; i5 < r5.end; ++i5, ++n) {
      c1[n] = c, s1[n] = sn;
      c5[n] = a5.c[i5], s5[n] = a5.s[i5];
    }
  }
  // Four at once in vector lanes where the roots are regular (not when tracking: it follows
  // fewer); the rest one at a time.
  ParallelLaneRoots roots;
  const bool lanes = !out.track && n == 4 && exact && a1.exact;
  if (lanes) {
    ParallelLanes in;
    std::copy(c1, c1 + 4, in.c1);
    std::copy(s1, s1 + 4, in.s1);
    std::copy(c5, c5 + 4, in.c5);
    std::copy(s5, s5 + 4, in.s5);
    solve_parallel_lanes(problem, in, roots);
  }
  for (int i = 0; i < n; ++i) {
    double c[6], sn[6];
    if (lanes && roots.regular[i]) {
      out.add(roots.c[i][0], roots.s[i][0], false);
      out.add(roots.c[i][1], roots.s[i][1], false);
      continue;
    }
    c[0] = c1[i], sn[0] = s1[i];
    c[4] = c5[i], sn[4] = s5[i];
    solve_parallel_combination(problem, ref, c, sn, out);
  }
}

/// Spherical wrist, intersecting shoulder: the arm from solve_intersecting.cpp, then the wrist.
void solve_intersecting(const AnalyticStructure& s, const Eigen::Isometry3d& G,
                        const Reference& ref, Branches& out) {
  ArmBranches arm;
  solve_intersecting_arm(s, G * s.centre, ref, arm);
  out.position_gap = std::min(out.position_gap, arm.gap);
  const Vec3 w6 = perpendicular(s.h[5]);
  const WristTarget w0 = wrist_target(s, G.linear(), w6);
  ArmBranch arms[kMaxArms];
  for (int i = 0; i < arm.count; ++i) {
    std::copy(arm.c[i], arm.c[i] + 3, arms[i].c);
    std::copy(arm.s[i], arm.s[i] + 3, arms[i].s);
    arms[i].w = w0;
    for (int j = 0; j < 3; ++j) arms[i].w = take_off(arms[i].w, s.h[j], arm.c[i][j], arm.s[i][j]);
    arms[i].free = arm.free[i];
  }
  solve_wrists(s, arms, arm.count, w6, ref, out);
  out.shoulder_free = arm.shoulder_free;
}
}  // namespace

void solve_family(const AnalyticStructure& f, const Eigen::Isometry3d& G, const Reference& ref,
                  Branches& out) {
  if (f.family == AnalyticFamily::spherical_wrist) {
    solve_spherical(f, G, ref, out);
  } else if (f.family == AnalyticFamily::intersecting_shoulder) {
    solve_intersecting(f, G, ref, out);
  } else {
    solve_three_parallel(f, G, ref, out);
  }
}

/// x[k] := atan2(s[k], c[k]) for the n unit pairs (|c| or |s| >= 1/sqrt 2: the kernel's domain).
/// GCC vectorises the loop in the AVX2 clone; clang (the fuzz build) does not, and says so.
#if defined(__clang__)
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wpass-failed"
#endif
ARMKIN_CLONES void angles_of(const double* __restrict c, const double* __restrict s,
                             double* __restrict x, int n) {
#pragma omp simd
  for (int k = 0; k < n; ++k) x[k] = atan2_one(s[k], c[k]);
}
#if defined(__clang__)
#pragma clang diagnostic pop
#endif

void take_angles(Branches& br) {
  angles_of(br.c[0], br.s[0], br.x[0], 6 * br.count);
}

}  // namespace armkin::detail
