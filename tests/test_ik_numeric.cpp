// NumericIk: FK -> IK -> FK round trips on 6-DoF, redundant, prismatic, continuous and mimic
// chains and on every URDF chain of data/robots; limits, determinism, position-only and weighted
// targets, the reach bound, invalid input, all solutions, budgets and allocation-free iterations.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>

#include "alloc_counter.hpp"
#include "armkin/error.hpp"
#include "armkin/ik/numeric.hpp"
#include "armkin/ik/random.hpp"
#include "armkin/io/dh.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/pose.hpp"
#include "armkin/robots/dh_arms.hpp"
#include "armkin/robots/planar.hpp"
#include "robot_catalog.hpp"

namespace armkin {
namespace {

using testing::random_configuration;
constexpr double pi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Options for tests: generous budgets and no time cap, so results never depend on load.
NumericIkOptions test_options() {
  NumericIkOptions o;
  o.max_iterations = 20000;
  o.max_time_s = kInf;
  return o;
}

Eigen::Isometry3d tip_pose(const Model& model, int tip, const Eigen::VectorXd& q) {
  Data data(model);
  forward_kinematics(model, data, q);
  return data.T_root_frame[static_cast<size_t>(tip)];
}

/// The Panda from its published modified DH table (flange 0.107 m beyond joint 7).
Model panda_mdh() {
  DhTable t;
  t.name = "panda_mdh";
  t.convention = DhConvention::modified;
  const double a[] = {0, 0, 0, 0.0825, -0.0825, 0, 0.088};
  const double d[] = {0.333, 0, 0.316, 0, 0.384, 0, 0};
  const double alpha[] = {0, -pi / 2, pi / 2, pi / 2, -pi / 2, pi / 2, pi / 2};
  const double lo[] = {-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973};
  const double hi[] = {2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973};
  for (int i = 0; i < 7; ++i) {
    t.rows.push_back(DhRow{"", JointType::revolute, a[i], alpha[i], d[i], 0.0, lo[i], hi[i]});
  }
  t.T_last_tool.translation() = Eigen::Vector3d(0, 0, 0.107);
  return make_dh_model(t);
}

/// The UR5 with joints 1, 4 and 6 continuous (no limits).
Model ur5_continuous() {
  DhTable t = ur5_dh_table();
  for (int i : {0, 3, 5}) t.rows[static_cast<size_t>(i)].type = JointType::continuous;
  return make_dh_model(t);
}

/// The UR5 without its last joint (5 DoF): a rotation about the tool z axis is out of reach.
Model ur5_five_dof() {
  DhTable t = ur5_dh_table();
  const DhRow last = t.rows.back();
  t.rows.pop_back();
  t.T_last_tool = dh_link_transform(DhConvention::standard, last, 0.0) * t.T_last_tool;
  return make_dh_model(t);
}

Eigen::Isometry3d translation(double x, double y, double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

/// A 6-DoF arm whose tool roll joint mimics the wrist: roll = 0.5 * wrist + 0.1, roll in [-1, 1].
/// A branch off the chain carries an independent gripper slide.
Model mimic_arm() {
  ModelBuilder b("mimic_arm", "base");
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                        z = Eigen::Vector3d::UnitZ();
  b.add_joint("pan", JointType::revolute, "base", "l1", translation(0, 0, 0.3), z, -3, 3)
      .add_joint("lift", JointType::revolute, "l1", "l2", translation(0, 0.1, 0), y, -2, 2)
      .add_joint("elbow", JointType::revolute, "l2", "l3", translation(0, 0, 0.4), y, -2.5, 2.5)
      .add_joint("wrist", JointType::revolute, "l3", "l4", translation(0, 0, 0.35), y, -3, 3)
      .add_joint("twist", JointType::revolute, "l4", "l5", translation(0, 0, 0.1), z, -3, 3)
      .add_joint("flex", JointType::revolute, "l5", "l6", translation(0, 0, 0.08), y, -3, 3)
      .add_joint("roll", JointType::revolute, "l6", "tool", translation(0, 0, 0.06), x, -1, 1)
      .add_joint("slide", JointType::prismatic, "l6", "finger", translation(0, 0.02, 0), y, 0, 0.04)
      .set_mimic("roll", "wrist", 0.5, 0.1);
  return std::move(b).build();
}

/// Solves FK(q) of `count` random in-limit configurations and checks each answer with armkin FK:
/// solved, within 1e-5 m and 1e-5 rad, every joint within its limits.
void expect_round_trips(const Model& model, int tip, int count, std::uint64_t seed,
                        const NumericIkOptions& options = test_options()) {
  NumericIk ik(model, tip, options);
  std::mt19937_64 rng(seed);
  for (int t = 0; t < count; ++t) {
    const Eigen::VectorXd q = random_configuration(model, rng);
    const Eigen::Isometry3d T = tip_pose(model, tip, q);
    const IkResult r = ik.solve(IkTarget::pose(T));
    ASSERT_TRUE(r.ok()) << model.name() << " target " << t << ": " << r.message;
    const IkSolution& s = r.solutions.front();
    EXPECT_TRUE(s.valid);
    EXPECT_TRUE(within_limits(model, s.q)) << model.name() << " target " << t;
    const Eigen::Isometry3d T_s = tip_pose(model, tip, s.q);
    EXPECT_LE((T_s.translation() - T.translation()).norm(), 1e-5) << model.name();
    EXPECT_LE(rotation_distance(T_s.linear(), T.linear()), 1e-5) << model.name();
    EXPECT_NEAR(s.position_error, (T_s.translation() - T.translation()).norm(), 1e-12);
  }
}

TEST(NumericIk, RoundTripsOnSixDofRedundantAndPrismaticChains) {
  const Model ur5 = make_dh_model(ur5_dh_table());
  expect_round_trips(ur5, ur5.tool_frame(), 40, testing::test_seed());
  const Model panda = panda_mdh();
  expect_round_trips(panda, panda.tool_frame(), 40, testing::test_seed() + 1);
  const Model stanford = make_dh_model(stanford_arm_dh_table());
  expect_round_trips(stanford, stanford.tool_frame(), 40, testing::test_seed() + 2);
}

TEST(NumericIk, ContinuousJointsComeBackWrapped) {
  const Model model = ur5_continuous();
  expect_round_trips(model, model.tool_frame(), 30, testing::test_seed());
  NumericIk ik(model, model.tool_frame(), test_options());
  // A seed turned by whole turns: the answer is wrapped into (-pi, pi] for continuous joints.
  Eigen::VectorXd q(6);
  q << 0.3, -1.0, 1.2, -0.7, 0.9, 2.0;
  const Eigen::Isometry3d T = tip_pose(model, model.tool_frame(), q);
  Eigen::VectorXd seed = q;
  seed[0] += 4 * pi;
  seed[5] -= 6 * pi;
  const IkResult r = ik.solve(IkTarget::pose(T), &seed);
  ASSERT_TRUE(r.ok()) << r.message;
  for (int i : {0, 3, 5}) {
    EXPECT_GT(r.solutions.front().q[i], -pi);
    EXPECT_LE(r.solutions.front().q[i], pi);
    EXPECT_TRUE(ik.chain().wraps(i));
  }
  EXPECT_FALSE(ik.chain().wraps(1));
  EXPECT_NEAR(r.solutions.front().q[0], 0.3, 1e-6);
  EXPECT_NEAR(r.solutions.front().q[5], 2.0, 1e-6);
}

TEST(NumericIk, MimicJointFollowsItsSourceWithinItsLimits) {
  const Model model = mimic_arm();
  const int tip = model.frame_index("tool");
  NumericIk ik(model, tip, test_options());
  ASSERT_EQ(ik.chain().variables(), 6);  // the slide is off the chain
  // roll = 0.5 wrist + 0.1 in [-1, 1] bounds wrist to [-2.2, 1.8].
  EXPECT_DOUBLE_EQ(ik.chain().lower()[3], -2.2);
  EXPECT_DOUBLE_EQ(ik.chain().upper()[3], 1.8);
  std::mt19937_64 rng(testing::test_seed());
  Data data(model);
  const int roll = model.joint_index("roll");
  int tried = 0;
  while (tried < 30) {
    Eigen::VectorXd q = random_configuration(model, rng);
    forward_kinematics(model, data, q);
    if (std::abs(data.joint_values[roll]) > 1.0) continue;  // keep targets with roll in limits
    ++tried;
    const Eigen::Isometry3d T = data.T_root_frame[static_cast<size_t>(tip)];
    Eigen::VectorXd seed = ik.default_seed();
    seed[6] = 0.03;  // the off-chain slide keeps its seed value
    const IkResult r = ik.solve(IkTarget::pose(T), &seed);
    ASSERT_TRUE(r.ok()) << r.message;
    const Eigen::VectorXd& qs = r.solutions.front().q;
    EXPECT_EQ(qs[6], 0.03);
    forward_kinematics(model, data, qs);
    EXPECT_LE(std::abs(data.joint_values[roll]), 1.0 + 1e-12);
    EXPECT_LE((data.T_root_frame[static_cast<size_t>(tip)].translation() - T.translation()).norm(),
              1e-5);
  }
}

TEST(NumericIk, RoundTripsOnEveryUrdfChain) {
  for (const auto& c : testing::urdf_chain_cases()) {
    SCOPED_TRACE(c.file + " " + c.base + " -> " + c.tip);
    const Model model = load_urdf_file(testing::robot_file(c.file), {c.base, c.tip});
    expect_round_trips(model, model.tool_frame(), testing::test_count(8), testing::test_seed());
  }
}

TEST(NumericIk, LimitsAreRespectedInsideTheSolver) {
  // Planar 2R, links 1 m, elbow limited to [0.1, 2.5]: of the two mirror solutions only the one
  // with a positive elbow is allowed, also from a seed near the other one.
  DhTable t = planar_dh_table("two_link", {1.0, 1.0});
  t.rows[1].lower = 0.1;
  t.rows[1].upper = 2.5;
  const Model model = make_dh_model(t);
  NumericIk ik(model, model.tool_frame(), test_options());
  const Eigen::Vector2d q(0.4, 1.2);
  const Eigen::Isometry3d T = tip_pose(model, model.tool_frame(), q);
  const Eigen::VectorXd mirror = Eigen::Vector2d(1.6, -1.2);  // outside: projected to the bound
  for (const Eigen::VectorXd* seed : {static_cast<const Eigen::VectorXd*>(nullptr), &mirror}) {
    const IkResult r = ik.solve(IkTarget::position(T.translation()), seed);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_NEAR((r.solutions.front().q - q).norm(), 0.0, 1e-6);
  }
  // Near full stretch both solutions need |elbow| < 0.1: no solution, and the best approach
  // found stays inside the limits.
  const Eigen::Isometry3d T_out = tip_pose(model, model.tool_frame(), Eigen::Vector2d(0.2, 0.05));
  const IkResult r = ik.solve(IkTarget::position(T_out.translation()));
  EXPECT_EQ(r.status, IkStatus::not_converged);
  ASSERT_EQ(r.solutions.size(), 1u);
  EXPECT_TRUE(r.solutions.front().valid);
  EXPECT_GE(r.solutions.front().q[1], 0.1);
  EXPECT_GT(r.solutions.front().position_error, 1e-5);
  EXPECT_FALSE(r.message.empty());
}

TEST(NumericIk, SameInputsGiveBitIdenticalResults) {
  const Model model = make_dh_model(ur5_dh_table());
  NumericIk a(model, model.tool_frame(), test_options());
  NumericIk b(model, model.tool_frame(), test_options());
  std::mt19937_64 rng(testing::test_seed());
  int with_restarts = 0;
  for (int t = 0; t < 40; ++t) {
    const Eigen::Isometry3d T =
        tip_pose(model, model.tool_frame(), random_configuration(model, rng));
    const IkResult r1 = a.solve(IkTarget::pose(T));
    const IkResult r2 = a.solve(IkTarget::pose(T));  // same solver again
    const IkResult r3 = b.solve(IkTarget::pose(T));  // a fresh one
    for (const IkResult* r : {&r2, &r3}) {
      ASSERT_EQ(r->status, r1.status);
      ASSERT_EQ(r->solutions.size(), r1.solutions.size());
      EXPECT_EQ(r->iterations, r1.iterations);
      EXPECT_EQ(r->restarts, r1.restarts);
      EXPECT_EQ(std::memcmp(r->solutions.front().q.data(), r1.solutions.front().q.data(),
                            sizeof(double) * 6),
                0);
    }
    with_restarts += r1.restarts > 0;
  }
  EXPECT_GT(with_restarts, 0);  // the seeded restarts were exercised
  // Another RNG seed changes the restarts, never the first attempt from the same start.
  NumericIkOptions other = test_options();
  other.rng_seed = 7;
  NumericIk c(model, model.tool_frame(), other);
  const Eigen::Isometry3d T =
      tip_pose(model, model.tool_frame(), Eigen::VectorXd::Constant(6, 0.4));
  const Eigen::VectorXd seed = Eigen::VectorXd::Constant(6, 0.35);
  const IkResult r1 = a.solve(IkTarget::pose(T), &seed);
  const IkResult r2 = c.solve(IkTarget::pose(T), &seed);
  ASSERT_TRUE(r1.ok() && r2.ok());
  EXPECT_EQ(r1.restarts, 0);
  EXPECT_EQ(r1.solutions.front().q, r2.solutions.front().q);
}

TEST(NumericIk, PositionOnlyTargets) {
  const Model model = panda_mdh();
  NumericIk ik(model, model.tool_frame(), test_options());
  std::mt19937_64 rng(testing::test_seed());
  for (int t = 0; t < 20; ++t) {
    const Eigen::Vector3d p =
        tip_pose(model, model.tool_frame(), random_configuration(model, rng)).translation();
    const IkResult r = ik.solve(IkTarget::position(p));
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(r.solutions.front().orientation_error, 0.0);
    EXPECT_LE((tip_pose(model, model.tool_frame(), r.solutions.front().q).translation() - p).norm(),
              1e-5);
  }
}

TEST(NumericIk, WeightsFreeAnAxisOfTheTargetFrame) {
  // The 5-DoF arm cannot turn its tool about the tool z axis: the full pose is out of reach, the
  // pose with rz free is reached, with the tool z axis on the target's.
  const Model model = ur5_five_dof();
  NumericIk ik(model, model.tool_frame(), test_options());
  Eigen::VectorXd q(5);
  q << 0.3, -1.1, 1.4, -0.6, 0.8;
  Eigen::Isometry3d T = tip_pose(model, model.tool_frame(), q);
  T.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  IkTarget target = IkTarget::pose(T);
  NumericIkOptions few = test_options();
  few.max_iterations = 300;
  NumericIk ik_few(model, model.tool_frame(), few);
  EXPECT_EQ(ik_few.solve(target).status, IkStatus::not_converged);
  target.weights << 1, 1, 1, 1, 1, 0;
  const IkResult r = ik.solve(target);
  ASSERT_TRUE(r.ok()) << r.message;
  const Eigen::Isometry3d T_s = tip_pose(model, model.tool_frame(), r.solutions.front().q);
  EXPECT_LE((T_s.translation() - T.translation()).norm(), 1e-5);
  EXPECT_LE(std::acos(std::min(1.0, T_s.linear().col(2).dot(T.linear().col(2)))), 1e-5);
  EXPECT_GT(rotation_distance(T_s.linear(), T.linear()), 1e-3);  // the free turn stays
  // Weights other than 0 and 1 only reweigh a reachable target.
  IkTarget weighted = IkTarget::pose(tip_pose(model, model.tool_frame(), q));
  weighted.weights << 2, 0.5, 1, 0.1, 3, 1;
  EXPECT_TRUE(ik.solve(weighted).ok());
}

TEST(NumericIk, UnreachablePositionBeyondTheReachBound) {
  // Planar 2R with links 1 m and 1 m: reach 2 m around the first joint.
  const Model two = make_dh_model(planar_dh_table("two_link", {1.0, 1.0}));
  NumericIk ik2(two, two.tool_frame(), test_options());
  EXPECT_DOUBLE_EQ(ik2.chain().reach_radius(), 2.0);
  EXPECT_EQ(ik2.chain().reach_centre(), Eigen::Vector3d::Zero());
  const IkResult r2 = ik2.solve(IkTarget::position(Eigen::Vector3d(2.5, 0, 0)));
  EXPECT_EQ(r2.status, IkStatus::unreachable);
  EXPECT_NEAR(r2.distance_outside, 0.5, 1e-12);
  ASSERT_EQ(r2.solutions.size(), 1u);
  EXPECT_NEAR(r2.solutions.front().position_error, 0.5, 1e-6);  // stretched towards it
  // The bound holds on every chain: FK never leaves it; a target beyond it is unreachable.
  const Model stanford = make_dh_model(stanford_arm_dh_table());
  NumericIk ik(stanford, stanford.tool_frame(), test_options());
  std::mt19937_64 rng(testing::test_seed());
  for (int t = 0; t < 200; ++t) {
    const Eigen::Vector3d p =
        tip_pose(stanford, stanford.tool_frame(), random_configuration(stanford, rng))
            .translation();
    EXPECT_LE((p - ik.chain().reach_centre()).norm(), ik.chain().reach_radius());
  }
  const Eigen::Vector3d far =
      ik.chain().reach_centre() + Eigen::Vector3d(0, 0, ik.chain().reach_radius() + 0.1);
  const IkResult r = ik.solve(IkTarget::position(far));
  EXPECT_EQ(r.status, IkStatus::unreachable);
  EXPECT_NEAR(r.distance_outside, 0.1, 1e-9);
  EXPECT_TRUE(r.solutions.front().valid);
  EXPECT_FALSE(r.ok());
}

TEST(NumericIk, InvalidInputIsAStatusOrAnError) {
  const Model model = make_dh_model(ur5_dh_table());
  NumericIk ik(model, model.tool_frame(), test_options());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Eigen::Isometry3d T = tip_pose(model, model.tool_frame(), Eigen::VectorXd::Constant(6, 0.5));
  Eigen::Isometry3d bad = T;
  bad.translation().x() = nan;
  EXPECT_EQ(ik.solve(IkTarget::pose(bad)).status, IkStatus::invalid_input);
  EXPECT_EQ(ik.solve(IkTarget::position(Eigen::Vector3d(nan, 0, 0))).status,
            IkStatus::invalid_input);
  bad = T;
  bad.linear() *= 2.0;
  EXPECT_EQ(ik.solve(IkTarget::pose(bad)).status, IkStatus::invalid_input);
  IkTarget w = IkTarget::pose(T);
  w.weights[2] = -1;
  EXPECT_EQ(ik.solve(w).status, IkStatus::invalid_input);
  w.weights.setZero();
  EXPECT_EQ(ik.solve(w).status, IkStatus::invalid_input);
  w.weights.setConstant(kInf);
  EXPECT_EQ(ik.solve(w).status, IkStatus::invalid_input);
  Eigen::VectorXd seed = Eigen::VectorXd::Zero(6);
  seed[2] = nan;
  const IkResult r = ik.solve(IkTarget::pose(T), &seed);
  EXPECT_EQ(r.status, IkStatus::invalid_input);
  EXPECT_NE(r.message.find("joint3"), std::string::npos) << r.message;
  EXPECT_TRUE(r.solutions.empty());
  const Eigen::VectorXd short_seed = Eigen::VectorXd::Zero(5);
  EXPECT_THROW((void)ik.solve(IkTarget::pose(T), &short_seed), Error);
  EXPECT_THROW(NumericIk(model, -1), Error);
  EXPECT_THROW(NumericIk(model, 0), Error);  // the root: no moving joint
  NumericIkOptions o;
  o.max_iterations = 0;
  EXPECT_THROW(NumericIk(model, model.tool_frame(), o), Error);
  o = {};
  o.position_tolerance = -1;
  EXPECT_THROW(NumericIk(model, model.tool_frame(), o), Error);
}

TEST(NumericIk, AllSolutionsAreDistinctInLimitsAndClosestFirst) {
  const Model model = make_dh_model(ur5_dh_table());
  NumericIkOptions o = test_options();
  o.all_solutions = true;
  o.max_iterations = 3000;
  NumericIk ik(model, model.tool_frame(), o);
  Eigen::VectorXd q(6);
  q << 0.4, -1.2, 1.5, -0.9, 1.1, 0.6;
  const Eigen::Isometry3d T = tip_pose(model, model.tool_frame(), q);
  const Eigen::VectorXd seed = q + Eigen::VectorXd::Constant(6, 0.05);
  const IkResult r = ik.solve(IkTarget::pose(T), &seed);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_GE(r.solutions.size(), 4u);  // a UR5 pose has 8 branches, more with +-2 pi
  EXPECT_NEAR((r.solutions.front().q - q).norm(), 0.0, 1e-6);  // the seed's branch first
  double previous = 0.0;
  for (size_t i = 0; i < r.solutions.size(); ++i) {
    const IkSolution& s = r.solutions[i];
    EXPECT_TRUE(s.valid && within_limits(model, s.q));
    const Eigen::Isometry3d T_s = tip_pose(model, model.tool_frame(), s.q);
    EXPECT_LE((T_s.translation() - T.translation()).norm(), 1e-5);
    EXPECT_LE(rotation_distance(T_s.linear(), T.linear()), 1e-5);
    const double to_seed = (s.q - seed).cwiseAbs().maxCoeff();
    EXPECT_GE(to_seed, previous);
    previous = to_seed;
    for (size_t j = 0; j < i; ++j) {
      EXPECT_GT((s.q - r.solutions[j].q).cwiseAbs().maxCoeff(), o.distinct_distance);
    }
  }
}

TEST(NumericIk, BudgetsAreRespected) {
  const Model model = ur5_five_dof();
  Eigen::Isometry3d T = tip_pose(model, model.tool_frame(), Eigen::VectorXd::Constant(5, 0.5));
  T.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));  // out of reach for 5 DoF
  NumericIkOptions o = test_options();
  o.max_iterations = 37;
  IkResult r = NumericIk(model, model.tool_frame(), o).solve(IkTarget::pose(T));
  EXPECT_EQ(r.status, IkStatus::not_converged);
  EXPECT_EQ(r.iterations, 37);
  o = test_options();
  o.max_iterations = std::numeric_limits<int>::max();
  o.max_restarts = 3;
  r = NumericIk(model, model.tool_frame(), o).solve(IkTarget::pose(T));
  EXPECT_EQ(r.restarts, 3);
  o.max_restarts = std::numeric_limits<int>::max();
  o.max_time_s = 2e-3;
  const auto t0 = std::chrono::steady_clock::now();
  r = NumericIk(model, model.tool_frame(), o).solve(IkTarget::pose(T));
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, IkStatus::not_converged);
  EXPECT_NE(r.message.find("time cap"), std::string::npos) << r.message;
  EXPECT_LT(wall_s, 1.0);  // stopped by the CPU-time cap, far below the other budgets
  EXPECT_GT(r.restarts, 0);
}

TEST(NumericIk, SeedIsTheFirstStart) {
  const Model model = panda_mdh();
  NumericIk ik(model, model.tool_frame(), test_options());
  Eigen::VectorXd q(7);
  q << 0.1, 0.5, -0.3, -1.8, 0.2, 1.9, 0.4;
  const IkResult r = ik.solve(IkTarget::pose(tip_pose(model, model.tool_frame(), q)), &q);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.iterations, 1);  // converged at the seed: one evaluation
  EXPECT_EQ(r.restarts, 0);
  EXPECT_NEAR((r.solutions.front().q - q).norm(), 0.0, 1e-12);
}

TEST(NumericIk, IterationsDoNotAllocate) {
  if (!testing::counts_allocations()) GTEST_SKIP() << "allocations are not counted in this build";
  // The same out-of-reach target with 20 and 2000 iterations: the allocation count of a solve
  // does not grow with its iterations. Both the 6/7 and the dynamic-size kernels.
  for (const Model& model : {ur5_five_dof(), panda_mdh()}) {
    const int n = model.dof();
    Eigen::Isometry3d T = tip_pose(model, model.tool_frame(), Eigen::VectorXd::Constant(n, 0.5));
    T.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));  // out of reach for 5 DoF
    IkTarget target = IkTarget::pose(T);
    if (n == 7) {
      // The line x = y = 5 m is far beyond the Panda's reach; with z free no reach test applies.
      target = IkTarget::pose(translation(5.0, 5.0, 0.0));
      target.weights << 1, 1, 0, 1, 1, 1;
    }
    long counts[2] = {0, 0};
    int iterations[2] = {0, 0};
    const int budgets[2] = {20, 2000};
    for (int k = 0; k < 2; ++k) {
      NumericIkOptions o = test_options();
      o.max_iterations = budgets[k];
      NumericIk ik(model, model.tool_frame(), o);
      const long before = testing::thread_allocations();
      const IkResult r = ik.solve(target);
      counts[k] = testing::thread_allocations() - before;
      iterations[k] = r.iterations;
      EXPECT_EQ(r.status, IkStatus::not_converged) << model.name();
    }
    EXPECT_EQ(iterations[1], 2000) << model.name();
    EXPECT_EQ(counts[0], counts[1]) << model.name();
  }
}

}  // namespace
}  // namespace armkin
