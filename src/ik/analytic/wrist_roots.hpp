#pragma once
// The spherical wrist's closed form in vector lanes, written once for two kernels: lanes of up
// to four arm branches of one target (wrist_lanes.cpp) and lanes of targets (the spherical
// batch kernel). Subproblem 2 for q4 and q5, then q6, as detail::subproblem2 does it. Include only
// from the kernels' translation units: everything is inlined. Internal to armkin.
#include <Eigen/Geometry>

#include "lane_vec3.hpp"
#include "wrist_lanes.hpp"

namespace armkin::detail::lane {

/// Both roots of each lane: the cosines and sines of q4, q5, q6, and whether the lane is regular
/// (two exact, distinct roots, axes 4 and 6 not aligned: |h4 x u| >= singular; a subproblem-2
/// gap within `exact` times the problem's scale).
template <class L>
struct WristRoots {
  L c[2][3], s[2][3];  ///< [root][joint 4, 5, 6]
  MaskOf<L> regular;
};

/// q4, q5, q6 with R(h4, q4) R(h5, q5) R(h6, q6) taking h6 to u and w6 to v.
template <class L>
[[gnu::always_inline]] inline WristRoots<L> wrist_roots(const WristAxes& axes, const V3T<L>& u,
                                                        const V3T<L>& v, double singular,
                                                        double exact) {
  const Eigen::Vector3d& h4 = axes.h4;
  const Eigen::Vector3d& h5 = axes.h5;
  const Eigen::Vector3d& h6 = axes.h6;
  const Eigen::Vector3d& w6 = axes.w6;
  WristRoots<L> out;
  // Subproblem 2 for R(h4, -q4) u = R(h5, q5) h6 =: x.
  const double k12 = h4.dot(h5);
  const Eigen::Vector3d n = h4.cross(h5);
  const double n2 = n.squaredNorm();
  const double beta = h5.dot(h6);
  const double across = 1.0 / (1.0 - k12 * k12);
  const L alpha = dot(h4, u);
  const L a = (alpha - k12 * beta) * across;
  const L b = (beta - k12 * alpha) * across;
  const L u2 = dot(u, u);
  const L r2 = 0.5 * (u2 + h6.squaredNorm());
  const L c2 = (r2 - a * a - b * b - 2.0 * k12 * (a * b)) * (1.0 / n2);
  const L scale = sqrt_lanes(r2 > 1e-300 ? r2 : splat_as<L>(1e-300));
  const L gap = sqrt_lanes(u2) - h6.norm();
  const L c = sqrt_lanes(c2 > 0.0 ? c2 : splat_as<L>(0.0));
  const V3T<L> h4u = cross(h4, u);
  const L off_axis = dot(h4u, h4u);
  out.regular = (off_axis >= singular * singular) & (c2 >= 0.0) & (gap <= exact * scale) &
                (-gap <= exact * scale) & (c > 1e-12 * scale);
  const Eigen::Vector3d h6w6 = h6.cross(w6);  // h6 . (w6 x v6) = (h6 x w6) . v6
  for (int root = 0; root < 2; ++root) {
    const L cc = root == 0 ? c : -c;
    const V3T<L> x{a * h4.x() + b * h5.x() + cc * n.x(), a * h4.y() + b * h5.y() + cc * n.y(),
                   a * h4.z() + b * h5.z() + cc * n.z()};
    // q4 = -(the angle about h4 from u to x); q5 = the angle about h5 from h6 to x.
    L c4, s4, c5, s5, c6, s6;
    unit_angle(dot(h4, cross(u, x)), dot(u, x) - alpha * dot(h4, x), c4, s4);
    s4 = -s4;
    const V3T<L> h6x = cross(h6, x);  // h6 x x = -(x x h6)
    unit_angle(dot(h5, h6x), dot(h6, x) - beta * dot(h5, x), c5, s5);
    // q6: the angle about h6 from w6 to R5^T R4^T v.
    const V3T<L> v6 = rotate_back(h5, c5, s5, rotate_back(h4, c4, s4, v));
    unit_angle(dot(h6w6, v6), dot(w6, v6), c6, s6);
    out.c[root][0] = c4, out.s[root][0] = s4;
    out.c[root][1] = c5, out.s[root][1] = s5;
    out.c[root][2] = c6, out.s[root][2] = s6;
  }
  return out;
}

}  // namespace armkin::detail::lane
