#include "wrist_lanes.hpp"

#include <Eigen/Geometry>

#include "lane_vec3.hpp"

namespace armkin::detail {

using namespace lane;

ARMKIN_CLONES void solve_wrist_lanes(const WristAxes& axes, const WristLanes& in, double singular,
                                     double exact, WristLaneRoots& out) {
  const Eigen::Vector3d& h4 = axes.h4;
  const Eigen::Vector3d& h5 = axes.h5;
  const Eigen::Vector3d& h6 = axes.h6;
  const Eigen::Vector3d& w6 = axes.w6;
  const V3 u{load4(in.u[0]), load4(in.u[1]), load4(in.u[2])};
  const V3 v{load4(in.v[0]), load4(in.v[1]), load4(in.v[2])};
  // Subproblem 2 for R(h4, -q4) u = R(h5, q5) h6 =: x, as detail::subproblem2 does it.
  const double k12 = h4.dot(h5);
  const Eigen::Vector3d n = h4.cross(h5);
  const double n2 = n.squaredNorm();
  const double beta = h5.dot(h6);
  const double across = 1.0 / (1.0 - k12 * k12);
  const Lane4v alpha = dot(h4, u);
  const Lane4v a = (alpha - k12 * beta) * across;
  const Lane4v b = (beta - k12 * alpha) * across;
  const Lane4v u2 = dot(u, u);
  const Lane4v r2 = 0.5 * (u2 + h6.squaredNorm());
  const Lane4v c2 = (r2 - a * a - b * b - 2.0 * k12 * (a * b)) * (1.0 / n2);
  const Lane4v scale = sqrt4(r2 > 1e-300 ? r2 : splat(1e-300));
  const Lane4v gap = sqrt4(u2) - h6.norm();
  const Lane4v c = sqrt4(c2 > 0.0 ? c2 : splat(0.0));
  const V3 h4u = cross(h4, u);
  const Lane4v off_axis = dot(h4u, h4u);
  const auto regular = (off_axis >= singular * singular) & (c2 >= 0.0) & (gap <= exact * scale) &
                       (-gap <= exact * scale) & (c > 1e-12 * scale);
  for (int root = 0; root < 2; ++root) {
    const Lane4v cc = root == 0 ? c : -c;
    const V3 x{a * h4.x() + b * h5.x() + cc * n.x(), a * h4.y() + b * h5.y() + cc * n.y(),
               a * h4.z() + b * h5.z() + cc * n.z()};
    // q4 = -(the angle about h4 from u to x); q5 = the angle about h5 from h6 to x.
    Lane4v c4, s4, c5, s5, c6, s6;
    unit_angle(dot(h4, cross(u, x)), dot(u, x) - alpha * dot(h4, x), c4, s4);
    s4 = -s4;
    const V3 h6x = cross(h6, x);  // h6 x x = -(x x h6)
    unit_angle(dot(h5, h6x), dot(h6, x) - beta * dot(h5, x), c5, s5);
    // q6: the angle about h6 from w6 to R5^T R4^T v.
    const V3 v6 = rotate_back(h5, c5, s5, rotate_back(h4, c4, s4, v));
    const Eigen::Vector3d h6w6 = h6.cross(w6);  // h6 . (w6 x v6) = (h6 x w6) . v6
    unit_angle(dot(h6w6, v6), dot(w6, v6), c6, s6);
    for (int l = 0; l < 4; ++l) {
      out.c[l][root][0] = c4[l], out.s[l][root][0] = s4[l];
      out.c[l][root][1] = c5[l], out.s[l][root][1] = s5[l];
      out.c[l][root][2] = c6[l], out.s[l][root][2] = s6[l];
    }
  }
  for (int l = 0; l < 4; ++l) out.regular[l] = regular[l] != 0;
}

}  // namespace armkin::detail
