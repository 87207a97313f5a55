// Locked joints (IkSolverOptions::locks): a 7-DoF arm with one joint held is a 6R chain, solved in
// closed form when it has a family (the iiwa and an SRS DH arm: spherical wrist, intersecting
// shoulder; read from the tip: tests/test_ik_reversed.cpp), numerically otherwise (the Panda's
// elbow), with solutions in full model q and the locked
// values in place; seeds and batches in full q; every bad lock an Error naming the joint.
// Counts: 150 configurations per locked arm (~0.1 s in Release); ARMKIN_TEST_COUNT=N runs N,
// ARMKIN_LONG_TESTS=1 100,000 (the iiwa's proof, ~6 s).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "armkin/data.hpp"
#include "armkin/error.hpp"
#include "armkin/ik/analytic.hpp"
#include "armkin/ik/joint_lock.hpp"
#include "armkin/ik/numeric.hpp"
#include "armkin/ik/solver.hpp"
#include "armkin/io/dh.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/jacobian.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/pose.hpp"
#include "armkin/robots/registry.hpp"
#include "robot_catalog.hpp"

namespace armkin {
namespace {

using testing::error_of;
using testing::robot_file;

Model iiwa() {
  return load_urdf_file(robot_file("iiwa14.urdf"), {.base = "", .tip = ""});
}

IkSolverOptions locked(const Model& model, std::string_view joint, double value) {
  IkSolverOptions o;
  o.locks.push_back(lock_joint(model, joint, value));
  return o;
}

/// Largest |a - b| over the joints, angles compared as they are (no wrapping).
double max_difference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

/// Full-model q index of the locked chain's q index `i`.
int locked_full_index(const IkSolver& solver, int i) {
  const Model& chain = solver.chain_model();
  return solver.model().joints()[static_cast<size_t>(chain.dof_joint(i))].q_index;
}

/// Whether q lies so near a fold of the chain (two solutions merging: the elbow or shoulder
/// stretched) that a solution `closest` (rad) away still is the generating one: where the chain's
/// smallest singular value s is below 1e-2, a residual of 1e-13 m leaves q determined only to
/// about sqrt(1e-13 / s).
bool near_a_fold(const Model& model, int tip, int locked_q, const Eigen::VectorXd& q,
                 double closest) {
  Data data(model);
  forward_kinematics(model, data, q);
  const Jacobian J = frame_jacobian(model, data, tip);
  Eigen::Matrix<double, 6, 6> J6;
  for (int i = 0, c = 0; i < model.dof(); ++i) {
    if (i != locked_q) J6.col(c++) = J.col(i);
  }
  const double s = Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>>(J6).singularValues()[5];
  return s < 1e-2 && closest < 10.0 * std::sqrt(1e-13 / s);
}

/// FK then IK on `count` random in-limit configurations with the lock's value in place: the
/// generating configuration is among the solutions (closed forms), every solution's FK matches
/// within `fk_tolerance`, the locked value is unchanged; `flips` (when given) counts the wrist
/// flips checked.
void round_trip(const Model& model, int tip, const JointLock& lock, bool closed_form,
                double fk_tolerance, int count, const std::string& what, int* flips = nullptr) {
  IkSolverOptions o;
  o.locks = {lock};
  IkSolver solver(model, tip, o);
  ASSERT_EQ(solver.method(), closed_form ? IkMethod::analytic : IkMethod::numeric)
      << what << ": " << solver.description() << "; " << solver.analytic_reason();
  const int locked_q = model.joints()[static_cast<size_t>(lock.joint)].q_index;
  Data data(model);
  std::mt19937_64 rng(testing::test_seed());
  for (int n = 0; n < count; ++n) {
    Eigen::VectorXd q = testing::random_configuration(model, rng);
    q[locked_q] = lock.value;
    forward_kinematics(model, data, q);
    const Eigen::Isometry3d T = data.T_root_frame[static_cast<size_t>(tip)];
    const IkResult r =
        closed_form ? solver.solve(IkTarget::pose(T)) : solver.solve(IkTarget::pose(T), q);
    ASSERT_TRUE(r.ok()) << what << " #" << n << ": " << to_string(r.status) << " " << r.message;
    double closest = std::numeric_limits<double>::infinity();
    for (const IkSolution& s : r.solutions) {
      ASSERT_EQ(s.q.size(), model.dof()) << what;
      EXPECT_EQ(s.q[locked_q], lock.value) << what << " #" << n;
      forward_kinematics(model, data, s.q);
      const Eigen::Isometry3d& F = data.T_root_frame[static_cast<size_t>(tip)];
      EXPECT_LT((F.translation() - T.translation()).norm(), fk_tolerance) << what << " #" << n;
      EXPECT_LT(rotation_distance(F.linear(), T.linear()), fk_tolerance) << what << " #" << n;
      closest = std::min(closest, max_difference(s.q, q));
    }
    if (!closed_form) continue;
    EXPECT_TRUE(closest < 1e-7 || near_a_fold(model, tip, locked_q, q, closest))
        << what << " #" << n << ": the generating q is missing (closest " << closest << " rad)";
    // Closed under the wrist flip (the last three moving joints) when it is within the limits.
    Eigen::VectorXd flip = q;
    const int j4 = solver.analytic()->structure().q_index[3];
    const int f4 = locked_full_index(solver, j4), f5 = locked_full_index(solver, j4 + 1),
              f6 = locked_full_index(solver, j4 + 2);
    flip[f4] += std::numbers::pi, flip[f5] = -flip[f5], flip[f6] += std::numbers::pi;
    for (int f : {f4, f6}) {
      if (flip[f] > model.upper_limits()[f]) flip[f] -= 2.0 * std::numbers::pi;
    }
    // (Only where it reaches the target: a wrist within the detection tolerance but not exact,
    // as the iiwa 7's rounded URDF, moves its flipped solution by ~1e-5 rad.)
    forward_kinematics(model, data, flip);
    const Eigen::Isometry3d& Tf = data.T_root_frame[static_cast<size_t>(tip)];
    const bool reaches = (Tf.translation() - T.translation()).norm() < 1e-9 &&
                         rotation_distance(Tf.linear(), T.linear()) < 1e-9;
    if (reaches && ((flip - model.lower_limits()).array() >= 0.0).all() &&
        ((model.upper_limits() - flip).array() >= 0.0).all()) {
      double d = std::numeric_limits<double>::infinity();
      for (const IkSolution& s : r.solutions) d = std::min(d, max_difference(s.q, flip));
      EXPECT_TRUE(d < 1e-7 || near_a_fold(model, tip, locked_q, flip, d))
          << what << " #" << n << ": the wrist flip is missing (closest " << d << " rad)";
      if (flips != nullptr) ++*flips;
    }
  }
}

TEST(JointLock, LockedIiwaIsAClosedFormAtAnyValueOfJoint3) {
  const Model model = iiwa();
  const int count = testing::proof_count(150);
  for (double q3 : {-2.5, -1.0, -0.3, 0.0, 0.3, 1.2, 2.9}) {
    const JointLock lock = lock_joint(model, "iiwa_joint_3", q3);
    IkSolverOptions o;
    o.locks = {lock};
    const IkSolver solver(model, model.tool_frame(), o);
    ASSERT_NE(solver.analytic(), nullptr) << q3 << ": " << solver.analytic_reason();
    // At q3 = 0 axes 2 and 4 are parallel: the spherical-wrist family comes first.
    EXPECT_EQ(solver.analytic()->family(),
              q3 == 0.0 ? AnalyticFamily::spherical_wrist : AnalyticFamily::intersecting_shoulder)
        << q3;
    int flips = 0;
    round_trip(model, model.tool_frame(), lock, true, 1e-10, count,
               "iiwa q3 = " + std::to_string(q3), &flips);
    EXPECT_GT(flips, count / 10) << q3;
  }
  // Joint 1 locked instead: joints 2 and 3 meet in the shoulder, the same family; and the iiwa 7.
  round_trip(model, model.tool_frame(), lock_joint(model, "iiwa_joint_1", 0.7), true, 1e-10,
             count / 3 + 1, "iiwa q1 = 0.7");
  const Model iiwa7 = load_urdf_file(robot_file("iiwa7.urdf"), {.base = "", .tip = ""});
  // Its URDF's axes are rounded (~7e-6 rad off, lines within the 1e-6 m tolerance): near the
  // shoulder fold, where two (q1, q2) pairs merge, the ideal geometry has one pair where the exact
  // arm has two; polishing looks for the partner on the fold's other side (none missing at
  // ARMKIN_TEST_COUNT=100000).
  round_trip(iiwa7, iiwa7.tool_frame(), lock_joint(iiwa7, "joint_3", -0.6), true, 1e-10,
             count / 3 + 1, "iiwa7 q3 = -0.6");
  // Without the lock it stays numerical, and says why.
  const IkSolver free(model, model.tool_frame());
  EXPECT_EQ(free.method(), IkMethod::numeric);
  EXPECT_NE(free.analytic_reason().find("not a six-joint chain"), std::string::npos);
}

TEST(JointLock, LockedSrsDhArmIsAClosedForm) {
  const Model model = load_dh_string(testing::kSrsDh, "srs7.dh");
  const int count = testing::test_count(150);
  for (double q3 : {-0.7, 0.4, 1.5}) {
    const JointLock lock = lock_joint(model, "joint3", q3);
    IkSolverOptions o;
    o.locks = {lock};
    const IkSolver solver(model, model.tool_frame(), o);
    ASSERT_NE(solver.analytic(), nullptr) << solver.analytic_reason();
    EXPECT_EQ(solver.analytic()->family(), AnalyticFamily::intersecting_shoulder);
    EXPECT_EQ(solver.description(), "analytic (spherical wrist, intersecting shoulder)");
    round_trip(model, model.tool_frame(), lock, true, 1e-10, count,
               "srs7 q3 = " + std::to_string(q3));
  }
  // Joint 1 locked: joints 2 and 3 meet in the shoulder, the same family.
  const JointLock first = lock_joint(model, "joint1", 0.2);
  round_trip(model, model.tool_frame(), first, true, 1e-10, count / 3 + 1, "srs7 q1 = 0.2");
  // The elbow locked: the shoulder and the wrist centre stay at one distance (a self-motion, no
  // closed form): the reason names the failed test of each family.
  const IkSolver elbow(model, model.tool_frame(), locked(model, "joint4", 1.0));
  EXPECT_EQ(elbow.method(), IkMethod::numeric);
  EXPECT_NE(elbow.analytic_reason().find(
                "spherical wrist, intersecting shoulder: axis 3 passes through the shoulder point"),
            std::string::npos)
      << elbow.analytic_reason();
}

TEST(JointLock, LockedPandaElbowStaysNumericalAndHonoursTheLock) {
  const Model model =
      load_urdf_file(robot_file("panda.urdf"), {.base = "", .tip = "panda_hand_tcp"});
  const JointLock lock = lock_joint(model, "panda_joint4", -2.0);
  round_trip(model, model.tool_frame(), lock, false, 1e-5, testing::test_count(40), "panda");
  // solve_all: several distinct solutions, each with the lock in place.
  IkSolver solver(model, model.tool_frame(), locked(model, "panda_joint4", -2.0));
  Data data(model);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q << 0.3, -0.4, 0.2, -2.0, 0.1, 1.7, 0.6;
  forward_kinematics(model, data, q);
  const IkResult all = solver.solve_all(IkTarget::pose(data.T_root_frame.back()));
  ASSERT_TRUE(all.ok()) << all.message;
  for (const IkSolution& s : all.solutions) EXPECT_EQ(s.q[3], -2.0);
}

TEST(JointLock, SeedsAndBatchesAreFullModelQ) {
  const Model model = iiwa();
  const int tip = model.tool_frame();
  IkSolver solver(model, tip, locked(model, "iiwa_joint_3", 0.5));
  Data data(model);
  std::mt19937_64 rng(7);
  std::vector<IkTarget> targets;
  std::vector<double> seeds;
  std::vector<Eigen::VectorXd> qs;
  for (int i = 0; i < 40; ++i) {
    Eigen::VectorXd q = testing::random_configuration(model, rng);
    q[2] = 0.5;
    forward_kinematics(model, data, q);
    targets.push_back(IkTarget::pose(data.T_root_frame[static_cast<size_t>(tip)]));
    qs.push_back(q);
    // The seed's locked entry is ignored (any value); the solution nearest the seed comes first.
    Eigen::VectorXd seed = q;
    seed[2] = -1.0;
    seeds.insert(seeds.end(), seed.data(), seed.data() + seed.size());
  }
  std::vector<IkResult> results(targets.size());
  BatchOptions two;
  two.threads = 2;
  solver.solve(targets, results, two, seeds);
  std::vector<double> q_out(targets.size() * 7);
  std::vector<IkStatus> status(targets.size());
  solver.solve(targets, q_out, status, two, seeds);
  for (std::size_t i = 0; i < targets.size(); ++i) {
    ASSERT_TRUE(results[i].ok()) << i;
    EXPECT_LT(max_difference(results[i].solutions.front().q, qs[i]), 1e-7) << i;
    Eigen::VectorXd seed = Eigen::Map<const Eigen::VectorXd>(seeds.data() + 7 * i, 7);
    const IkResult single = solver.solve(targets[i], seed);
    ASSERT_EQ(single.solutions.size(), results[i].solutions.size());
    EXPECT_EQ(single.solutions.front().q, results[i].solutions.front().q);
    EXPECT_EQ(status[i], results[i].status);
    for (int j = 0; j < 7; ++j) EXPECT_EQ(q_out[7 * i + j], results[i].solutions.front().q[j]);
  }
  // Position targets go to the numerical solver of the locked chain.
  const IkResult p = solver.solve(IkTarget::position(targets[0].T_root_tip.translation()));
  ASSERT_TRUE(p.ok()) << p.message;
  EXPECT_EQ(p.solutions.front().q[2], 0.5);
}

/// Two revolute joints, the second mimicking the first (x2, +0.1 rad), then a third one.
Model mimic_arm() {
  ModelBuilder b("mimic_arm", "base");
  const Eigen::Isometry3d up(Eigen::Translation3d(0, 0, 0.3));
  b.add_joint("j1", JointType::revolute, "base", "l1", up, Eigen::Vector3d::UnitY(), -2, 2);
  b.add_joint("j2", JointType::revolute, "l1", "l2", up, Eigen::Vector3d::UnitY(), -5, 5);
  b.add_joint("j3", JointType::revolute, "l2", "l3", up, Eigen::Vector3d::UnitZ(), -3, 3);
  b.add_joint("j4", JointType::revolute, "l3", "l4", up, Eigen::Vector3d::UnitY(), -3, 3);
  b.add_joint("fixed", JointType::fixed, "l4", "tool", up);
  b.set_mimic("j2", "j1", 2.0, 0.1);
  return std::move(b).build();
}

TEST(JointLock, MimicsOfALockedJointFollowIt) {
  const Model model = mimic_arm();
  ASSERT_EQ(model.dof(), 3);  // j1 (with j2 following), j3, j4
  const LockedModel reduced =
      lock_joints(model, std::vector<JointLock>{lock_joint(model, "j1", 0.4)});
  EXPECT_EQ(reduced.model.dof(), 2);
  EXPECT_EQ(reduced.full_dof, (std::vector<int>{1, 2}));
  EXPECT_FALSE(reduced.model.joints()[1].moves());  // j2 held at 2 * 0.4 + 0.1
  Data full(model), part(reduced.model);
  Eigen::VectorXd q(3);
  q << 0.4, 0.7, -1.1;
  Eigen::VectorXd r;
  reduce_locked_q(reduced, q, r);
  forward_kinematics(model, full, q);
  forward_kinematics(reduced.model, part, r);
  for (std::size_t f = 0; f < model.frames().size(); ++f) {
    EXPECT_TRUE(full.T_root_frame[f].isApprox(part.T_root_frame[f], 1e-14)) << f;
  }
  IkSolver solver(model, model.tool_frame(), locked(model, "j1", 0.4));
  const IkResult result = solver.solve(IkTarget::position(full.T_root_frame.back().translation()));
  ASSERT_TRUE(result.ok()) << result.message;
  EXPECT_EQ(result.solutions.front().q[0], 0.4);
  forward_kinematics(model, full, result.solutions.front().q);
  EXPECT_LT(
      (full.T_root_frame.back().translation() - part.T_root_frame.back().translation()).norm(),
      1e-5);
}

TEST(JointLock, EveryBadLockIsAnErrorNamingTheJoint) {
  const Model model = iiwa();
  const int tip = model.tool_frame();
  auto solver_with = [&](std::vector<JointLock> locks) {
    IkSolverOptions o;
    o.locks = std::move(locks);
    return [&model, tip, o] { IkSolver s(model, tip, o); };
  };
  EXPECT_EQ(error_of([&] { lock_joint(model, "iiwa_joint_9", 0.0); }),
            "lock: unknown joint 'iiwa_joint_9' in model '" + model.name() +
                "': expected one of iiwa_joint_1, iiwa_joint_2, iiwa_joint_3, iiwa_joint_4, "
                "iiwa_joint_5, iiwa_joint_6, iiwa_joint_7");
  const JointLock fixed = lock_joint(model, "tool0_joint", 0.0);
  EXPECT_NE(error_of(solver_with({fixed}))
                .find("lock tool0_joint: the joint is fixed; expected "
                      "a moving joint: iiwa_joint_1,"),
            std::string::npos);
  const JointLock j3 = lock_joint(model, "iiwa_joint_3", 0.3);
  EXPECT_EQ(error_of(solver_with({{j3.joint, std::nan("")}})),
            "lock iiwa_joint_3: expected a finite value (rad), got nan");
  EXPECT_EQ(error_of(solver_with({{j3.joint, std::numeric_limits<double>::infinity()}})),
            "lock iiwa_joint_3: expected a finite value (rad), got inf");
  EXPECT_EQ(error_of(solver_with({j3, j3})), "lock iiwa_joint_3: the joint is locked twice");
  EXPECT_EQ(error_of(solver_with({{j3.joint, 3.0}})),
            "lock iiwa_joint_3: value 3 rad lies outside its limits [-2.96705972839, "
            "2.96705972839] rad");
  EXPECT_NE(error_of(solver_with({{99, 0.0}})).find("lock: joint index 99 is out of range"),
            std::string::npos);
  std::vector<JointLock> all;
  for (int i = 0; i < model.dof(); ++i) all.push_back({model.dof_joint(i), 0.0});
  EXPECT_EQ(error_of(solver_with(all)),
            "lock: locking 7 of the 7 joints of model '" + model.name() +
                "' leaves no moving joint; expected at least one to solve for");
  const Model mimic = mimic_arm();
  EXPECT_EQ(error_of([&] { IkSolver s(mimic, mimic.tool_frame(), locked(mimic, "j2", 0.0)); }),
            "lock j2: the joint mimics 'j1'; lock that joint instead (its mimics follow it)");
}

}  // namespace
}  // namespace armkin

namespace armkin {
namespace {

TEST(JointLock, ANumericalMultiStartFindsNothingTheLockedClosedFormLacks) {
  const Model model = iiwa();
  IkSolver solver(model, model.tool_frame(), locked(model, "iiwa_joint_3", 0.8));
  ASSERT_NE(solver.analytic(), nullptr);
  NumericIkOptions options;
  options.all_solutions = true;
  options.max_restarts = 100;  // raise (and max_iterations) for a deeper search
  options.max_iterations = 2000;
  options.max_time_s = std::numeric_limits<double>::infinity();
  NumericIk numeric(solver.chain_model(), model.tool_frame(), options);
  const LockedModel reduced = lock_joints(model, solver.options().locks);
  Data data(model);
  std::mt19937_64 rng(17);
  for (int n = 0; n < 2; ++n) {
    Eigen::VectorXd q = testing::random_configuration(model, rng);
    q[2] = 0.8;
    forward_kinematics(model, data, q);
    const IkTarget target = IkTarget::pose(data.T_root_frame.back());
    const IkResult closed = solver.solve_all(target);
    const IkResult found = numeric.solve(target);
    ASSERT_GE(found.solutions.size(), 2u) << "target " << n;
    for (const IkSolution& s : found.solutions) {
      if (!s.valid) continue;
      Eigen::VectorXd full;
      expand_locked_q(reduced, s.q, full);
      double d = std::numeric_limits<double>::infinity();
      for (const IkSolution& c : closed.solutions) d = std::min(d, max_difference(c.q, full));
      EXPECT_LT(d, 1e-4) << "target " << n;
    }
  }
}

TEST(JointLock, LockedIiwaShoulderAndWristSingularTakeTheSeed) {
  const Model model = iiwa();
  IkSolver solver(model, model.tool_frame(), locked(model, "iiwa_joint_3", 0.3));
  ASSERT_EQ(solver.analytic()->family(), AnalyticFamily::intersecting_shoulder);
  Data data(model);
  // q2 = q4 = 0: the wrist centre on axis 1; joint 1 takes the seed's value.
  Eigen::VectorXd q(7);
  q << 0.0, 0.0, 0.3, 0.0, 0.4, 0.5, 0.2;
  forward_kinematics(model, data, q);
  Eigen::VectorXd seed = q;
  seed[0] = 0.7;
  const IkResult shoulder = solver.solve(IkTarget::pose(data.T_root_frame.back()), seed);
  ASSERT_EQ(shoulder.status, IkStatus::singular) << shoulder.message;
  EXPECT_NE(shoulder.message.find("shoulder singular"), std::string::npos);
  EXPECT_NEAR(shoulder.solutions.front().q[0], 0.7, 1e-6);
  const Eigen::Isometry3d T = data.T_root_frame.back();
  forward_kinematics(model, data, shoulder.solutions.front().q);
  EXPECT_LT((data.T_root_frame.back().translation() - T.translation()).norm(), 1e-10);
  EXPECT_LT(rotation_distance(data.T_root_frame.back().linear(), T.linear()), 1e-10);
  // q6 = 0: axes 5 and 7 aligned; joint 5 takes the seed's value, joint 7 the rest.
  q << 0.4, 0.6, 0.3, -1.0, 0.2, 0.0, -0.3;
  forward_kinematics(model, data, q);
  seed = q;
  seed[4] = -0.5;
  const IkResult wrist = solver.solve(IkTarget::pose(data.T_root_frame.back()), seed);
  ASSERT_EQ(wrist.status, IkStatus::singular) << wrist.message;
  EXPECT_NE(wrist.message.find("wrist singular"), std::string::npos);
  EXPECT_NEAR(wrist.solutions.front().q[4], -0.5, 1e-6);
  EXPECT_EQ(wrist.solutions.front().q[2], 0.3);
  // Out of reach: unreachable, by how much, no solution printed as one.
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() << 2.0, 0.0, 0.5;
  const IkResult none = solver.solve(IkTarget::pose(far));
  EXPECT_EQ(none.status, IkStatus::unreachable);
  EXPECT_GT(none.distance_outside, 0.5);
}

TEST(JointLock, AWarmLockedBatchAllocatesNothing) {
  if (!testing::counts_allocations()) GTEST_SKIP() << "allocations are not counted in this build";
  const Model model = iiwa();
  IkSolver solver(model, model.tool_frame(), locked(model, "iiwa_joint_3", 0.3));
  Data data(model);
  std::mt19937_64 rng(5);
  std::vector<IkTarget> targets;
  for (int i = 0; i < 8; ++i) {
    Eigen::VectorXd q = testing::random_configuration(model, rng);
    q[2] = 0.3;
    forward_kinematics(model, data, q);
    targets.push_back(IkTarget::pose(data.T_root_frame.back()));
  }
  std::vector<double> q_out(targets.size() * 7), seed(7, 0.1);
  std::vector<IkStatus> status(targets.size());
  BatchOptions one;
  one.threads = 1;
  solver.solve(targets, q_out, status, one, seed);  // warm
  const long before = testing::thread_allocations();
  for (int i = 0; i < 20; ++i) solver.solve(targets, q_out, status, one, seed);
  EXPECT_EQ(testing::thread_allocations() - before, 0);
}

}  // namespace
}  // namespace armkin
