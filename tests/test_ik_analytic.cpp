// The closed-form 6R solvers: the subproblems, detection from axis lines (families, reasons, the
// tolerance), and the proof on every arm that has a family: IK(FK(q)) contains q, every
// solution's FK matches, closure under the wrist flip and the in-limit +-2 pi copies, nothing a
// numerical multi-start finds is missing, and the named degenerate targets.
// Counts: 2,000 configurations per arm by default (every 10th with every solution checked in
// full; ~1 s for the 11 arms); ARMKIN_LONG_TESTS=1 runs 100,000 per arm, ARMKIN_TEST_COUNT=N
// runs N (20,000: ~10 s).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "armkin/data.hpp"
#include "armkin/error.hpp"
#include "armkin/ik/analytic.hpp"
#include "armkin/ik/numeric.hpp"
#include "armkin/ik/solver.hpp"
#include "armkin/io/dh.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/pose.hpp"
#include "armkin/robots/dh_arms.hpp"
#include "armkin/robots/registry.hpp"
#include "ik/analytic/subproblems.hpp"
#include "robot_catalog.hpp"

namespace armkin {
namespace {

using testing::robot_file;
constexpr double kPi = std::numbers::pi;

// ---------------------------------------------------------------------------------------------
// Subproblems

Eigen::Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

TEST(Subproblems, EachSolvesItsEquationOrSaysHowFarItIs) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Vector3d k = random_unit(rng), k2 = random_unit(rng);
    const Eigen::Vector3d p = 2.0 * random_unit(rng);
    const double t = angle(rng), t2 = angle(rng);
    const Eigen::Vector3d q = Eigen::AngleAxisd(t, k) * p;
    // 1: R(k, t) p = q.
    const detail::Angles a1 = detail::subproblem1(k, p, q);
    ASSERT_EQ(a1.count, 1);
    EXPECT_TRUE(a1.exact);
    EXPECT_LT((Eigen::AngleAxisd(a1.angle(0), k) * p - q).norm(), 1e-12);
    // 4: h^T R(k, t) p = d, both roots.
    const Eigen::Vector3d h = random_unit(rng);
    const double d = h.dot(q);
    const detail::Angles a4 = detail::subproblem4(h, k, p, d);
    ASSERT_GE(a4.count, 1);
    for (int i = 0; i < a4.count; ++i) {
      EXPECT_NEAR(h.dot(Eigen::AngleAxisd(a4.angle(i), k) * p), d, 1e-11);
    }
    // 3: |R(k, t) p - c| = delta.
    const Eigen::Vector3d c = random_unit(rng);
    const detail::Angles a3 = detail::subproblem3(k, p, c, (q - c).norm());
    ASSERT_GE(a3.count, 1);
    for (int i = 0; i < a3.count; ++i) {
      EXPECT_NEAR((Eigen::AngleAxisd(a3.angle(i), k) * p - c).norm(), (q - c).norm(), 1e-10);
    }
    // 2: R(k, t) p = R(k2, t2) r.
    const Eigen::Vector3d r = Eigen::AngleAxisd(-t2, k2) * q;
    const detail::AnglePairs a2 = detail::subproblem2(k, k2, p, r);
    ASSERT_GE(a2.count, 1);
    EXPECT_TRUE(a2.exact);
    for (int i = 0; i < a2.count; ++i) {
      EXPECT_LT((Eigen::AngleAxisd(a2.first.angle(i), k) * p -
                 Eigen::AngleAxisd(a2.second.angle(i), k2) * r)
                    .norm(),
                1e-10);
    }
  }
  // Out of reach: no exact answer, the gap says by how much.
  const detail::Angles far = detail::subproblem3(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(),
                                                 Eigen::Vector3d::Zero(), 1.5);
  EXPECT_FALSE(far.exact);
  EXPECT_NEAR(far.gap, 0.5, 1e-12);
  const detail::Angles axis = detail::subproblem1(
      Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ());
  EXPECT_EQ(axis.count, 0);  // on the axis: every angle
}

// ---------------------------------------------------------------------------------------------
// The arms

struct Arm {
  std::string name;
  Model model;
  int tip = 0;
};

std::vector<Arm> six_axis_arms() {
  std::vector<Arm> arms;
  auto urdf = [&](const std::string& file, const std::string& tip) {
    Model m = load_urdf_file(robot_file(file), {.base = "", .tip = tip});
    const int t = m.tool_frame();
    arms.push_back({file, std::move(m), t});
  };
  urdf("ur5.urdf", "tool0");
  urdf("ur10.urdf", "tool0");
  urdf("ur5e.urdf", "tool0");
  urdf("kuka_kr210.urdf", "tool0");
  urdf("abb_irb2400.urdf", "tool0");
  urdf("abb_irb6640.urdf", "tool0");
  urdf("fanuc_lrmate200ic.urdf", "tool0");
  urdf("puma560.urdf", "link7");
  for (const char* name : {"puma560", "ur5", "ur5e"}) {
    Model m = make_builtin_robot(name);
    const int t = m.tool_frame();
    arms.push_back({std::string("builtin ") + name, std::move(m), t});
  }
  return arms;
}

AnalyticFamily expected_family(const std::string& name) {
  return name.rfind("ur", 0) == 0 || name.rfind("builtin ur", 0) == 0
             ? AnalyticFamily::three_parallel
             : AnalyticFamily::spherical_wrist;
}

TEST(AnalyticDetection, NamesTheFamilyOfEverySixAxisArm) {
  for (const Arm& arm : six_axis_arms()) {
    const AnalyticDetection d = detect_analytic(arm.model, arm.tip);
    ASSERT_TRUE(d.structure.has_value()) << arm.name << ": " << d.reason;
    EXPECT_EQ(d.structure->family, expected_family(arm.name)) << arm.name;
    const IkSolver solver(arm.model, arm.tip);
    EXPECT_EQ(solver.method(), IkMethod::analytic) << arm.name;
  }
}

TEST(AnalyticDetection, GivesAReasonForArmsWithoutAFamily) {
  // Kinova's Jaco2 six-axis arm with its spherical wrist is analytic; a UR5 with one axis tilted
  // 2e-6 rad off parallel is not: the reason names each family's failed test and by how much.
  const Model jaco = load_urdf_file(robot_file("jaco2_j2s6s200.urdf"),
                                    {.base = "", .tip = "j2s6s200_end_effector"});
  const AnalyticDetection j = detect_analytic(jaco, jaco.tool_frame());
  ASSERT_TRUE(j.structure.has_value()) << j.reason;
  EXPECT_EQ(j.structure->family, AnalyticFamily::spherical_wrist);
  DhTable table = ur5_dh_table();
  table.rows[1].alpha += 2.0 * kAnalyticAxisTolerance;  // axes 2 and 3
  const Model tilted = make_dh_model(table);
  const AnalyticDetection d = detect_analytic(tilted, tilted.tool_frame());
  EXPECT_FALSE(d.structure.has_value());
  EXPECT_NE(d.reason.find("spherical wrist: axes 4, 5, 6 miss a common point by"),
            std::string::npos)
      << d.reason;
  EXPECT_NE(d.reason.find("three parallel axes: axes 2 and 3 are not parallel (sine of their "
                          "angle 2e-06"),
            std::string::npos)
      << d.reason;
  const Model panda =
      load_urdf_file(robot_file("panda.urdf"), {.base = "", .tip = "panda_hand_tcp"});
  EXPECT_NE(detect_analytic(panda, panda.tool_frame()).reason.find("not a six-joint chain"),
            std::string::npos);
  const Model stanford = make_builtin_robot("stanford_arm");
  EXPECT_NE(detect_analytic(stanford, stanford.tool_frame()).reason.find("prismatic"),
            std::string::npos);
  IkSolverOptions forced;
  forced.choice = IkSolverChoice::analytic;
  EXPECT_THROW(IkSolver(tilted, tilted.tool_frame(), forced), Error);
}

/// The UR5 with axis 4 tilted by `tilt` rad off parallel to axes 2 and 3.
Model tilted_ur5(double tilt) {
  DhTable table = ur5_dh_table();
  table.rows[2].alpha += tilt;
  return make_dh_model(table);
}

TEST(AnalyticDetection, InsideTheToleranceIsPolishedOutsideItIsNumerical) {
  const Model inside = tilted_ur5(0.1 * kAnalyticAxisTolerance);
  IkSolver solver(inside, inside.tool_frame());
  ASSERT_EQ(solver.method(), IkMethod::analytic) << solver.analytic_reason();
  Data data(inside);
  std::mt19937_64 rng(3);
  for (int i = 0; i < 200; ++i) {
    const Eigen::VectorXd q = testing::random_configuration(inside, rng);
    forward_kinematics(inside, data, q);
    const Eigen::Isometry3d T = data.T_root_frame.back();
    const IkResult r = solver.solve(IkTarget::pose(T));
    ASSERT_TRUE(r.ok()) << r.message;
    for (const IkSolution& s : r.solutions) {
      forward_kinematics(inside, data, s.q);
      EXPECT_LT((data.T_root_frame.back().translation() - T.translation()).norm(), 1e-12);
      EXPECT_LT(rotation_distance(data.T_root_frame.back().linear(), T.linear()), 1e-12);
    }
  }
  const Model outside = tilted_ur5(2.0 * kAnalyticAxisTolerance);
  const IkSolver numeric(outside, outside.tool_frame());
  EXPECT_EQ(numeric.method(), IkMethod::numeric);
  EXPECT_NE(numeric.analytic_reason().find("axes 2 and 4 are not parallel"), std::string::npos)
      << numeric.analytic_reason();
}

TEST(AnalyticDetection, MeasuresTheGapToTheIdealGeometry) {
  // Axis 4 of the UR5 tilted by t rad: sine t times the chain's length (about 1.2 m).
  for (double tilt : {1e-9, 1e-7}) {
    const Model m = tilted_ur5(tilt);
    const AnalyticDetection d = detect_analytic(m, m.tool_frame());
    ASSERT_TRUE(d.structure) << d.reason;
    EXPECT_GT(d.structure->ideal_gap_m, 0.5 * tilt);
    EXPECT_LT(d.structure->ideal_gap_m, 3.0 * tilt);
  }
  // The URDFs of the arms the batch lanes serve are ideal to rounding.
  for (const char* file : {"ur5.urdf", "kuka_kr210.urdf", "abb_irb2400.urdf"}) {
    const Model m = load_urdf_file(testing::robot_file(file), {.base = "", .tip = "tool0"});
    EXPECT_LT(detect_analytic(m, m.tool_frame()).structure->ideal_gap_m, 1e-15) << file;
  }
  EXPECT_EQ(AnalyticStructure{}.ideal_gap_m, std::numeric_limits<double>::infinity());
}

// ---------------------------------------------------------------------------------------------
// The proof

/// True when some solution equals q within `tolerance` (joints without limits modulo 2 pi: the
/// solver gives their copy nearest the seed; every other joint exactly).
bool contains(const IkResult& r, const Eigen::VectorXd& q, double tolerance,
              const Model* model = nullptr) {
  for (const IkSolution& s : r.solutions) {
    double d = 0.0;
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      const bool unbounded = model != nullptr && !std::isfinite(model->upper_limits()[i]);
      d = std::max(d,
                   std::abs(unbounded ? std::remainder(s.q[i] - q[i], 2.0 * kPi) : s.q[i] - q[i]));
    }
    if (d < tolerance) return true;
  }
  return false;
}

bool within_limits(const Model& m, const Eigen::VectorXd& q) {
  return ((q - m.lower_limits()).array() >= 0.0).all() &&
         ((m.upper_limits() - q).array() >= 0.0).all();
}

TEST(AnalyticIkProof, RoundTripClosureAndFkOnEveryArm) {
  const int count = testing::proof_count(2000);
  for (const Arm& arm : six_axis_arms()) {
    IkSolver solver(arm.model, arm.tip);
    ASSERT_EQ(solver.method(), IkMethod::analytic) << arm.name;
    Data data(arm.model);
    Eigen::VectorXd mid(arm.model.dof());
    for (int i = 0; i < arm.model.dof(); ++i) {
      const double lo = arm.model.lower_limits()[i], hi = arm.model.upper_limits()[i];
      mid[i] = std::isfinite(lo) && std::isfinite(hi) ? 0.5 * (lo + hi) : 0.0;
    }
    std::mt19937_64 rng(testing::test_seed());
    for (int n = 0; n < count; ++n) {
      const Eigen::VectorXd q = testing::random_configuration(arm.model, rng);
      forward_kinematics(arm.model, data, q);
      const Eigen::Isometry3d T = data.T_root_frame[static_cast<size_t>(arm.tip)];
      const IkResult r = solver.solve(IkTarget::pose(T));
      ASSERT_TRUE(r.ok()) << arm.name << " " << n << ": " << r.message;
      ASSERT_TRUE(contains(r, q, 1e-7, &arm.model)) << arm.name << " configuration " << n;
      // Every 10th target: every solution checked in full; the others: the preferred one.
      const std::size_t checked = n % 10 == 0 ? r.solutions.size() : 1;
      for (std::size_t i = 0; i < checked; ++i) {
        const IkSolution& s = r.solutions[i];
        ASSERT_TRUE(s.q.allFinite());
        EXPECT_EQ(s.valid, within_limits(arm.model, s.q)) << arm.name;
        forward_kinematics(arm.model, data, s.q);
        const Eigen::Isometry3d& Ts = data.T_root_frame[static_cast<size_t>(arm.tip)];
        ASSERT_LT((Ts.translation() - T.translation()).norm(), 1e-10) << arm.name << " " << n;
        ASSERT_LT(rotation_distance(Ts.linear(), T.linear()), 1e-10) << arm.name << " " << n;
        for (std::size_t j = 0; n % 100 == 0 && j < i; ++j) {  // no duplicates
          ASSERT_GT((r.solutions[j].q - s.q).cwiseAbs().maxCoeff(), 1e-9) << arm.name;
        }
        if (!s.valid || i >= 8) continue;
        // Closure: every in-limit +-2 pi copy and the wrist flip (when it reaches the target).
        for (int j = 0; j < 6; ++j) {
          for (double shift : {-2.0 * kPi, 2.0 * kPi}) {
            Eigen::VectorXd c = s.q;
            c[j] += shift;
            if (within_limits(arm.model, c)) {
              ASSERT_TRUE(contains(r, c, 1e-9)) << arm.name;
            }
          }
        }
        Eigen::VectorXd flip = s.q;
        flip[3] += kPi, flip[4] = -flip[4], flip[5] += kPi;
        for (int j : {3, 5}) {
          if (flip[j] > arm.model.upper_limits()[j]) flip[j] -= 2.0 * kPi;
        }
        forward_kinematics(arm.model, data, flip);
        const Eigen::Isometry3d& Tf = data.T_root_frame[static_cast<size_t>(arm.tip)];
        if ((Tf.translation() - T.translation()).norm() < 1e-9 &&
            rotation_distance(Tf.linear(), T.linear()) < 1e-9 && within_limits(arm.model, flip)) {
          ASSERT_TRUE(contains(r, flip, 1e-7, &arm.model)) << arm.name << " wrist flip";
        }
      }
      // Sorted: valid first, then by distance to mid-limits (the default reference).
      for (std::size_t i = 1; i < r.solutions.size(); ++i) {
        const IkSolution &a = r.solutions[i - 1], &b = r.solutions[i];
        ASSERT_TRUE(a.valid || !b.valid);
        if (a.valid == b.valid) {
          ASSERT_LE((a.q - mid).squaredNorm(), (b.q - mid).squaredNorm()) << arm.name << " " << n;
        }
      }
    }
  }
}

TEST(AnalyticIkProof, ANumericalMultiStartFindsNothingTheClosedFormLacks) {
  for (const Arm& arm : six_axis_arms()) {
    IkSolver solver(arm.model, arm.tip);
    NumericIkOptions options;
    options.all_solutions = true;
    options.max_restarts = 200;  // raise (and max_iterations) for a deeper search
    options.max_iterations = 4000;
    options.max_time_s = std::numeric_limits<double>::infinity();
    NumericIk numeric(arm.model, arm.tip, options);
    Data data(arm.model);
    std::mt19937_64 rng(17);
    for (int n = 0; n < 3; ++n) {
      forward_kinematics(arm.model, data, testing::random_configuration(arm.model, rng));
      const Eigen::Isometry3d T = data.T_root_frame[static_cast<size_t>(arm.tip)];
      const IkResult closed = solver.solve(IkTarget::pose(T));
      const IkResult found = numeric.solve(IkTarget::pose(T));
      for (const IkSolution& s : found.solutions) {
        if (!s.valid) continue;
        EXPECT_TRUE(contains(closed, s.q, 1e-4, &arm.model)) << arm.name << " target " << n;
      }
    }
  }
}

/// The first arm of each family: KR210 (spherical wrist) and UR5 (three parallel).
TEST(AnalyticIkDegenerate, WristSingularTakesTheSeedAndSaysSo) {
  for (const char* file : {"kuka_kr210.urdf", "ur5.urdf"}) {
    const Model m = load_urdf_file(robot_file(file), {.base = "", .tip = "tool0"});
    IkSolver solver(m, m.tool_frame());
    Data data(m);
    Eigen::VectorXd q(6);
    q << 0.3, -0.6, 0.5, 0.4, 0.0, -0.2;  // q5 = 0: axes 4 and 6 aligned (UR: 6 parallel to 2)
    forward_kinematics(m, data, q);
    const Eigen::Isometry3d T = data.T_root_frame.back();
    Eigen::VectorXd seed = q;
    seed[3] = 0.9;
    const IkResult r = solver.solve(IkTarget::pose(T), seed);
    ASSERT_EQ(r.status, IkStatus::singular) << file << ": " << r.message;
    EXPECT_NE(r.message.find("singular"), std::string::npos);
    const IkSolution& best = r.solutions.front();
    EXPECT_TRUE(best.singular);
    const int free_joint = std::string(file) == "ur5.urdf" ? 5 : 3;
    EXPECT_NEAR(best.q[free_joint], seed[free_joint], 1e-6) << file;
    forward_kinematics(m, data, best.q);
    EXPECT_LT((data.T_root_frame.back().translation() - T.translation()).norm(), 1e-10);
    EXPECT_LT(rotation_distance(data.T_root_frame.back().linear(), T.linear()), 1e-10);
  }
}

TEST(AnalyticIkDegenerate, ElbowStretchedReachBoundaryAndShoulderSingular) {
  const Model m = load_urdf_file(robot_file("kuka_kr210.urdf"), {.base = "", .tip = "tool0"});
  IkSolver solver(m, m.tool_frame());
  const AnalyticStructure& s = solver.analytic()->structure();
  Data data(m);
  // Elbow stretched: q3 where the wrist centre is farthest from axis 2 (a double root).
  const detail::Angles far = detail::subproblem1(s.h[2], s.centre - s.p[2], s.p[2] - s.p[1]);
  ASSERT_EQ(far.count, 1);
  // The shoulder's direction from axis 1, and the signed distance of the wrist centre along it.
  const Eigen::Vector3d out_dir = s.h[0].cross(s.p[1] - s.p[0]).normalized().cross(s.h[0]);
  auto radial = [&](const Eigen::VectorXd& c) {
    forward_kinematics(m, data, c);
    const Eigen::Vector3d w = data.T_root_frame.back() * (s.M.inverse() * s.centre) - s.p[0];
    return out_dir.dot(w);
  };
  Eigen::VectorXd q(6);
  q << 0.0, 0.0, far.angle(0), 0.1, 0.5, 0.2;
  if (q[2] > m.upper_limits()[2]) q[2] -= 2.0 * kPi;
  if (q[2] < m.lower_limits()[2]) q[2] += 2.0 * kPi;
  // An upper-arm angle that puts the stretched arm in front of the shoulder: then no other
  // branch reaches 1 mm farther.
  for (double q2 = m.lower_limits()[1]; q2 < m.upper_limits()[1]; q2 += 0.05) {
    q[1] = q2;
    if (radial(q) > out_dir.dot(s.p[1] - s.p[0]) + 0.5) break;
  }
  forward_kinematics(m, data, q);
  Eigen::Isometry3d T = data.T_root_frame.back();
  const IkResult stretched = solver.solve(IkTarget::pose(T));
  ASSERT_TRUE(stretched.ok()) << stretched.message;
  EXPECT_TRUE(contains(stretched, q, 1e-6));
  for (const IkSolution& sol : stretched.solutions) {
    forward_kinematics(m, data, sol.q);
    EXPECT_LT((data.T_root_frame.back().translation() - T.translation()).norm(), 1e-10);
  }
  // Just beyond the boundary of reach: 1 mm farther along the stretched arm.
  forward_kinematics(m, data, q);
  const Eigen::Vector3d p2 =
      data.T_root_frame[static_cast<size_t>(
                            m.joints()[static_cast<size_t>(m.dof_joint(1))].child_frame)]
          .translation();
  const Eigen::Vector3d wc = T * (s.M.inverse() * s.centre);
  Eigen::Isometry3d beyond = T;
  beyond.translation() += 1e-3 * (wc - p2).normalized();
  const IkResult out = solver.solve(IkTarget::pose(beyond));
  EXPECT_EQ(out.status, IkStatus::unreachable) << out.message;
  EXPECT_TRUE(out.solutions.empty());
  EXPECT_NEAR(out.distance_outside, 1e-3, 1e-4);
}

TEST(AnalyticIkDegenerate, ShoulderSingularTakesTheSeedForJoint1) {
  // The IRB 2400 is planar (no offset along axis 2), so its wrist centre can reach axis 1.
  const Model m = load_urdf_file(robot_file("abb_irb2400.urdf"), {.base = "", .tip = "tool0"});
  IkSolver solver(m, m.tool_frame());
  const AnalyticStructure& s = solver.analytic()->structure();
  ASSERT_NEAR(s.h[1].dot(s.centre - s.p[0]), 0.0, 1e-12);
  Data data(m);
  const Eigen::Vector3d out_dir = s.h[0].cross(s.p[1] - s.p[0]).normalized().cross(s.h[0]);
  auto radial = [&](const Eigen::VectorXd& c) {
    forward_kinematics(m, data, c);
    const Eigen::Vector3d w = data.T_root_frame.back() * (s.M.inverse() * s.centre) - s.p[0];
    return out_dir.dot(w);
  };
  // The wrist centre on axis 1 (found by bisection over q2, for the first q3
  // of a grid whose q2 range crosses the axis).
  Eigen::VectorXd c = Eigen::VectorXd::Zero(6);
  double lo = m.lower_limits()[1], hi = m.upper_limits()[1];
  bool crossed = false;
  for (double q3 = -1.5; q3 <= 1.5 && !crossed; q3 += 0.25) {
    if (q3 < m.lower_limits()[2] || q3 > m.upper_limits()[2]) continue;
    c[2] = q3;
    c[1] = lo;
    const double at_lo = radial(c);
    c[1] = hi;
    crossed = at_lo * radial(c) < 0.0;
  }
  ASSERT_TRUE(crossed);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    c[1] = lo;
    const double at_lo = radial(c);
    c[1] = mid;
    (at_lo * radial(c) <= 0.0 ? hi : lo) = mid;
  }
  Eigen::VectorXd on_axis = Eigen::VectorXd::Zero(6);
  on_axis << 0.0, lo, c[2], 0.3, 0.4, 0.1;
  forward_kinematics(m, data, on_axis);
  const Eigen::Isometry3d T_axis = data.T_root_frame.back();
  Eigen::VectorXd seed = on_axis;
  seed[0] = 0.7;
  const IkResult shoulder = solver.solve(IkTarget::pose(T_axis), seed);
  ASSERT_EQ(shoulder.status, IkStatus::singular) << shoulder.message;
  EXPECT_NE(shoulder.message.find("shoulder singular"), std::string::npos);
  EXPECT_NEAR(shoulder.solutions.front().q[0], 0.7, 1e-6);
  forward_kinematics(m, data, shoulder.solutions.front().q);
  EXPECT_LT((data.T_root_frame.back().translation() - T_axis.translation()).norm(), 1e-10);
}

TEST(AnalyticIkDegenerate, ATargetRotationIsCheckedAndRoundingIsForgiven) {
  // A matrix that is no rotation is invalid_input, as for the numerical solver; one off by
  // rounding (1e-8, within the 1e-6 of the check) is solved as the nearest rotation.
  for (const char* file : {"ur5.urdf", "kuka_kr210.urdf"}) {
    const Model m = load_urdf_file(robot_file(file), {.base = "", .tip = "tool0"});
    IkSolver solver(m, m.tool_frame());
    ASSERT_EQ(solver.method(), IkMethod::analytic) << file;
    Data data(m);
    const Eigen::VectorXd q =  // within the limits, off every singularity
        m.lower_limits() + 0.37 * (m.upper_limits() - m.lower_limits());
    forward_kinematics(m, data, q);
    const Eigen::Isometry3d T = data.T_root_frame.back();
    Eigen::Isometry3d skewed = T;
    skewed.linear()(0, 1) += 1e-8;
    const IkResult near = solver.solve(IkTarget::pose(skewed));
    ASSERT_TRUE(near.ok()) << file << ": " << near.message;
    for (const IkSolution& s : near.solutions) {
      forward_kinematics(m, data, s.q);
      EXPECT_LT(rotation_distance(data.T_root_frame.back().linear(), T.linear()), 1e-7) << file;
      EXPECT_LT(s.orientation_error, 1e-12) << file;
    }
    for (const double off : {1e-4, -2.0}) {
      Eigen::Isometry3d bad = T;
      if (off > 0.0) {
        bad.linear()(0, 1) += off;
      } else {
        bad.linear() = -T.linear();  // det -1
      }
      const IkResult r = solver.solve(IkTarget::pose(bad));
      EXPECT_EQ(r.status, IkStatus::invalid_input) << file;
      EXPECT_TRUE(r.solutions.empty()) << file;
      EXPECT_NE(r.message.find("the rotation is not a rotation"), std::string::npos) << r.message;
    }
  }
}

TEST(AnalyticIkDegenerate, OutsideTheLimitsNamesTheJointAndTheExcess) {
  // A UR5 whose joint 1 may only turn in [0, 0.2] rad: a target made with q1 = 1.5 has every
  // branch outside (the other shoulder branch lies near 1.5 - pi), all solved and named.
  DhTable table = ur5_dh_table();
  table.rows[0].joint = "shoulder_pan";
  table.rows[0].lower = 0.0;
  table.rows[0].upper = 0.2;
  const Model m = make_dh_model(table);
  IkSolver solver(m, m.tool_frame());
  ASSERT_EQ(solver.method(), IkMethod::analytic) << solver.analytic_reason();
  Data data(m);
  Eigen::VectorXd q(6);
  q << 1.5, -0.8, 1.1, 0.3, 0.7, -0.4;
  forward_kinematics(m, data, q);
  const IkResult r = solver.solve(IkTarget::pose(data.T_root_frame.back()));
  ASSERT_EQ(r.status, IkStatus::outside_limits) << r.message;
  EXPECT_NE(r.message.find("joint 'shoulder_pan'"), std::string::npos) << r.message;
  ASSERT_FALSE(r.solutions.empty());
  const IkSolution& best = r.solutions.front();
  EXPECT_FALSE(best.valid);
  EXPECT_EQ(best.limit_joint, 0);
  EXPECT_NEAR(best.limit_excess, 1.3, 1e-9);  // q1 = 1.5, 1.3 above the upper limit
  EXPECT_NE(r.message.find("1.3 rad outside"), std::string::npos) << r.message;
}

TEST(AnalyticIkNearest, IsTheFirstSolutionOfTheFullSetOnEveryArm) {
  // solve_nearest finds solve()'s first solution without listing the others: the same values,
  // flags and status, with no seed (mid-limits), a seed near the configuration, a random seed,
  // and for unreachable targets.
  const int count = testing::test_count(300);
  for (const Arm& arm : six_axis_arms()) {
    const AnalyticDetection d = detect_analytic(arm.model, arm.tip);
    ASSERT_TRUE(d.structure.has_value()) << arm.name;
    const AnalyticIk ik(arm.model, *d.structure);
    Data data(arm.model);
    std::mt19937_64 rng(testing::test_seed());
    IkResult all, nearest;
    for (int n = 0; n < count; ++n) {
      const Eigen::VectorXd q = testing::random_configuration(arm.model, rng);
      forward_kinematics(arm.model, data, q);
      Eigen::Isometry3d T = data.T_root_frame[static_cast<size_t>(arm.tip)];
      if (n % 50 == 49) T.translation() *= 10.0;  // out of reach
      Eigen::VectorXd near = q;
      for (Eigen::Index i = 0; i < near.size(); ++i) near[i] += 0.1 * (n % 3 == 0 ? 1 : -1);
      const Eigen::VectorXd far = testing::random_configuration(arm.model, rng);
      const std::array<const Eigen::VectorXd*, 3> seeds = {nullptr, &near, &far};
      for (const Eigen::VectorXd* seed : seeds) {
        ik.solve(T, seed, all);
        ik.solve_nearest(T, seed, nearest);
        ASSERT_EQ(nearest.status, all.status) << arm.name << " " << n;
        ASSERT_EQ(nearest.message, all.message) << arm.name << " " << n;
        ASSERT_EQ(nearest.solutions.size(), std::min<std::size_t>(all.solutions.size(), 1));
        if (all.solutions.empty()) continue;
        const IkSolution &a = all.solutions.front(), &b = nearest.solutions.front();
        ASSERT_EQ(a.q, b.q) << arm.name << " " << n;
        EXPECT_EQ(a.valid, b.valid);
        EXPECT_EQ(a.singular, b.singular);
        EXPECT_EQ(a.limit_joint, b.limit_joint);
        EXPECT_EQ(a.limit_excess, b.limit_excess);
        EXPECT_EQ(a.position_error, b.position_error);
      }
    }
  }
}

TEST(AnalyticIkNearest, BatchesAndPathsGetThePreferredSolution) {
  // IkSolver's preferred-solution entry points (solve_preferred, the q/status batch) answer
  // solutions.front() of solve(), on a URDF arm and a built-in one: the same values, but for the
  // UR family's batch lanes, which round in another order (within 1e-12, test_ik_batch_lanes).
  for (const char* name : {"ur5.urdf", "builtin puma560"}) {
    const Model m = std::string(name).rfind("builtin", 0) == 0
                        ? make_builtin_robot("puma560")
                        : load_urdf_file(robot_file(name), {.base = "", .tip = "tool0"});
    IkSolver solver(m, m.tool_frame());
    ASSERT_EQ(solver.method(), IkMethod::analytic) << name;
    Data data(m);
    std::mt19937_64 rng(11);
    std::vector<IkTarget> targets;
    for (int n = 0; n < 64; ++n) {
      forward_kinematics(m, data, testing::random_configuration(m, rng));
      targets.push_back(IkTarget::pose(data.T_root_frame.back()));
    }
    std::vector<double> q(targets.size() * static_cast<std::size_t>(m.dof()));
    std::vector<IkStatus> status(targets.size());
    solver.solve(targets, q, status);
    for (std::size_t n = 0; n < targets.size(); ++n) {
      const IkResult full = solver.solve(targets[n]);
      EXPECT_EQ(status[n], full.status) << name;
      const double tolerance = solver.analytic()->has_lanes() ? 1e-12 : 0.0;
      for (int j = 0; j < m.dof(); ++j) {
        ASSERT_LE(std::abs(q[n * static_cast<std::size_t>(m.dof()) + static_cast<std::size_t>(j)] -
                           full.solutions.front().q[j]),
                  tolerance)
            << name << " target " << n;
      }
      const IkResult& one = solver.solve_preferred(targets[n]);
      ASSERT_EQ(one.solutions.size(), 1u);
      EXPECT_EQ(one.solutions.front().q, full.solutions.front().q);
    }
  }
}

TEST(AnalyticIkTracking, FollowsTheSeedsBranchAndFallsBackWhenFar) {
  // A seed near a solution: the tracked branch is the nearest solution (same distance to the
  // seed) and reaches the target; a seed far from every solution: solve_nearest's answer.
  const int count = testing::test_count(300);
  for (const Arm& arm : six_axis_arms()) {
    const AnalyticDetection d = detect_analytic(arm.model, arm.tip);
    ASSERT_TRUE(d.structure.has_value()) << arm.name;
    const AnalyticIk ik(arm.model, *d.structure);
    Data data(arm.model);
    std::mt19937_64 rng(testing::test_seed() + 3);
    std::normal_distribution<double> step(0.0, 0.02);
    IkResult tracked, nearest;
    for (int n = 0; n < count; ++n) {
      const Eigen::VectorXd q = testing::random_configuration(arm.model, rng);
      forward_kinematics(arm.model, data, q);
      const Eigen::Isometry3d T = data.T_root_frame[static_cast<size_t>(arm.tip)];
      Eigen::VectorXd seed = q;
      for (Eigen::Index i = 0; i < seed.size(); ++i) seed[i] += step(rng);
      ik.solve_tracking(T, seed, tracked);
      ik.solve_nearest(T, &seed, nearest);
      ASSERT_EQ(tracked.status, nearest.status) << arm.name << " " << n;
      ASSERT_EQ(tracked.solutions.size(), 1u) << arm.name << " " << n;
      const Eigen::VectorXd& a = tracked.solutions.front().q;
      const Eigen::VectorXd& b = nearest.solutions.front().q;
      EXPECT_NEAR((a - seed).squaredNorm(), (b - seed).squaredNorm(), 1e-9) << arm.name << n;
      EXPECT_LE((a - seed).cwiseAbs().maxCoeff(), AnalyticIk::kTrackGap) << arm.name << " " << n;
      forward_kinematics(arm.model, data, a);
      const Eigen::Isometry3d& Ta = data.T_root_frame[static_cast<size_t>(arm.tip)];
      ASSERT_LT((Ta.translation() - T.translation()).norm(), 1e-10) << arm.name << " " << n;
      ASSERT_LT(rotation_distance(Ta.linear(), T.linear()), 1e-10) << arm.name << " " << n;
      // Far: 2 rad off on joint 2 (no solution lies within 0.5 rad of it on every joint).
      Eigen::VectorXd far = q;
      far[d.structure->q_index[1]] += 2.0;
      ik.solve_tracking(T, far, tracked);
      ik.solve_nearest(T, &far, nearest);
      ASSERT_EQ(tracked.status, nearest.status);
      if (!nearest.solutions.empty()) {
        const bool near_enough =
            (nearest.solutions.front().q - far).cwiseAbs().maxCoeff() <= AnalyticIk::kTrackGap;
        if (!near_enough) {
          EXPECT_EQ(tracked.solutions.front().q, nearest.solutions.front().q);
        }
      }
    }
  }
}

TEST(AnalyticIkAllocations, AWarmSolveAllocatesNothing) {
  if (!testing::counts_allocations()) GTEST_SKIP() << "allocations are not counted in this build";
  for (const char* file : {"ur5.urdf", "kuka_kr210.urdf"}) {
    const Model m = load_urdf_file(robot_file(file), {.base = "", .tip = "tool0"});
    const AnalyticDetection d = detect_analytic(m, m.tool_frame());
    ASSERT_TRUE(d.structure.has_value());
    const AnalyticIk ik(m, *d.structure);
    Data data(m);
    std::mt19937_64 rng(5);
    forward_kinematics(m, data, testing::random_configuration(m, rng));
    const Eigen::Isometry3d T = data.T_root_frame.back();
    IkResult result;
    ik.solve(T, nullptr, result);  // warm: the result holds every solution's storage
    ASSERT_TRUE(result.ok());
    const long before = testing::thread_allocations();
    for (int i = 0; i < 100; ++i) ik.solve(T, nullptr, result);
    EXPECT_EQ(testing::thread_allocations() - before, 0) << file;
    const long before_nearest = testing::thread_allocations();
    for (int i = 0; i < 100; ++i) ik.solve_nearest(T, nullptr, result);
    EXPECT_EQ(testing::thread_allocations() - before_nearest, 0) << file << " (nearest)";
    const Eigen::VectorXd seed = result.solutions.front().q;
    ik.solve_tracking(T, seed, result);
    const long before_tracking = testing::thread_allocations();
    for (int i = 0; i < 100; ++i) ik.solve_tracking(T, seed, result);
    EXPECT_EQ(testing::thread_allocations() - before_tracking, 0) << file << " (tracking)";
  }
}

}  // namespace
}  // namespace armkin
