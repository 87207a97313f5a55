#include "parallel_lanes.hpp"

#include "lane_vec3.hpp"

namespace armkin::detail {

using namespace lane;

// The steps of solve_parallel_combination (families.cpp) below joints 1 and 5, the same formulas.
ARMKIN_CLONES void solve_parallel_lanes(const ParallelProblem& problem, const ParallelLanes& in,
                                        ParallelLaneRoots& out) {
  const AnalyticStructure& s = *problem.chain;
  const Eigen::Vector3d& h2 = s.h[1];
  const Eigen::Matrix3d& GR = problem.G.linear();
  const Eigen::Vector3d& Gt = problem.G.translation();
  const Lane4 c1 = load4(in.c1), s1 = load4(in.s1), c5 = load4(in.c5), s5 = load4(in.s5);
  const V3 H2 = splat(h2);
  // g2 = GR^T R1 h2; pv = R5^T h2 (axis 6 along it: singular).
  const V3 g2 = times(GR.transpose(), rotate(s.h[0], c1, s1, H2));
  const V3 pv = rotate_back(s.h[4], c5, s5, H2);
  const V3 h6_pv = cross(s.h[5], pv);
  auto regular = dot(h6_pv, h6_pv) >= problem.singular * problem.singular;
  // q6 = -(subproblem 1 about h6 from pv to g2).
  Lane4 c6, s6;
  regular &= subproblem1_angle(s.h[5], pv, g2, c6, s6);
  s6 = -s6;
  // theta = q2 + sign3 q3 + sign4 q4 takes u2 to R1^T GR R6^T R5^T u2.
  const V3 R234_u2 = rotate_back(
      s.h[0], c1, s1,
      times(GR, rotate_back(s.h[5], c6, s6, rotate_back(s.h[4], c5, s5, splat(problem.u2)))));
  Lane4 ct, st;
  regular &= subproblem1_angle(h2, splat(problem.u2), R234_u2, ct, st);
  // e2 e3 p4 from the target: G e6^-1 e5^-1 p4, then e1^-1.
  const V3 b5 = rotate_back(s.h[4], c5, s5, splat(Eigen::Vector3d(s.p[3] - s.p[4]))) + s.p[4];
  const V3 b6 = rotate_back(s.h[5], c6, s6, b5 - s.p[5]) + s.p[5];
  const V3 Y = rotate_back(s.h[0], c1, s1, times(GR, b6) + Eigen::Vector3d(Gt - s.p[0])) + s.p[0];
  // q3: subproblem 3 as subproblem 4 (detail::subproblem3/4); all but d is constant.
  const Eigen::Vector3d P = s.p[3] - s.p[2], Q = s.p[1] - s.p[2];
  const Eigen::Vector3d& k = s.h[2];
  const Eigen::Vector3d kxp = k.cross(P);
  const double A = -Q.dot(k.cross(kxp)), B = Q.dot(kxp), C = Q.dot(k) * k.dot(P);
  const double r = std::sqrt(A * A + B * B);
  const bool turns = r > 1e-9;  // else |R3 P - Q| does not depend on q3: left to the caller
  const V3 Yp1 = Y - s.p[1];
  const Lane4 d = 0.5 * (P.squaredNorm() + Q.squaredNorm() - dot(Yp1, Yp1));
  const Lane4 cosa = (d - C) * (turns ? 1.0 / r : 0.0);
  regular &= (cosa < 1.0) & (cosa > -1.0);
  const Lane4 sin2 = (1.0 - cosa) * (1.0 + cosa);
  const Lane4 sina = sqrt4(sin2 > 0.0 ? sin2 : splat(0.0));
  const double c_phi = turns ? A / r : 1.0, s_phi = turns ? B / r : 0.0;
  for (int root = 0; root < 2; ++root) {
    const Lane4 sa = root == 0 ? sina : -sina;
    const Lane4 c3 = c_phi * cosa - s_phi * sa, s3 = s_phi * cosa + c_phi * sa;
    // q2: subproblem 1 about h2 from e3 p4 to Y.
    const V3 r3p4 = rotate(k, c3, s3, splat(P)) + s.p[2];
    Lane4 c2, s2;
    regular &= subproblem1_angle(h2, r3p4 - s.p[1], Yp1, c2, s2);
    // q4 = sign4 (theta - q2 - sign3 q3).
    const Lane4 s3_signed = problem.sign3 * s3;
    const Lane4 c_d = ct * c2 + st * s2, s_d = st * c2 - ct * s2;
    const Lane4 c4 = c_d * c3 + s_d * s3_signed;
    const Lane4 s4 = problem.sign4 * (s_d * c3 - c_d * s3_signed);
    const Lane4 cs[6][2] = {{c1, s1}, {c2, s2}, {c3, s3}, {c4, s4}, {c5, s5}, {c6, s6}};
    for (int l = 0; l < 4; ++l) {
      for (int j = 0; j < 6; ++j) {
        out.c[l][root][j] = cs[j][0][l];
        out.s[l][root][j] = cs[j][1][l];
      }
    }
  }
  for (int l = 0; l < 4; ++l) out.regular[l] = turns && regular[l] != 0;
}

}  // namespace armkin::detail
