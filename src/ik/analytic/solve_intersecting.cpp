// Spherical wrist with intersecting shoulder: axes 1 and 2 meet in the shoulder point S, axes 4,
// 5, 6 in the wrist centre C. Joints 1 and 2 turn about S, so only joint 3 changes |C - S|:
//   |e3 C - S| = |W - S|                      subproblem 3 -> q3 (up to 2)
//   R1 R2 (e3 C - S) = W - S                  subproblem 2 -> (q1, q2) (up to 2 each)
// where W is the target's wrist centre. The wrist is then the spherical family's (solve.cpp).
#include <Eigen/Geometry>
#include <algorithm>

#include "intersecting.hpp"
#include "subproblems.hpp"

namespace armkin::detail {

namespace {

/// Below this distance (m) from an axis a point is on it: the joint turning about it is free.
constexpr double kOnAxis = 1e-9;

}  // namespace

void solve_intersecting_arm(const AnalyticStructure& s, const Eigen::Vector3d& W_root,
                            const double* seed, ArmBranches& out) {
  out.count = 0;
  out.shoulder_free = false;
  const Eigen::Vector3d& h1 = s.h[0];
  const Eigen::Vector3d& h2 = s.h[1];
  const Eigen::Vector3d& h3 = s.h[2];
  const Eigen::Vector3d w = W_root - s.shoulder;  // the target's wrist centre from S
  Angles a3 = subproblem3(h3, s.centre - s.p[2], s.shoulder - s.p[2], w.norm());
  if (!usable(a3, out.gap)) return;
  if (a3.count == 0) {  // C on axis 3 (detection rules this out): q3 is free
    a3.count = 1;
    a3.theta[0] = seed[2];
  }
  const bool on_axis1 = w.cross(h1).norm() <= kOnAxis;
  for (int i3 = 0; i3 < a3.count; ++i3) {
    const double q3 = a3.theta[i3];
    const Eigen::Vector3d r =
        s.p[2] + Eigen::AngleAxisd(q3, h3) * (s.centre - s.p[2]) - s.shoulder;  // e3 C from S
    auto add = [&](double q1, double q2, bool free = false) {
      if (out.count == 4) return;
      out.q[out.count][0] = q1;
      out.q[out.count][1] = q2;
      out.q[out.count][2] = q3;
      out.free[out.count] = free;
      out.shoulder_free = out.shoulder_free || free;
      ++out.count;
    };
    if (on_axis1) {
      // W on axis 1: q1 takes the seed's value, q2 brings e3 C onto R1^T w.
      const Eigen::Vector3d target = Eigen::AngleAxisd(-seed[0], h1) * w;
      const Angles a2 = subproblem1(h2, r, target);
      if (!usable(a2, out.gap)) continue;
      add(seed[0], a2.count ? a2.theta[0] : seed[1], true);
      continue;
    }
    if (r.cross(h2).norm() <= kOnAxis) {
      // e3 C on axis 2 (for this q3 only): q2 takes the seed's value, q1 turns e3 C onto w.
      const Eigen::Vector3d r2 = Eigen::AngleAxisd(seed[1], h2) * r;
      const Angles a1 = subproblem1(h1, r2, w);
      if (!usable(a1, out.gap)) continue;
      add(a1.count ? a1.theta[0] : seed[0], seed[1], true);
      continue;
    }
    // R(h1, -q1) w = R(h2, q2) r.
    const AnglePairs a12 = subproblem2(h1, h2, w, r);
    if (!usable(a12, out.gap)) continue;
    for (int i = 0; i < a12.count; ++i) add(-a12.first.theta[i], a12.second.theta[i]);
  }
}

}  // namespace armkin::detail
