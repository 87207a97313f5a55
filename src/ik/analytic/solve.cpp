// The closed forms of the 6R families (subproblem decomposition), Newton polishing on the exact
// product of exponentials, the +-2 pi copies within limits, statuses and ordering.
#include <fmt/format.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "../../detail/fast_round.hpp"
#include "../../detail/lanes.hpp"
#include "../target_rotation.hpp"
#include "armkin/ik/analytic.hpp"
#include "branch_residuals.hpp"
#include "intersecting.hpp"
#include "parallel_lanes.hpp"
#include "scalar_math.hpp"
#include "solution_set.hpp"
#include "subproblems.hpp"
#include "wrist_lanes.hpp"

namespace armkin {

namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using detail::Angles;

constexpr double kTwoPi = 2.0 * std::numbers::pi;
/// Pose residual (m, rad) a polished solution must reach to count as a solution.
constexpr double kAcceptResidual = 1e-9;
/// Below this |sin| the free pair of a singular wrist is one joint (the first takes the seed).
constexpr double kSingular = 1e-9;
/// The same test on a joint angle that subproblem 4 gave: near 0 it comes from a square root
/// (cos q = 1 - e), so rounding of 1e-16 in the target puts it ~1e-8 away from the singularity.
constexpr double kSingularFromRoot = 1e-7;
/// Two base solutions closer than this (rad, every joint) are one.
constexpr double kSame = 1e-9;
/// ... or closer than this many times their larger residual (m + rad): a solution with residual
/// r is known only to about r / (the chain's conditioning).
constexpr double kSameResidualFactor = 10.0;
/// A branch that polishing moved by more than this (rad, some joint) sat near a fold of the exact
/// chain: its partner on the fold's other side is looked for as well.
constexpr double kFoldMove = 1e-8;
/// How far beyond its limits (or from 0, for a continuous joint) a seed value counts, rad.
constexpr double kSeedReach = 1e6;
/// A target farther than the reach bound plus this (m) is unreachable without a solve.
constexpr double kBeyondReach = 1e-6;
/// A target rotation with max |R^T R - I| above this is made orthonormal before the solve.
constexpr double kRotationRounding = 1e-12;
/// Most Newton steps of one polish.
constexpr int kPolishSteps = 16;
/// A polish step that leaves more than this fraction of a residual above kStallFloor (m + rad)
/// made no progress: the target is missed (below the floor, a fold converging slowly goes on).
constexpr double kPolishStall = 0.9;
constexpr double kStallFloor = 1e-6;
/// Most branches of one target (2 x 2 x 2, plus the singular ones).
constexpr int kMaxBranches = detail::kMaxResidualBranches;

/// Rotation about the unit axis k by the angle whose cosine and sine are c and s (Rodrigues).
Mat3 rot(const Vec3& k, double c, double s) {
  const double v = 1.0 - c;
  Mat3 R;
  R << c + k.x() * k.x() * v, k.x() * k.y() * v - k.z() * s, k.x() * k.z() * v + k.y() * s,
      k.y() * k.x() * v + k.z() * s, c + k.y() * k.y() * v, k.y() * k.z() * v - k.x() * s,
      k.z() * k.x() * v - k.y() * s, k.z() * k.y() * v + k.x() * s, c + k.z() * k.z() * v;
  return R;
}

/// Rotation of angle t about the unit axis k.
Mat3 rot(const Vec3& k, double t) {
  double s, c;
  detail::sincos_fast(t, s, c);
  return rot(k, c, s);
}

/// A unit vector perpendicular to the unit vector k.
Vec3 perpendicular(const Vec3& k) {
  const Vec3 a = std::abs(k.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return k.cross(a).normalized();
}

/// a in (-pi, pi]. The values come from atan2 and a few Newton steps, so one rounded multiple
/// of 2 pi is exact enough (std::remainder, exact for any size, cost a quarter of a solve).
double wrap(double a) {
  a -= kTwoPi * detail::round_even(a * (1.0 / kTwoPi));
  if (a <= -std::numbers::pi) a += kTwoPi;
  if (a > std::numbers::pi) a -= kTwoPi;
  return a;
}

/// The branches of one target (each joint's cosine and sine, what the closed forms compute, then
/// its angle, rad in [-pi, pi], taken for all branches at once), with the smallest gaps of the
/// subproblems that had no exact answer.
struct Branches {
  double c[kMaxBranches][6], s[kMaxBranches][6], x[kMaxBranches][6];
  bool singular[kMaxBranches];
  int count = 0;
  double position_gap = std::numeric_limits<double>::infinity();
  double orientation_gap = std::numeric_limits<double>::infinity();
  bool shoulder_free = false;  ///< the target on axis 1: joint 1 took the seed's value
  bool track = false;          ///< follow only the roots nearest the reference (solve_tracking)
  void add(const double* cosines, const double* sines, bool is_singular) {
    if (count == kMaxBranches) return;
    std::copy(cosines, cosines + 6, c[count]);
    std::copy(sines, sines + 6, s[count]);
    singular[count] = is_singular || shoulder_free;
    ++count;
  }
};

/// |a - b| around the circle, for a, b within a few turns.
double circle_gap(double a, double b) {
  return std::abs(wrap(a - b));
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
Angles first_joint(Angles a, const detail::Reference& ref) {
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
void set_reference(double* c, double* s, int i, const detail::Reference& ref) {
  c[i] = ref.c(i);
  s[i] = ref.s(i);
}

using detail::rotate;

/// R(k, q)^T v, q given by its cosine c and sine s.
Vec3 rotate_back(const Vec3& k, double c, double s, const Vec3& v) {
  return rotate(k, c, -s, v);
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
                 const detail::Reference& ref, double* c, double* sn, Branches& out) {
  const Vec3& h4 = s.h[3];
  const Vec3& h5 = s.h[4];
  const Vec3& h6 = s.h[5];
  const Vec3& u = w.u;
  // q6 once q4 and q5 are set: the angle about h6 from w6 to R5^T R4^T v (= R6 w6).
  auto finish = [&](bool singular) {
    const Vec3 v6 = rotate_back(h5, c[4], sn[4], rotate_back(h4, c[3], sn[3], w.v));
    detail::unit_angle(h6.dot(w6.cross(v6)), w6.dot(v6), c[5], sn[5]);
    out.add(c, sn, singular);
  };
  if (h4.cross(u).norm() < kSingular) {
    // R5 h6 along h4: q4 and q6 turn about one line; q4 takes the seed's value.
    set_reference(c, sn, 3, ref);
    const Angles a5 = detail::subproblem1(h5, h6, rotate_back(h4, c[3], sn[3], u));
    if (!detail::usable(a5, out.orientation_gap)) return;
    set_joint(c, sn, 4, a5, 0);
    finish(true);
    return;
  }
  const detail::AnglePairs a = detail::subproblem2(h4, h5, u, h6);
  if (!detail::usable(a, out.orientation_gap)) return;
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
                  const detail::Reference& ref, Branches& out) {
  detail::WristLaneRoots roots;
  const bool lanes = !out.track && n > 1;
  if (lanes) {
    detail::WristLanes in;
    for (int l = 0; l < 4; ++l) {
      const WristTarget& w = arms[l < n ? l : n - 1].w;
      for (int r = 0; r < 3; ++r) {
        in.u[r][l] = w.u[r];
        in.v[r][l] = w.v[r];
      }
    }
    detail::solve_wrist_lanes({s.h[3], s.h[4], s.h[5], w6}, in, kSingular,
                              detail::kSubproblem2Exact, roots);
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

void solve_spherical(const AnalyticStructure& s, const Eigen::Isometry3d& G,
                     const detail::Reference& ref, Branches& out) {
  const Vec3 Wt = G * s.centre;
  const Angles a1 = first_joint(
      detail::subproblem4(s.h[1], s.h[0], Wt - s.p[0], s.h[1].dot(s.centre - s.p[0])), ref);
  if (!detail::usable(a1, out.position_gap)) return;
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
    const Angles a3 =
        detail::subproblem3(s.h[2], s.centre - s.p[2], s.p[1] - s.p[2], (v - s.p[1]).norm());
    if (!detail::usable(a3, out.position_gap)) continue;
    const Roots r3 = follow(a3, 1.0, ref.q[2], out.track);
    for (int i3 = r3.begin; i3 < r3.end; ++i3) {
      set_joint(c, sn, 2, a3, i3);
      const Vec3 r3W = s.p[2] + rotate(s.h[2], c[2], sn[2], s.centre - s.p[2]);
      const Angles a2 = detail::subproblem1_angle(s.h[1], r3W - s.p[1], v - s.p[1]);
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
void solve_parallel_combination(const detail::ParallelProblem& problem,
                                const detail::Reference& ref, double* c, double* sn,
                                Branches& out) {
  const AnalyticStructure& s = *problem.chain;
  const Vec3& h2 = s.h[1];
  const Eigen::Isometry3d& G = problem.G;
  const Vec3& u2 = problem.u2;
  const Vec3 g2 = G.linear().transpose() * rotate(s.h[0], c[0], sn[0], h2);
  const Vec3 pv = rotate_back(s.h[4], c[4], sn[4], h2);
  // h2 along axis 6: q6 turns with q2 + q3 + q4, and takes the seed's value.
  const bool singular = s.h[5].cross(pv).norm() < problem.singular;
  const Angles a6 = singular ? Angles{} : detail::subproblem1_angle(s.h[5], pv, g2);
  if (a6.count) {
    set_joint(c, sn, 5, a6, 0, -1.0);
  } else {
    set_reference(c, sn, 5, ref);
  }
  // theta = q2 + sign3 q3 + sign4 q4, the turn of the three parallel joints: it takes u2 to
  // R1^T GR R6^T R5^T u2.
  const Vec3 R234_u2 = rotate_back(
      s.h[0], c[0], sn[0],
      G.linear() * rotate_back(s.h[5], c[5], sn[5], rotate_back(s.h[4], c[4], sn[4], u2)));
  const Angles at = detail::subproblem1_angle(h2, u2, R234_u2);
  // e2 e3 p4 from the target: G e6^-1 e5^-1 p4, then e1^-1.
  const Vec3 b5 = s.p[4] + rotate_back(s.h[4], c[4], sn[4], s.p[3] - s.p[4]);
  const Vec3 b6 = s.p[5] + rotate_back(s.h[5], c[5], sn[5], b5 - s.p[5]);
  const Vec3 Y = s.p[0] + rotate_back(s.h[0], c[0], sn[0], G * b6 - s.p[0]);
  const Angles a3 =
      detail::subproblem3(s.h[2], s.p[3] - s.p[2], s.p[1] - s.p[2], (Y - s.p[1]).norm());
  if (!detail::usable(a3, out.position_gap)) return;
  const Roots r3 = follow(a3, 1.0, ref.q[2], out.track);
  for (int i3 = r3.begin; i3 < r3.end; ++i3) {
    set_joint(c, sn, 2, a3, i3);
    const Vec3 r3p4 = s.p[2] + rotate(s.h[2], c[2], sn[2], s.p[3] - s.p[2]);
    const Angles a2 = detail::subproblem1_angle(h2, r3p4 - s.p[1], Y - s.p[1]);
    if (a2.count) {
      set_joint(c, sn, 1, a2, 0);
    } else {
      set_reference(c, sn, 1, ref);
    }
    // q4 = sign4 (theta - q2 - sign3 q3), as cosines and sines of differences.
    const double s3 = problem.sign3 * sn[2];
    const double c_d = at.c[0] * c[1] + at.s[0] * sn[1];  // theta - q2
    const double s_d = at.s[0] * c[1] - at.c[0] * sn[1];
    c[3] = c_d * c[2] + s_d * s3;
    sn[3] = problem.sign4 * (s_d * c[2] - c_d * s3);
    out.add(c, sn, singular);
  }
}

void solve_three_parallel(const AnalyticStructure& s, const Eigen::Isometry3d& G,
                          const detail::Reference& ref, Branches& out) {
  const Vec3& h2 = s.h[1];
  const Angles a1 = first_joint(
      detail::subproblem4(h2, s.h[0], G * s.centre - s.p[0], h2.dot(s.centre - s.p[0])), ref);
  if (!detail::usable(a1, out.position_gap)) return;
  out.shoulder_free = a1.gap < 0.0;
  detail::ParallelProblem problem;
  problem.chain = &s;
  problem.G = G;
  problem.u2 = perpendicular(h2);
  problem.sign3 = s.h[2].dot(h2) > 0.0 ? 1.0 : -1.0;
  problem.sign4 = s.h[3].dot(h2) > 0.0 ? 1.0 : -1.0;
  problem.singular = kSingularFromRoot;
  const Vec3 GR_h6 = G.linear() * s.h[5];
  // The (q1, q5) combinations, in order.
  double c1[4], s1[4], c5[4], s5[4];
  int n = 0;
  bool exact = true;
  const Roots r1 = follow(a1, -1.0, ref.q[0], out.track);
  for (int i1 = r1.begin; i1 < r1.end; ++i1) {
    const double c = a1.c[i1], sn = -a1.s[i1];
    const Angles a5 = detail::subproblem4(h2, s.h[4], s.h[5], rotate(s.h[0], c, sn, h2).dot(GR_h6));
    if (!detail::usable(a5, out.orientation_gap)) continue;
    exact = exact && a5.exact;
    const Roots r5 = follow(a5, 1.0, ref.q[4], out.track);
    for (int i5 = r5.begin; i5 < r5.end; ++i5, ++n) {
      c1[n] = c, s1[n] = sn;
      c5[n] = a5.c[i5], s5[n] = a5.s[i5];
    }
  }
  // Four at once in vector lanes where the roots are regular (not when tracking: it follows
  // fewer); the rest one at a time.
  detail::ParallelLaneRoots roots;
  const bool lanes = !out.track && n == 4 && exact && a1.exact;
  if (lanes) {
    detail::ParallelLanes in;
    std::copy(c1, c1 + 4, in.c1);
    std::copy(s1, s1 + 4, in.s1);
    std::copy(c5, c5 + 4, in.c5);
    std::copy(s5, s5 + 4, in.s5);
    detail::solve_parallel_lanes(problem, in, roots);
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
                        const detail::Reference& ref, Branches& out) {
  detail::ArmBranches arm;
  detail::solve_intersecting_arm(s, G * s.centre, ref, arm);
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

/// x[k] := atan2(s[k], c[k]) for the n unit pairs (|c| or |s| >= 1/sqrt 2: the kernel's domain).
/// GCC vectorises the loop in the AVX2 clone; clang (the fuzz build) does not, and says so.
#if defined(__clang__)
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wpass-failed"
#endif
ARMKIN_CLONES void angles_of(const double* __restrict c, const double* __restrict s,
                             double* __restrict x, int n) {
#pragma omp simd
  for (int k = 0; k < n; ++k) x[k] = detail::atan2_one(s[k], c[k]);
}
#if defined(__clang__)
#pragma clang diagnostic pop
#endif

/// Position and orientation residual of x against T, and the 6 x 6 Jacobian when asked.
void residual(const AnalyticStructure& s, const double* x, const Eigen::Isometry3d& T,
              Eigen::Matrix<double, 6, 1>& e, Eigen::Matrix<double, 6, 6>* J) {
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  Vec3 w[6], r[6];
  for (int i = 0; i < 6; ++i) {
    w[i] = R * s.h[i];
    r[i] = R * s.p[i] + t;
    const Mat3 Ri = rot(s.h[i], x[i]);
    t += R * (s.p[i] - Ri * s.p[i]);
    R = R * Ri;
  }
  const Vec3 p_tip = R * s.M.translation() + t;
  const Mat3 R_tip = R * s.M.linear();
  e.head<3>() = T.translation() - p_tip;
  const Eigen::AngleAxisd aa(T.linear() * R_tip.transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  if (J != nullptr) {
    for (int i = 0; i < 6; ++i) {
      J->col(i).head<3>() = w[i].cross(p_tip - r[i]);
      J->col(i).tail<3>() = w[i];
    }
  }
}

/// Newton steps on the exact chain until the residual is below 1e-13 (at most kPolishSteps: near
/// a fold, where two solutions meet, Newton converges linearly, halving the residual), or until
/// two steps in a row cut it by less than kPolishStall (a least-squares point of a target the
/// chain misses by more than kStallFloor); returns the final position and orientation residuals.
void polish(const AnalyticStructure& s, double* x, const Eigen::Isometry3d& T, double& pos,
            double& ori) {
  Eigen::Matrix<double, 6, 1> e;
  Eigen::Matrix<double, 6, 6> J;
  residual(s, x, T, e, &J);
  double norm = e.norm();
  int stalled = 0;
  for (int it = 0; it < kPolishSteps && norm > 1e-13 && stalled < 2; ++it) {
    const Eigen::Matrix<double, 6, 6> A =
        J.transpose() * J + 1e-18 * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::Matrix<double, 6, 1> dx = A.ldlt().solve(J.transpose() * e);
    if (!dx.allFinite()) break;
    for (int i = 0; i < 6; ++i) x[i] += dx[i];
    residual(s, x, T, e, &J);
    const double next = e.norm();
    stalled = next > kPolishStall * norm && next > kStallFloor ? stalled + 1 : 0;
    norm = next;
  }
  pos = e.head<3>().norm();
  ori = e.tail<3>().norm();
}

}  // namespace

AnalyticIk::AnalyticIk(const Model& model, const AnalyticStructure& structure)
    : s_(structure),
      family_chain_(structure.reversed ? reversed_chain(structure) : structure),
      dof_(model.dof()),
      default_q_(model.dof()) {
  const Eigen::VectorXd lo = model.lower_limits(), hi = model.upper_limits();
  for (int i = 0; i < dof_; ++i) {
    default_q_[i] = std::isfinite(lo[i]) && std::isfinite(hi[i]) ? 0.5 * (lo[i] + hi[i]) : 0.0;
  }
  const std::vector<std::string> names = model.dof_names();
  for (int i = 0; i < 6; ++i) names_[i] = names[static_cast<std::size_t>(s_.q_index[i])];
  // Each joint turns what follows it about a line through its point: the tip stays within the
  // sum of the distances from point to point (and to the tip) of joint 1's point.
  for (int i = 0; i < 5; ++i) reach_m_ += (s_.p[i + 1] - s_.p[i]).norm();
  reach_m_ += (s_.M.translation() - s_.p[5]).norm();
}

std::string AnalyticIk::description() const {
  return fmt::format("analytic ({}{})", to_string(s_.family),
                     s_.reversed ? ", read from the tip" : "");
}

Eigen::Isometry3d AnalyticIk::tip_pose(const double* x) const {
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  for (int i = 0; i < 6; ++i) {
    const Mat3 Ri = rot(s_.h[i], x[i]);
    t += R * (s_.p[i] - Ri * s_.p[i]);
    R = R * Ri;
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R * s_.M.linear();
  T.translation() = R * s_.M.translation() + t;
  return T;
}

IkResult AnalyticIk::solve(const Eigen::Isometry3d& T_root_tip, const Eigen::VectorXd* seed) const {
  IkResult result;
  solve(T_root_tip, seed, result);
  return result;
}

void AnalyticIk::solve(const Eigen::Isometry3d& T_root_tip, const Eigen::VectorXd* seed,
                       IkResult& result) const {
  solve_impl(T_root_tip, seed, result, Answer::all);
}

void AnalyticIk::solve_nearest(const Eigen::Isometry3d& T_root_tip, const Eigen::VectorXd* seed,
                               IkResult& result) const {
  solve_impl(T_root_tip, seed, result, Answer::nearest);
}

void AnalyticIk::solve_tracking(const Eigen::Isometry3d& T_root_tip, const Eigen::VectorXd& seed,
                                IkResult& result) const {
  solve_impl(T_root_tip, &seed, result, Answer::tracking);
  if (result.solutions.empty()) {
    solve_impl(T_root_tip, &seed, result, Answer::nearest);
    return;
  }
  const Eigen::VectorXd& q = result.solutions.front().q;
  for (int i = 0; i < 6; ++i) {
    if (std::abs(q[s_.q_index[i]] - seed[s_.q_index[i]]) > kTrackGap) {
      solve_impl(T_root_tip, &seed, result, Answer::nearest);
      return;
    }
  }
}

void AnalyticIk::singular_message(bool shoulder, std::string& message) const {
  // Chain joint k (1-based) of the family is joint k here, or 7 - k read from the tip.
  auto name = [&](int k) -> const std::string& { return names_[s_.reversed ? 6 - k : k - 1]; };
  const bool parallel = s_.family == AnalyticFamily::three_parallel;
  const std::string centre =
      !s_.reversed ? std::string("wrist centre")
      : parallel   ? fmt::format("meeting point of the axes of '{}' and '{}'", name(5), name(6))
                 : fmt::format("meeting point of the axes of '{}', '{}' and '{}'", name(4), name(5),
                               name(6));
  if (shoulder && s_.family == AnalyticFamily::intersecting_shoulder) {
    message = fmt::format(
        "shoulder singular: the {} lies on the axis of '{}' or '{}'; that joint takes the seed's "
        "value (or mid-limits)",
        centre, name(1), name(2));
  } else if (shoulder) {
    message = fmt::format(
        "shoulder singular: the {} lies on the axis of '{}'; that joint takes the seed's value "
        "(or mid-limits)",
        centre, name(1));
  } else if (!parallel) {
    message = fmt::format(
        "wrist singular: the axes of '{}' and '{}' are aligned; '{}' takes the seed's value (or "
        "mid-limits) and '{}' makes up the rest",
        name(4), name(6), name(4), name(6));
  } else {
    message = fmt::format(
        "wrist singular: the axis of '{}' is parallel to those of '{}', '{}' and '{}'; '{}' takes "
        "the seed's value (or mid-limits)",
        name(6), name(2), name(3), name(4), name(6));
  }
}

void AnalyticIk::solve_impl(const Eigen::Isometry3d& T_root_tip, const Eigen::VectorXd* seed,
                            IkResult& result, Answer answer) const {
  result.iterations = 0;
  result.restarts = 0;
  result.distance_outside = 0.0;
  result.message.clear();
  if (!T_root_tip.matrix().allFinite() || (seed != nullptr && !seed->allFinite())) {
    result.status = IkStatus::invalid_input;
    result.solutions.clear();
    result.message = "IK target: the pose or the seed is not finite";
    return;
  }
  double orthonormality = 0.0;
  if (std::string problem = detail::target_rotation_problem(T_root_tip.linear(), orthonormality);
      !problem.empty()) {
    result.status = IkStatus::invalid_input;
    result.solutions.clear();
    result.message = std::move(problem);
    return;
  }
  // A rotation off orthonormal by more than rounding (within the tolerance) is solved as the
  // nearest rotation, U V^T of its singular value decomposition: the residual check would refuse
  // every branch of the target as it is.
  Eigen::Isometry3d T_nearest;
  if (orthonormality > kRotationRounding) {
    const Eigen::JacobiSVD<Mat3> svd(T_root_tip.linear(),
                                     Eigen::ComputeFullU | Eigen::ComputeFullV);
    T_nearest.linear() = svd.matrixU() * svd.matrixV().transpose();
    T_nearest.translation() = T_root_tip.translation();
  }
  const Eigen::Isometry3d& T = orthonormality > kRotationRounding ? T_nearest : T_root_tip;
  // Beyond every reach (and, for huge targets, before the subproblems overflow): unreachable.
  const double from_joint1 = (T.translation() - s_.p[0]).stableNorm();
  if (from_joint1 > reach_m_ + kBeyondReach) {
    result.solutions.clear();
    result.status = IkStatus::unreachable;
    result.distance_outside = from_joint1 - reach_m_;
    result.message = fmt::format(
        "the target lies outside the workspace: {:.6g} m beyond the arm's reach from its first "
        "joint",
        result.distance_outside);
    return;
  }
  // Reference of the ordering and values of free joints: the seed, else mid-limits.
  // A seed value farther than kSeedReach beyond the limits counts as that far (the squared
  // distances would lose the other joints' terms, or overflow).
  double ref[6];
  for (int i = 0; i < 6; ++i) {
    const double lo = std::isfinite(s_.lower[i]) ? s_.lower[i] - kSeedReach : -kSeedReach;
    const double hi = std::isfinite(s_.upper[i]) ? s_.upper[i] + kSeedReach : kSeedReach;
    ref[i] =
        seed != nullptr ? std::clamp((*seed)[s_.q_index[i]], lo, hi) : default_q_[s_.q_index[i]];
  }
  // A family read from the tip solves T^-1 on the reversed chain (its joint i is joint 5 - i
  // here); its branches come back in this chain's order.
  const AnalyticStructure& f = family_chain_;
  const bool reversed = s_.reversed;
  double ref_f[6];
  for (int i = 0; i < 6; ++i) ref_f[i] = ref[reversed ? 5 - i : i];
  const detail::Reference reference(ref_f);
  const Eigen::Isometry3d G =
      reversed ? T.inverse(Eigen::Isometry) * s_.M : T * s_.M.inverse(Eigen::Isometry);
  Branches br;
  br.track = answer == Answer::tracking;
  if (f.family == AnalyticFamily::spherical_wrist) {
    solve_spherical(f, G, reference, br);
  } else if (f.family == AnalyticFamily::intersecting_shoulder) {
    solve_intersecting(f, G, reference, br);
  } else {
    solve_three_parallel(f, G, reference, br);
  }
  if (reversed) {
    for (int b = 0; b < br.count; ++b) {
      std::reverse(br.c[b], br.c[b] + 6);
      std::reverse(br.s[b], br.s[b] + 6);
    }
  }
  angles_of(br.c[0], br.s[0], br.x[0], 6 * br.count);

  // Check every branch on the exact model; polish those the closed form left off (an ideal
  // geometry within the detection tolerance, or rounding near a singularity); keep the true
  // solutions, drop repeats.
  double pos[kMaxBranches], ori[kMaxBranches];
  detail::branch_residuals({s_.h, s_.p, s_.M}, br.c, br.s, br.count, T, pos, ori);
  detail::PolishedBranch kept[2 * kMaxBranches];
  int n_kept = 0;
  double best_miss = std::numeric_limits<double>::infinity();  // the closest attempt: m, rad
  double best_miss_orientation = std::numeric_limits<double>::infinity();
  // Keeps x (polished, residuals pos and ori) unless it misses the target or repeats a kept one.
  auto keep = [&](double* x, double p, double o, bool singular) {
    if (p < best_miss) best_miss = p, best_miss_orientation = o;
    if (!(p <= kAcceptResidual && o <= kAcceptResidual)) return;
    for (double& v : std::span(x, 6)) v = wrap(v);
    int slot = n_kept;
    for (int k = 0; k < n_kept; ++k) {
      // One solution, when closer than its residuals determine it (a polish that stopped near
      // one): the one with the smaller residual stays. Distinct as soon as one joint differs by
      // that much (both in (-pi, pi]: the gap around the circle).
      const double worse = std::max(p + o, kept[k].position_error + kept[k].orientation_error);
      const double same = kSame + kSameResidualFactor * worse;
      bool distinct = false;
      for (int i = 0; i < 6 && !distinct; ++i) {
        const double gap = std::abs(kept[k].x[i] - x[i]);
        distinct = std::min(gap, kTwoPi - gap) >= same;
      }
      if (distinct) continue;
      if (p + o >= kept[k].position_error + kept[k].orientation_error) return;
      slot = k;
      break;
    }
    if (slot == n_kept) ++n_kept;
    detail::PolishedBranch& k = kept[slot];
    std::copy(x, x + 6, k.x);
    k.position_error = p;
    k.orientation_error = o;
    k.singular = singular;
  };
  for (int b = 0; b < br.count; ++b) {
    double* x = br.x[b];
    if (pos[b] * pos[b] + ori[b] * ori[b] <= 1e-26) {
      keep(x, pos[b], ori[b], br.singular[b]);
      continue;
    }
    double start[6], mirror[6];
    std::copy(x, x + 6, start);
    polish(s_, x, T, pos[b], ori[b]);
    // Near a fold of the exact chain (an elbow almost stretched, on a geometry the closed form
    // took as ideal within the tolerance) two solutions lie on either side of the ideal root,
    // and Newton found one: the other lies as far on the other side (none when Newton found
    // none: a target the exact chain misses).
    double moved = 0.0;
    for (int i = 0; i < 6; ++i) {
      mirror[i] = 2.0 * start[i] - x[i];
      moved = std::max(moved, std::abs(x[i] - start[i]));
    }
    const bool found = pos[b] <= kAcceptResidual && ori[b] <= kAcceptResidual;
    keep(x, pos[b], ori[b], br.singular[b]);
    if (found && moved > kFoldMove) {
      double p = 0.0, o = 0.0;
      polish(s_, mirror, T, p, o);
      keep(mirror, p, o, br.singular[b]);
    }
  }

  if (n_kept == 0) {
    result.solutions.clear();
    result.status = IkStatus::unreachable;
    if (std::isfinite(br.position_gap)) {
      result.distance_outside = br.position_gap;
      result.message = fmt::format(
          "the target lies outside the workspace: the wrist position misses by {:.6g} m",
          br.position_gap);
    } else if (std::isfinite(br.orientation_gap)) {
      result.message =
          fmt::format("the arm reaches the position but not the orientation (off by {:.3g})",
                      br.orientation_gap);
    } else if (std::isfinite(best_miss) && best_miss > 0.0) {
      result.distance_outside = best_miss;
      result.message = fmt::format(
          "no closed-form branch reaches the target: the closest misses its position by {:.3g} m",
          best_miss);
    } else if (std::isfinite(best_miss)) {
      result.message = fmt::format(
          "no closed-form branch reaches the target: the closest reaches its position but "
          "misses its orientation by {:.3g} rad",
          best_miss_orientation);
    } else {
      result.message =
          "no closed-form branch for this target: its position or orientation is "
          "out of reach";
    }
    return;
  }

  // Every +-2 pi copy within the limits (a joint with none keeps its closest copy, invalid),
  // valid first, then nearest the reference; or the first of them only.
  const detail::ChainJoints joints{s_.lower, s_.upper, s_.q_index};
  const Eigen::VectorXd& base = seed != nullptr ? *seed : default_q_;
  const std::span<const detail::PolishedBranch> branches(kept, static_cast<std::size_t>(n_kept));
  if (answer == Answer::all) {
    detail::write_all_solutions(branches, joints, ref, base, result.solutions);
  } else {
    detail::write_nearest_solution(branches, joints, ref, base, result.solutions);
  }
  const IkSolution& best = result.solutions.front();
  auto limit_name = [&](int q_index) -> const std::string& {
    for (int i = 0; i < 5; ++i) {
      if (s_.q_index[i] == q_index) return names_[i];
    }
    return names_[5];
  };
  if (!best.valid) {
    result.status = IkStatus::outside_limits;
    result.message = fmt::format(
        "reachable only outside the joint limits: the closest solution has joint '{}' {:.6g} rad "
        "outside its limits",
        limit_name(best.limit_joint), best.limit_excess);
  } else if (best.singular) {
    result.status = IkStatus::singular;
    singular_message(br.shoulder_free, result.message);
  } else {
    result.status = IkStatus::solved;
  }
}

}  // namespace armkin
