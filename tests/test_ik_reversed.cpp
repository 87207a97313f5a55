// Closed forms read from the tip (AnalyticStructure::reversed): T^-1 solved on the chain read
// backwards. The Panda and the iiwa 14 with joint 7 locked (spherical wrist, intersecting shoulder
// from the tip), the Panda with joint 6 or 5 locked, an SRS DH arm, and a UR5 and a KR210 built
// backwards (the three-parallel and spherical families from the tip): FK then IK, statuses in the
// model's joints, nearest, tracking, batches, a numerical multi-start, the reversed family's
// singular targets, a warm solve without allocation, and which locked joints of which arms get a
// closed form.
// Counts: 100 configurations per case (~0.15 s in all in Release); ARMKIN_TEST_COUNT=N runs N,
// ARMKIN_LONG_TESTS=1 100,000 for the locked Panda, iiwa and SRS arm (~50 s).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "armkin/data.hpp"
#include "armkin/ik/analytic.hpp"
#include "armkin/ik/joint_lock.hpp"
#include "armkin/ik/numeric.hpp"
#include "armkin/ik/solver.hpp"
#include "armkin/io/dh.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/jacobian.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/pose.hpp"
#include "robot_catalog.hpp"

namespace armkin {
namespace {

using testing::robot_file;
constexpr double kPi = std::numbers::pi;

Model panda() {
  return load_urdf_file(robot_file("panda.urdf"), {.base = "", .tip = "panda_hand_tcp"});
}
Model iiwa14() {
  return load_urdf_file(robot_file("iiwa14.urdf"), {.base = "", .tip = ""});
}

/// The SRS DH arm of the catalogue, with its elbow's limits widened to +-170 deg (for the folded
/// singular pose below) when `wide_elbow`.
Model srs7(bool wide_elbow = false) {
  std::string text = testing::kSrsDh;
  if (wide_elbow) {
    const std::string row = "joint4, R,    0, -90,   0,     0,     -120,  120";
    text.replace(text.find(row), row.size(), "joint4, R,    0, -90,   0,     0,     -170,  170");
  }
  return load_dh_string(text, "srs7.dh");
}

/// A model whose chain at q = 0 is s read from the tip (axes reversed_chain(s).h through points
/// .p, tip pose .M), with the limits of the joints it reverses: a 6R arm of a forward family,
/// built backwards.
Model backwards(const AnalyticStructure& s, const std::string& name) {
  AnalyticStructure r = reversed_chain(s);
  // Components left by rounding (~5e-12 from a URDF's rpy) set to 0: ModelBuilder takes an axis
  // with a component of exactly +-1 as that coordinate axis, and FK would drop the rest.
  for (Eigen::Vector3d& h : r.h) {
    for (double& v : h) v = std::abs(v) < 1e-9 ? 0.0 : v;
    h.normalize();
  }
  ModelBuilder b(name, "base");
  std::string parent = "base";
  Eigen::Vector3d at = Eigen::Vector3d::Zero();
  for (int i = 0; i < 6; ++i) {
    const std::string child = "l" + std::to_string(i + 1);
    const Eigen::Isometry3d origin(Eigen::Translation3d(r.p[i] - at));
    b.add_joint("r" + std::to_string(i + 1), JointType::revolute, parent, child, origin, r.h[i],
                r.lower[i], r.upper[i]);
    parent = child;
    at = r.p[i];
  }
  b.add_joint("tool_joint", JointType::fixed, parent, "tool", Eigen::Translation3d(-at) * r.M);
  return std::move(b).build();
}

Model backwards_urdf(const std::string& file) {
  const Model m = load_urdf_file(robot_file(file), {.base = "", .tip = "tool0"});
  const AnalyticDetection d = detect_analytic(m, m.tool_frame());
  EXPECT_TRUE(d.structure && !d.structure->reversed) << file;
  return backwards(*d.structure, file + " backwards");
}

/// One arm and its locks.
struct Case {
  std::string name;
  Model model;
  std::vector<std::pair<std::string, double>> locks;
  AnalyticFamily family;
};

IkSolverOptions options_of(const Case& c) {
  IkSolverOptions o;
  for (const auto& [joint, value] : c.locks) o.locks.push_back(lock_joint(c.model, joint, value));
  return o;
}

int q_index(const Model& m, const std::string& joint) {
  return m.joints()[static_cast<size_t>(*m.find_joint(joint))].q_index;
}

double max_difference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

/// Largest excess of q over the model's limits (0 inside) and the q index of that joint (-1).
double limit_excess(const Model& m, const Eigen::VectorXd& q, int& worst) {
  double excess = 0.0;
  worst = -1;
  for (int i = 0; i < m.dof(); ++i) {
    const double e = std::max(m.lower_limits()[i] - q[i], q[i] - m.upper_limits()[i]);
    if (e > excess) excess = e, worst = i;
  }
  return excess;
}

/// FK of the tip; the pose error of q against T (position m, orientation rad).
struct Fk {
  explicit Fk(const Model& m) : model(m), data(m) {}
  const Model& model;
  Data data;
  Eigen::Isometry3d pose(const Eigen::VectorXd& q) {
    forward_kinematics(model, data, q);
    return data.T_root_frame[static_cast<size_t>(model.tool_frame())];
  }
  double error(const Eigen::VectorXd& q, const Eigen::Isometry3d& T) {
    const Eigen::Isometry3d F = pose(q);
    return std::max((F.translation() - T.translation()).norm(),
                    rotation_distance(F.linear(), T.linear()));
  }
};

/// Every solution of r: finite, the locks in place, FK within 1e-10 of T, its status that of its
/// q in the model's limits (the joint named by its model q index, by how much), valid first and
/// then nearer `ref` (model q) first.
void check_solutions(const Case& c, Fk& fk, const IkResult& r, const Eigen::Isometry3d& T,
                     const Eigen::VectorXd& ref, const std::string& what) {
  double last = -1.0;
  bool last_valid = true;
  for (const IkSolution& s : r.solutions) {
    ASSERT_EQ(s.q.size(), c.model.dof()) << what;
    ASSERT_TRUE(s.q.allFinite()) << what;
    for (const auto& [joint, value] : c.locks) EXPECT_EQ(s.q[q_index(c.model, joint)], value);
    EXPECT_LT(fk.error(s.q, T), 1e-10) << what;
    int worst = -1;
    const double excess = limit_excess(c.model, s.q, worst);
    ASSERT_EQ(s.valid, worst < 0) << what;
    EXPECT_EQ(s.limit_joint, worst) << what;
    EXPECT_NEAR(s.limit_excess, excess, 1e-12) << what;
    const double d = (s.q - ref).squaredNorm();
    if (s.valid == last_valid) {
      EXPECT_GE(d, last - 1e-12) << what << ": not sorted";
    }
    EXPECT_TRUE(last_valid || !s.valid) << what << ": a valid solution after an invalid one";
    last = s.valid == last_valid ? d : -1.0;
    last_valid = s.valid;
  }
  if (!r.solutions.empty() && !r.solutions.front().valid) {
    const int j = r.solutions.front().limit_joint;
    const std::string& name = c.model.joints()[static_cast<size_t>(c.model.dof_joint(j))].name;
    EXPECT_EQ(r.status, IkStatus::outside_limits) << what;
    EXPECT_NE(r.message.find("joint '" + name + "'"), std::string::npos) << what << r.message;
  }
}

/// How far (rad) IK may place a configuration q of the case's chain: 1e-7, more where q is
/// near a singularity or a fold, as tests/test_ik_lock.cpp allows: where the smallest singular
/// value s of the chain's Jacobian is below 1e-2, Newton's stop at a residual of 1e-13 leaves q
/// determined only to about sqrt(1e-13 / s) (an iiwa 7e-4 rad from the stretched elbow, or with
/// q2 = -2.7e-6, had a solution 2e-7 and 6e-7 rad from q with FK within 5e-16).
double placement_tolerance(const Case& c, Fk& fk, const Eigen::VectorXd& q) {
  fk.pose(q);
  const Jacobian J = frame_jacobian(c.model, fk.data, c.model.tool_frame());
  Eigen::MatrixXd chain(6, 6);
  int k = 0;
  for (int i = 0; i < c.model.dof(); ++i) {
    bool locked = false;
    for (const auto& [joint, value] : c.locks) locked = locked || q_index(c.model, joint) == i;
    if (!locked) chain.col(k++) = J.col(i);
  }
  const double sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(chain).singularValues()[5];
  return sigma < 1e-2 ? 10.0 * std::sqrt(1e-13 / sigma) : 1e-7;
}

/// FK then IK on `count` random in-limit configurations (the locks in place): the structure is
/// read from the tip; the generating q is among the solutions (within placement_tolerance);
/// check_solutions without a seed and with one; the set is closed under the flip of the family's
/// wrist (joints 3, 2, 1 here; not for the three-parallel family) where it is within limits;
/// solve_preferred is solve()'s first solution, the q/status batch too; solve_tracking from a seed
/// near q stays on q's branch.
void round_trip(const Case& c, int count) {
  IkSolver solver(c.model, c.model.tool_frame(), options_of(c));
  ASSERT_EQ(solver.method(), IkMethod::analytic) << c.name << ": " << solver.analytic_reason();
  const AnalyticStructure& s = solver.analytic()->structure();
  ASSERT_TRUE(s.reversed) << c.name;
  ASSERT_EQ(s.family, c.family) << c.name;
  EXPECT_EQ(solver.description(),
            "analytic (" + std::string(to_string(c.family)) + ", read from the tip)");
  // The family's wrist (its joints 4, 5, 6) is this chain's 3, 2, 1 (model q indices).
  const Model& chain = solver.chain_model();
  int wrist[3];
  for (int k = 0; k < 3; ++k) {
    const Joint& j = chain.joints()[static_cast<size_t>(chain.dof_joint(s.q_index[2 - k]))];
    wrist[k] = q_index(c.model, j.name);
  }
  Fk fk(c.model);
  std::mt19937_64 rng(testing::test_seed());
  std::normal_distribution<double> noise(0.0, 0.02);
  Eigen::VectorXd mid = 0.5 * (c.model.lower_limits() + c.model.upper_limits());
  for (int i = 0; i < mid.size(); ++i) {
    if (!std::isfinite(mid[i])) mid[i] = 0.0;
  }
  int misses = 0, flips = 0;
  std::vector<IkTarget> targets;
  std::vector<double> seeds;
  for (int n = 0; n < count; ++n) {
    const std::string what = c.name + " #" + std::to_string(n);
    Eigen::VectorXd q = testing::random_configuration(c.model, rng);
    for (const auto& [joint, value] : c.locks) q[q_index(c.model, joint)] = value;
    const Eigen::Isometry3d T = fk.pose(q);
    const IkTarget target = IkTarget::pose(T);
    const IkResult all = solver.solve(target);
    ASSERT_TRUE(all.ok()) << what << ": " << to_string(all.status) << " " << all.message;
    Eigen::VectorXd ref = mid;
    for (const auto& [joint, value] : c.locks) ref[q_index(c.model, joint)] = value;
    check_solutions(c, fk, all, T, ref, what);
    double closest = std::numeric_limits<double>::infinity();
    for (const IkSolution& sol : all.solutions)
      closest = std::min(closest, max_difference(sol.q, q));
    const double tolerance = placement_tolerance(c, fk, q);
    if (closest >= tolerance) {
      ++misses;
      ADD_FAILURE() << what << ": q = " << q.transpose() << " missing (nearest solution " << closest
                    << " rad away, " << all.solutions.size() << " solutions)";
    }
    // The wrist flip, when it is within the limits.
    Eigen::VectorXd flip = q;
    flip[wrist[0]] += kPi, flip[wrist[1]] = -flip[wrist[1]], flip[wrist[2]] += kPi;
    for (int f : {wrist[0], wrist[2]}) {
      if (flip[f] > c.model.upper_limits()[f]) flip[f] -= 2.0 * kPi;
    }
    int outside = 0;
    if (c.family != AnalyticFamily::three_parallel && limit_excess(c.model, flip, outside) == 0.0 &&
        fk.error(flip, T) < 1e-9) {
      double d = std::numeric_limits<double>::infinity();
      for (const IkSolution& sol : all.solutions) d = std::min(d, max_difference(sol.q, flip));
      EXPECT_LT(d, tolerance) << what << ": the wrist flip is missing";
      ++flips;
    }
    // A seed near q (its locked entries anything): sorted nearer the seed; the preferred and
    // the tracked answers.
    Eigen::VectorXd seed = q;
    for (int i = 0; i < seed.size(); ++i) seed[i] += noise(rng);
    const IkResult seeded = solver.solve(target, seed);
    Eigen::VectorXd seed_ref = seed;
    for (const auto& [joint, value] : c.locks) seed_ref[q_index(c.model, joint)] = value;
    check_solutions(c, fk, seeded, T, seed_ref, what + " seeded");
    const IkResult& preferred = solver.solve_preferred(target, &seed);
    ASSERT_EQ(preferred.solutions.size(), 1u) << what;
    EXPECT_EQ(preferred.status, seeded.status) << what;
    EXPECT_EQ(preferred.message, seeded.message) << what;
    EXPECT_EQ(preferred.solutions.front().q, seeded.solutions.front().q) << what;
    const IkResult& tracked = solver.solve_tracking(target, seed);
    ASSERT_EQ(tracked.solutions.size(), 1u) << what;
    const Eigen::VectorXd& t = tracked.solutions.front().q;
    EXPECT_LT(fk.error(t, T), 1e-10) << what;
    // q's branch, or one at least as near the seed (where branches meet near a singularity).
    EXPECT_TRUE(max_difference(t, q) < tolerance ||
                (t - seed_ref).squaredNorm() <= (q - seed_ref).squaredNorm() + 1e-12)
        << what << ": tracking left the seed's branch";
    targets.push_back(target);
    seeds.insert(seeds.end(), seed.data(), seed.data() + seed.size());
  }
  EXPECT_EQ(misses, 0) << c.name << ": generating q not among the solutions";
  if (c.family != AnalyticFamily::three_parallel) {
    EXPECT_GT(flips, 0) << c.name << ": no wrist flip within the limits was checked";
  }
  // The batches on two workers: solve()'s answers, the q/status batch its first solutions.
  std::vector<IkResult> results(targets.size());
  BatchOptions two;
  two.threads = 2;
  solver.solve(targets, results, two, seeds);
  const std::size_t dof = static_cast<std::size_t>(c.model.dof());
  std::vector<double> q_out(targets.size() * dof);
  std::vector<IkStatus> status(targets.size());
  solver.solve(targets, q_out, status, two, seeds);
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const Eigen::VectorXd seed =
        Eigen::Map<const Eigen::VectorXd>(seeds.data() + dof * i, static_cast<Eigen::Index>(dof));
    const IkResult single = solver.solve(targets[i], seed);
    ASSERT_EQ(results[i].solutions.size(), single.solutions.size()) << c.name << " " << i;
    EXPECT_EQ(results[i].solutions.front().q, single.solutions.front().q) << c.name << " " << i;
    EXPECT_EQ(status[i], single.status) << c.name << " " << i;
    for (std::size_t j = 0; j < dof; ++j) {
      EXPECT_EQ(q_out[dof * i + j], single.solutions.front().q[static_cast<Eigen::Index>(j)]);
    }
  }
}

TEST(ReversedChain, IsTheChainReadFromTheTip) {
  // reversed_chain(s) at x reversed is the inverse pose of s at x; applied twice it is s.
  const Model m = panda();
  const IkSolver solver(m, m.tool_frame(), options_of({"", m, {{"panda_joint7", 0.4}}, {}}));
  ASSERT_NE(solver.analytic(), nullptr) << solver.analytic_reason();
  const AnalyticStructure& s = solver.analytic()->structure();
  AnalyticStructure r = reversed_chain(s);
  r.reversed = false;  // read as a forward chain
  const AnalyticIk forward(solver.chain_model(), s), backward(solver.chain_model(), r);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int n = 0; n < 20; ++n) {
    double x[6], x_rev[6];
    for (int i = 0; i < 6; ++i) x[i] = angle(rng);
    for (int i = 0; i < 6; ++i) x_rev[i] = x[5 - i];
    const Eigen::Isometry3d T = forward.tip_pose(x), T_rev = backward.tip_pose(x_rev);
    EXPECT_LT((T_rev.matrix() - T.inverse(Eigen::Isometry).matrix()).cwiseAbs().maxCoeff(), 1e-14);
  }
  const AnalyticStructure twice = reversed_chain(reversed_chain(s));
  for (int i = 0; i < 6; ++i) {
    EXPECT_LT((twice.h[i] - s.h[i]).norm(), 1e-15);
    EXPECT_LT((twice.p[i] - s.p[i]).norm(), 1e-15);
    EXPECT_EQ(twice.q_index[i], s.q_index[i]);
    EXPECT_EQ(twice.lower[i], s.lower[i]);
  }
  EXPECT_EQ(r.q_index[0], s.q_index[5]);
  EXPECT_EQ(r.upper[1], s.upper[4]);
}

TEST(ReversedChain, LockedPandaJoint7IsAClosedFormFromTheTip) {
  // Lock values across the range, the limit-near 2.85 (upper 2.8973) and -2.85 included.
  const int count = testing::proof_count(100);
  for (double q7 : {0.0, 0.6, -1.2, 2.85, -2.85}) {
    round_trip({"panda q7 = " + std::to_string(q7),
                panda(),
                {{"panda_joint7", q7}},
                AnalyticFamily::intersecting_shoulder},
               count);
  }
}

TEST(ReversedChain, LockedIiwaJoint7AndTheSrsArmAreClosedFormsFromTheTip) {
  const int count = testing::proof_count(100);
  for (double q7 : {0.0, 0.5, -2.9}) {
    round_trip({"iiwa14 q7 = " + std::to_string(q7),
                iiwa14(),
                {{"iiwa_joint_7", q7}},
                AnalyticFamily::intersecting_shoulder},
               count);
  }
  round_trip({"srs7 q7 = 0.3", srs7(), {{"joint7", 0.3}}, AnalyticFamily::intersecting_shoulder},
             count);
  // The iiwa 7's URDF rounds its angles (1.5708, 3.1416): its axes 1, 2, 3 miss a common point
  // by 1.1e-6 m, just outside the tolerance: numerical, and the reason says so for both ways.
  const Model iiwa7 = load_urdf_file(robot_file("iiwa7.urdf"), {.base = "", .tip = ""});
  const IkSolver seven(iiwa7, iiwa7.tool_frame(), options_of({"", iiwa7, {{"joint_7", 0.5}}, {}}));
  EXPECT_EQ(seven.method(), IkMethod::numeric);
  const std::string& reason = seven.analytic_reason();
  EXPECT_EQ(reason.rfind("no closed-form family, read from the base: spherical wrist: axes 4, "
                         "5, 6 miss a common point by 0.2 m (> 1e-06 m); ",
                         0),
            0u)
      << reason;
  EXPECT_NE(reason.find("; nor read from the tip: spherical wrist: axes 3, 2, 1 miss a common "
                        "point by 1.098e-06 m (> 1e-06 m); three parallel axes: axes 5 and 4 are "
                        "not parallel"),
            std::string::npos)
      << reason;
}

TEST(ReversedChain, OtherFamiliesFromTheTip) {
  // The Panda with joint 6 locked (axes 5 and 7 meet in its plane) and joint 5 locked at 0
  // (axes 4 and 6 parallel: the spherical family from the tip); a UR5 and a KR210 built
  // backwards: the three-parallel and the spherical family read from the tip.
  const int count = testing::proof_count(100);
  round_trip(
      {"panda q6 = 1.9", panda(), {{"panda_joint6", 1.9}}, AnalyticFamily::intersecting_shoulder},
      count);
  round_trip({"panda q5 = 0", panda(), {{"panda_joint5", 0.0}}, AnalyticFamily::spherical_wrist},
             count);
  round_trip({"ur5 backwards", backwards_urdf("ur5.urdf"), {}, AnalyticFamily::three_parallel},
             count);
  round_trip(
      {"kr210 backwards", backwards_urdf("kuka_kr210.urdf"), {}, AnalyticFamily::spherical_wrist},
      count);
}

TEST(ReversedChain, WhichLockedJointsGetAClosedForm) {
  // Each moving joint of the 7-DoF arms locked at 0.3 rad (mid-limits where 0.3 is outside):
  // the families docs/ik.md lists (a trailing '<' marks one read from the tip; "" numerical).
  struct Arm {
    std::string file;
    std::vector<std::string> expected;
  };
  const std::string I = "spherical wrist, intersecting shoulder";
  const Arm arms[] = {
      {"panda.urdf", {"", "", "", "", "", I + " <", I + " <"}},
      {"iiwa14.urdf", {I, I, I, "", I + " <", I + " <", I + " <"}},
      {"iiwa7.urdf", {"", I, I, "", "", "", ""}},
      {"kinova_gen3.urdf", {"", "", "", "", "", "", ""}},
      {"jaco2_j2s7s300.urdf", {I, "", I, I, "", "", ""}},
      {"srs7.dh", {I, I, I, "", I + " <", I + " <", I + " <"}},
  };
  for (const Arm& arm : arms) {
    const Model m = arm.file == "srs7.dh"
                        ? srs7()
                        : load_urdf_file(robot_file(arm.file), {.base = "", .tip = ""});
    ASSERT_EQ(m.dof(), 7) << arm.file;
    for (int j = 0; j < 7; ++j) {
      const std::string& name = m.joints()[static_cast<size_t>(m.dof_joint(j))].name;
      const double lo = m.lower_limits()[j], hi = m.upper_limits()[j];
      const double value = lo <= 0.3 && 0.3 <= hi ? 0.3 : 0.5 * (lo + hi);
      const IkSolver solver(m, m.tool_frame(), options_of({"", m, {{name, value}}, {}}));
      std::string got;
      if (const AnalyticIk* ik = solver.analytic()) {
        got = std::string(to_string(ik->family())) + (ik->structure().reversed ? " <" : "");
      }
      EXPECT_EQ(got, arm.expected[static_cast<size_t>(j)]) << arm.file << " " << name;
    }
  }
  // The tests that want axes apart ask for 1000 tolerances. The iiwa 7's elbow locked: its
  // rounded axis 3 passes 1.7e-6 m from the shoulder point, where joint 3 could not set the
  // shoulder-wrist distance (the iiwa 14's passes through it exactly): no closed form (as one it
  // lost 3 of 4 reachable targets).
  const Model iiwa7 = load_urdf_file(robot_file("iiwa7.urdf"), {.base = "", .tip = ""});
  const IkSolver elbow(iiwa7, iiwa7.tool_frame(), options_of({"", iiwa7, {{"joint_4", 0.3}}, {}}));
  EXPECT_EQ(elbow.method(), IkMethod::numeric);
  EXPECT_NE(elbow.analytic_reason().find("spherical wrist, intersecting shoulder: axis 3 passes "
                                         "through the shoulder point (1.72e-06 m <= 1e-03 m)"),
            std::string::npos)
      << elbow.analytic_reason();
  // Its joint 2 locked at 0: axes 1 and 3 nearly collinear (7e-6 rad apart), no closed form.
  const IkSolver folded(iiwa7, iiwa7.tool_frame(), options_of({"", iiwa7, {{"joint_2", 0.0}}, {}}));
  EXPECT_EQ(folded.method(), IkMethod::numeric);
  EXPECT_NE(folded.analytic_reason().find("spherical wrist, intersecting shoulder: axes 1 and 2 "
                                          "are parallel (sine 7.35e-06 <= 1e-03)"),
            std::string::npos)
      << folded.analytic_reason();
}

TEST(ReversedChain, ANumericalMultiStartFindsNothingTheClosedFormLacks) {
  // The Panda and the iiwa 14 with joint 7 locked, 5 targets each: every valid solution of a
  // numerical multi-start (300 restarts) is in the closed form's set.
  for (const Case& c : {Case{"panda", panda(), {{"panda_joint7", 0.6}}, {}},
                        Case{"iiwa14", iiwa14(), {{"iiwa_joint_7", -0.4}}, {}}}) {
    IkSolver solver(c.model, c.model.tool_frame(), options_of(c));
    ASSERT_NE(solver.analytic(), nullptr) << c.name;
    NumericIkOptions options;
    options.all_solutions = true;
    options.max_restarts = 300;  // raise (and max_iterations) for a deeper search
    options.max_iterations = 20000;
    options.max_time_s = std::numeric_limits<double>::infinity();
    NumericIk numeric(solver.chain_model(), c.model.tool_frame(), options);
    const LockedModel reduced = lock_joints(c.model, solver.options().locks);
    Fk fk(c.model);
    std::mt19937_64 rng(23);
    int found_total = 0;
    for (int n = 0; n < 5; ++n) {
      Eigen::VectorXd q = testing::random_configuration(c.model, rng);
      q[6] = c.locks.front().second;
      const IkTarget target = IkTarget::pose(fk.pose(q));
      const IkResult closed = solver.solve_all(target);
      const IkResult found = numeric.solve(target);
      for (const IkSolution& s : found.solutions) {
        if (!s.valid) continue;
        ++found_total;
        Eigen::VectorXd full;
        expand_locked_q(reduced, s.q, full);
        double d = std::numeric_limits<double>::infinity();
        for (const IkSolution& k : closed.solutions) d = std::min(d, max_difference(k.q, full));
        EXPECT_LT(d, 1e-4) << c.name << " target " << n;
      }
    }
    EXPECT_GE(found_total, 5) << c.name;
  }
}

TEST(ReversedChain, AWarmSolveAllocatesNothing) {
  if (!testing::counts_allocations()) GTEST_SKIP() << "allocations are not counted in this build";
  const Model m = panda();
  IkSolver solver(m, m.tool_frame(), options_of({"", m, {{"panda_joint7", 0.6}}, {}}));
  ASSERT_TRUE(solver.analytic() && solver.analytic()->structure().reversed);
  Fk fk(m);
  std::mt19937_64 rng(5);
  std::vector<IkTarget> targets;
  for (int i = 0; i < 8; ++i) {
    Eigen::VectorXd q = testing::random_configuration(m, rng);
    q[6] = 0.6;
    targets.push_back(IkTarget::pose(fk.pose(q)));
  }
  std::vector<double> q_out(targets.size() * 7), seed(7, 0.1);
  std::vector<IkStatus> status(targets.size());
  BatchOptions one;
  one.threads = 1;
  solver.solve(targets, q_out, status, one, seed);  // warm
  const AnalyticIk& ik = *solver.analytic();
  IkResult all;
  ik.solve(targets[0].T_root_tip, nullptr, all);  // warm
  const long before = testing::thread_allocations();
  for (int i = 0; i < 20; ++i) solver.solve(targets, q_out, status, one, seed);
  for (int i = 0; i < 20; ++i) ik.solve(targets[0].T_root_tip, nullptr, all);
  EXPECT_EQ(testing::thread_allocations() - before, 0);
}

/// Solves T from `seed` with the case's solver: every solution finite and on T.
IkResult solve_degenerate(const Case& c, const Eigen::VectorXd& q, const Eigen::VectorXd& seed) {
  IkSolver solver(c.model, c.model.tool_frame(), options_of(c));
  EXPECT_TRUE(solver.analytic() && solver.analytic()->structure().reversed) << c.name;
  Fk fk(c.model);
  const Eigen::Isometry3d T = fk.pose(q);
  IkResult r = solver.solve(IkTarget::pose(T), seed);
  EXPECT_TRUE(r.ok() || r.status == IkStatus::outside_limits) << c.name << ": " << r.message;
  EXPECT_FALSE(r.solutions.empty()) << c.name;
  for (const IkSolution& s : r.solutions) {
    EXPECT_TRUE(s.q.allFinite()) << c.name;
    EXPECT_TRUE(std::isfinite(s.position_error) && std::isfinite(s.orientation_error));
    EXPECT_LT(fk.error(s.q, T), 1e-10) << c.name;
  }
  const IkResult& preferred = solver.solve_preferred(IkTarget::pose(T), &seed);
  EXPECT_TRUE(preferred.solutions.front().q.allFinite()) << c.name;
  const IkResult& tracked = solver.solve_tracking(IkTarget::pose(T), seed);
  EXPECT_TRUE(tracked.solutions.front().q.allFinite()) << c.name;
  EXPECT_LT(fk.error(tracked.solutions.front().q, T), 1e-10) << c.name;
  return r;
}

TEST(ReversedChainDegenerate, AxesOneAndThreeAlignedTakeTheSeedForJoint3) {
  // Panda q2 = 0: axes 1 and 3 aligned (the reversed chain's wrist singularity): joint 3 takes
  // the seed's value, joint 1 the rest of their sum.
  const Case c{"panda q2 = 0", panda(), {{"panda_joint7", 0.4}}, {}};
  Eigen::VectorXd q(7);
  q << 0.3, 0.0, 0.5, -1.8, 0.4, 1.6, 0.4;
  Eigen::VectorXd seed = q;
  seed[2] = 0.9;
  const IkResult r = solve_degenerate(c, q, seed);
  ASSERT_EQ(r.status, IkStatus::singular) << r.message;
  EXPECT_EQ(r.message,
            "wrist singular: the axes of 'panda_joint3' and 'panda_joint1' are aligned; "
            "'panda_joint3' takes the seed's value (or mid-limits) and 'panda_joint1' makes up "
            "the rest");
  const Eigen::VectorXd& best = r.solutions.front().q;
  EXPECT_TRUE(r.solutions.front().singular);
  EXPECT_NEAR(best[2], 0.9, 1e-9);
  EXPECT_NEAR(best[0] + best[2], 0.8, 1e-9);
  for (int i : {1, 3, 4, 5, 6}) EXPECT_NEAR(best[i], q[i], 1e-9) << i;
}

TEST(ReversedChainDegenerate, ShoulderPointOnAxis5TakesTheSeedForJoint5) {
  // Panda q4 = 0 (just outside its limits): axis 5 passes through the shoulder point (where axes
  // 1, 2, 3 meet): on the solutions of that elbow root joint 5 takes the seed's value (singular,
  // outside the limits of panda_joint4); the elbow's other root (within the limits, first) is
  // not singular.
  const Case c{"panda q4 = 0", panda(), {{"panda_joint7", -0.5}}, {}};
  Eigen::VectorXd q(7);
  q << 0.2, 0.4, -0.3, 0.0, 0.5, 1.2, -0.5;
  Eigen::VectorXd seed = q;
  seed[4] = 1.1;
  const IkResult r = solve_degenerate(c, q, seed);
  ASSERT_EQ(r.status, IkStatus::solved) << r.message;
  int stretched = 0;
  for (const IkSolution& s : r.solutions) {
    if (std::abs(s.q[3]) < 1e-9) {
      ++stretched;
      EXPECT_TRUE(s.singular);
      EXPECT_FALSE(s.valid);
      EXPECT_EQ(s.limit_joint, 3);
      EXPECT_NEAR(s.q[4], 1.1, 1e-9);
    } else {
      EXPECT_FALSE(s.singular) << s.q.transpose();
    }
  }
  EXPECT_EQ(stretched, 2);
}

TEST(ReversedChainDegenerate, ShoulderPointOnAxis6TakesTheSeedForJoint6) {
  // The SRS arm folded until the shoulder point lies on axis 6 (the wrist centre is the right
  // angle of the shoulder-elbow-wrist triangle, axis 6 turned towards the shoulder): joint 6
  // takes the seed's value. Elbow limits widened to +-170 deg for the fold (162 deg).
  const Case c{"srs7 folded", srs7(true), {{"joint7", 0.2}}, {}};
  Fk fk(c.model);
  auto point = [&](const Eigen::VectorXd& x, int joint) {  // origin and axis of a joint
    fk.pose(x);
    const Joint& j = c.model.joints()[static_cast<size_t>(c.model.dof_joint(joint))];
    const Eigen::Isometry3d& T = fk.data.T_root_frame[static_cast<size_t>(j.child_frame)];
    return std::pair<Eigen::Vector3d, Eigen::Vector3d>(T.translation(), T.linear() * j.axis);
  };
  Eigen::VectorXd q(7);
  q << 0.3, 0.5, -0.4, 2.8, 0.0, 0.0, 0.2;
  // q4: (S - W) perpendicular to axis 5 (bisection on the sign over the fold); then q6 turns
  // axis 6 (perpendicular to axis 5) onto S - W.
  const Eigen::Vector3d S = point(q, 1).first;
  auto f = [&](double q4) {
    q[3] = q4;
    const auto [W, h5] = point(q, 4);
    return (S - W).dot(h5);
  };
  double lo = 2.6, hi = 2.96;
  ASSERT_LT(f(lo) * f(hi), 0.0);
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (f(lo) * f(mid) <= 0.0 ? hi : lo) = mid;
  }
  f(lo);
  const auto [W, h5] = point(q, 4);
  const Eigen::Vector3d h6 = point(q, 5).second, d = (S - W).normalized();
  q[4] = std::atan2(h6.cross(d).dot(h5), h6.dot(d));
  const auto [W6, h6_turned] = point(q, 5);
  ASSERT_LT((S - W6).cross(h6_turned).norm(), 1e-12);  // S on axis 6
  Eigen::VectorXd seed = q;
  seed[5] = 0.7;
  const IkResult r = solve_degenerate(c, q, seed);
  ASSERT_EQ(r.status, IkStatus::singular) << r.message;
  EXPECT_EQ(r.message,
            "shoulder singular: the meeting point of the axes of 'joint3', 'joint2' and 'joint1' "
            "lies on the axis of 'joint6' or 'joint5'; that joint takes the seed's value (or "
            "mid-limits)");
  EXPECT_NEAR(r.solutions.front().q[5], 0.7, 1e-9);
}

TEST(ReversedChainDegenerate, StretchedAndOutOfReach) {
  // The SRS arm stretched (q4 = 0: the shoulder on axis 5 and the elbow's double root): exact,
  // finite solutions. (The double root's rounding, ~1e-8 rad, leaves the moved point ~4e-9 m off
  // axis 5, beyond the 1e-9 m test of a free joint: the arm's subproblem 2 solves it, the
  // status says solved.) A target out of reach: unreachable, by how much, no solution.
  const Case c{"srs7 stretched", srs7(), {{"joint7", 0.2}}, {}};
  Eigen::VectorXd q(7);
  q << 0.3, 0.5, -0.4, 0.0, 0.6, 0.8, 0.2;
  Eigen::VectorXd seed = q;
  seed[4] = 0.1;
  const IkResult r = solve_degenerate(c, q, seed);
  EXPECT_TRUE(r.ok()) << r.message;
  IkSolver solver(c.model, c.model.tool_frame(), options_of(c));
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() << 2.0, 0.0, 0.5;
  const IkResult none = solver.solve(IkTarget::pose(far));
  EXPECT_EQ(none.status, IkStatus::unreachable);
  EXPECT_TRUE(none.solutions.empty());
  EXPECT_GT(none.distance_outside, 0.5);
}

}  // namespace
}  // namespace armkin
