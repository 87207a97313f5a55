// Spherical wrist with intersecting shoulder: axes 1 and 2 meet in the shoulder point S, axes 4,
// 5, 6 in the wrist centre C. Joints 1 and 2 turn about S, so only joint 3 changes |C - S|:
//   |e3 C - S| = |W - S|                      subproblem 3 -> q3 (up to 2)
//   R1 R2 (e3 C - S) = W - S                  subproblem 2 -> (q1, q2) (up to 2 each)
// where W is the target's wrist centre. The wrist is then the spherical family's (families.cpp).
#include <Eigen/Geometry>

#include "intersecting.hpp"
#include "subproblems.hpp"

namespace armkin::detail {

namespace {

/// Below this distance (m) from an axis a point is on it: the joint turning about it is free.
constexpr double kOnAxis = 1e-9;

}  // namespace

void solve_intersecting_arm(const AnalyticStructure& s, const Eigen::Vector3d& W_root,
                            const Reference& ref, ArmBranches& out) {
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
    a3.c[0] = ref.c(2);
    a3.s[0] = ref.s(2);
  }
  const bool on_axis1 = w.cross(h1).norm() <= kOnAxis;
  for (int i3 = 0; i3 < a3.count; ++i3) {
    const double c3 = a3.c[i3], s3 = a3.s[i3];
    const Eigen::Vector3d r = s.p[2] + rotate(h3, c3, s3, s.centre - s.p[2]) - s.shoulder;
    auto add = [&](double c1, double s1, double c2, double s2, bool free = false) {
      if (out.count == 4) return;
      const int n = out.count++;
      out.c[n][0] = c1, out.s[n][0] = s1;
      out.c[n][1] = c2, out.s[n][1] = s2;
      out.c[n][2] = c3, out.s[n][2] = s3;
      out.free[n] = free;
      out.shoulder_free = out.shoulder_free || free;
    };
    if (on_axis1) {
      // W on axis 1: q1 takes the seed's value, q2 brings e3 C onto R1^T w.
      const Eigen::Vector3d target = rotate(h1, ref.c(0), -ref.s(0), w);
      const Angles a2 = subproblem1(h2, r, target);
      if (!usable(a2, out.gap)) continue;
      if (a2.count) {
        add(ref.c(0), ref.s(0), a2.c[0], a2.s[0], true);
      } else {
        add(ref.c(0), ref.s(0), ref.c(1), ref.s(1), true);
      }
      continue;
    }
    if (r.cross(h2).norm() <= kOnAxis) {
      // e3 C on axis 2 (for this q3 only): q2 takes the seed's value, q1 turns e3 C onto w.
      const Eigen::Vector3d r2 = rotate(h2, ref.c(1), ref.s(1), r);
      const Angles a1 = subproblem1(h1, r2, w);
      if (!usable(a1, out.gap)) continue;
      if (a1.count) {
        add(a1.c[0], a1.s[0], ref.c(1), ref.s(1), true);
      } else {
        add(ref.c(0), ref.s(0), ref.c(1), ref.s(1), true);
      }
      continue;
    }
    // R(h1, -q1) w = R(h2, q2) r.
    const AnglePairs a12 = subproblem2(h1, h2, w, r);
    if (!usable(a12, out.gap)) continue;
    for (int i = 0; i < a12.count; ++i) {
      add(a12.first.c[i], -a12.first.s[i], a12.second.c[i], a12.second.s[i]);
    }
  }
}

}  // namespace armkin::detail
