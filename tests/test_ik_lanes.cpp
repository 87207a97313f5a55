// The closed forms' vector-lane kernels (src/ik/analytic/wrist_lanes.cpp, parallel_lanes.cpp)
// on their own: each lane of a regular target gives both roots, one of them the configuration
// that made the target, every root reproducing it; a singular lane is left to the scalar path.
// The full solver's results, lanes and all, are proved in test_ik_analytic.cpp.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "armkin/ik/analytic.hpp"
#include "armkin/io/urdf.hpp"
#include "ik/analytic/parallel_lanes.hpp"
#include "ik/analytic/subproblems.hpp"
#include "ik/analytic/wrist_lanes.hpp"
#include "robot_catalog.hpp"

namespace armkin {
namespace {

using testing::robot_file;

Eigen::Matrix3d rot(const Eigen::Vector3d& k, double c, double s) {
  return Eigen::AngleAxisd(std::atan2(s, c), k).toRotationMatrix();
}

/// Largest |cos - cos q|, |sin - sin q| of the root's joints against q.
double distance(const double* c, const double* s, const double* q, int n) {
  double d = 0.0;
  for (int j = 0; j < n; ++j) {
    d = std::max({d, std::abs(c[j] - std::cos(q[j])), std::abs(s[j] - std::sin(q[j]))});
  }
  return d;
}

AnalyticStructure structure_of(const char* file) {
  const Model m = load_urdf_file(robot_file(file), {.base = "", .tip = "tool0"});
  const AnalyticDetection d = detect_analytic(m, m.tool_frame());
  EXPECT_TRUE(d.structure.has_value()) << file << ": " << d.reason;
  return *d.structure;
}

TEST(IkLanes, WristLanesGiveBothRootsOfEachRegularLane) {
  const AnalyticStructure s = structure_of("kuka_kr210.urdf");
  const Eigen::Vector3d w6 = s.h[5].unitOrthogonal();
  const detail::WristAxes axes{s.h[3], s.h[4], s.h[5], w6};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  for (int trial = 0; trial < 200; ++trial) {
    double q[4][3];
    detail::WristLanes in;
    for (int l = 0; l < 4; ++l) {
      for (double& v : q[l]) v = angle(rng);
      if (trial % 10 == 0 && l == 2) q[l][1] = 0.0;  // q5 = 0: axes 4 and 6 aligned
      Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
      for (int j = 0; j < 3; ++j) R = R * Eigen::AngleAxisd(q[l][j], s.h[3 + j]);
      const Eigen::Vector3d u = R * s.h[5], v = R * w6;
      for (int r = 0; r < 3; ++r) in.u[r][l] = u[r], in.v[r][l] = v[r];
    }
    detail::WristLaneRoots out;
    detail::solve_wrist_lanes(axes, in, 1e-9, detail::kSubproblem2Exact, out);
    for (int l = 0; l < 4; ++l) {
      const bool singular = trial % 10 == 0 && l == 2;
      ASSERT_EQ(out.regular[l], !singular) << trial << " lane " << l;
      if (singular) continue;
      double best = 1.0;
      for (int root = 0; root < 2; ++root) {
        const double* c = out.c[l][root];
        const double* sn = out.s[l][root];
        const Eigen::Matrix3d R =
            rot(s.h[3], c[0], sn[0]) * rot(s.h[4], c[1], sn[1]) * rot(s.h[5], c[2], sn[2]);
        EXPECT_LT((R * s.h[5] - Eigen::Vector3d(in.u[0][l], in.u[1][l], in.u[2][l])).norm(), 1e-12);
        EXPECT_LT((R * w6 - Eigen::Vector3d(in.v[0][l], in.v[1][l], in.v[2][l])).norm(), 1e-12);
        best = std::min(best, distance(c, sn, q[l], 3));
      }
      EXPECT_LT(best, 1e-9) << trial << " lane " << l << ": the generating q is not a root";
    }
  }
}

TEST(IkLanes, ParallelLanesGiveBothElbowRootsOfEachRegularLane) {
  for (const char* file : {"ur5.urdf", "ur10.urdf", "ur5e.urdf"}) {
    const AnalyticStructure s = structure_of(file);
    ASSERT_EQ(s.family, AnalyticFamily::three_parallel);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> angle(-3.0, 3.0);
    for (int trial = 0; trial < 200; ++trial) {
      // Four configurations reaching four different targets cannot share one G: each lane gets
      // its own problem here, solved in lane 0 of four copies (the other lanes repeat it).
      double q[6];
      for (double& v : q) v = angle(rng);
      const bool singular = trial % 10 == 0;
      if (singular) q[4] = 0.0;  // axis 6 parallel to axis 2: q6 is free
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      for (int i = 0; i < 6; ++i) {
        Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
        e.linear() = Eigen::AngleAxisd(q[i], s.h[i]).toRotationMatrix();
        e.translation() = s.p[i] - e.linear() * s.p[i];
        T = T * e;
      }
      detail::ParallelProblem problem;
      problem.k = detail::parallel_constants(s, 1e-7);
      problem.G = T;  // T M M^-1
      detail::ParallelLanes in;
      for (int l = 0; l < 4; ++l) {
        in.c1[l] = std::cos(q[0]), in.s1[l] = std::sin(q[0]);
        in.c5[l] = std::cos(q[4]), in.s5[l] = std::sin(q[4]);
      }
      detail::ParallelLaneRoots out;
      detail::solve_parallel_lanes(problem, in, out);
      ASSERT_EQ(out.regular[0], !singular) << file << " " << trial;
      if (singular) continue;
      double best = 1.0;
      for (int root = 0; root < 2; ++root) {
        const double* c = out.c[0][root];
        const double* sn = out.s[0][root];
        Eigen::Isometry3d F = Eigen::Isometry3d::Identity();
        for (int i = 0; i < 6; ++i) {
          Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
          e.linear() = rot(s.h[i], c[i], sn[i]);
          e.translation() = s.p[i] - e.linear() * s.p[i];
          F = F * e;
        }
        EXPECT_LT((F.matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-11) << file << " " << trial;
        best = std::min(best, distance(c, sn, q, 6));
      }
      EXPECT_LT(best, 1e-9) << file << " " << trial << ": the generating q is not a root";
    }
  }
}

}  // namespace
}  // namespace armkin
