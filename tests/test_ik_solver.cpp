// IkSolver, the one front door of IK: which solver it picks, its single, all-solutions and batch
// entry points (the one-target answers, bit for bit, for 1, 2 and 7 threads), seeds and errors.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "armkin/data.hpp"
#include "armkin/error.hpp"
#include "armkin/ik/rrp_batch.hpp"
#include "armkin/ik/solver.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/robots/dh_arms.hpp"
#include "armkin/robots/rrp.hpp"
#include "robot_catalog.hpp"

namespace armkin {
namespace {

using testing::error_of;
using testing::random_configuration;
using testing::robot_file;

Model ur5() {
  return load_urdf_file(robot_file("ur5.urdf"), {.base = "", .tip = "tool0"});
}

std::vector<BatchOptions> thread_counts() {
  std::vector<BatchOptions> out;
  for (int threads : {1, 2, 7}) out.push_back(BatchOptions{threads, 1});
  return out;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

TEST(IkSolverBatch, NumericResultsAreTheOneTargetAnswersForAnyThreadCount) {
  const Model model = ur5();
  const int tool = model.tool_frame();
  std::mt19937_64 rng(11);
  std::vector<IkTarget> targets;
  Data data(model);
  for (int i = 0; i < 60; ++i) {
    forward_kinematics(model, data, random_configuration(model, rng));
    targets.push_back(IkTarget::pose(data.T_root_frame[static_cast<size_t>(tool)]));
  }
  targets.push_back(IkTarget::position(Eigen::Vector3d(0.3, 0.2, 0.4)));
  targets.push_back(IkTarget::position(Eigen::Vector3d(5.0, 0.0, 0.0)));  // unreachable
  // No time cap: the answers must not depend on how busy the machine is.
  NumericIkOptions ik_options;
  ik_options.max_time_s = std::numeric_limits<double>::infinity();
  NumericIk one(model, tool, ik_options);
  const std::size_t n = targets.size(), dof = 6;
  std::vector<double> q_expected(n * dof, 0.0);
  std::vector<IkStatus> status_expected(n);
  for (std::size_t i = 0; i < n; ++i) {
    const IkResult r = one.solve(targets[i]);
    status_expected[i] = r.status;
    if (!r.solutions.empty()) {
      for (std::size_t j = 0; j < dof; ++j) q_expected[i * dof + j] = r.solutions.front().q[j];
    }
  }
  EXPECT_EQ(status_expected.back(), IkStatus::unreachable);
  IkSolverOptions solver_options;
  solver_options.choice = IkSolverChoice::numeric;  // the UR5 has a closed form too
  solver_options.numeric = ik_options;
  IkSolver batch(model, tool, solver_options);
  EXPECT_EQ(batch.rrp(), nullptr);
  EXPECT_EQ(batch.method(), IkMethod::numeric);
  for (const BatchOptions& options : thread_counts()) {
    std::vector<double> q(n * dof, -1.0);
    std::vector<IkStatus> status(n);
    batch.solve(targets, q, status, options);
    EXPECT_TRUE(same_bits(q, q_expected)) << options.threads << " threads";
    EXPECT_EQ(status, status_expected) << options.threads << " threads";
    std::vector<IkResult> results(n);
    batch.solve(targets, results, options);
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(results[i].status, status_expected[i]);
      if (!results[i].solutions.empty()) {
        EXPECT_TRUE(std::memcmp(results[i].solutions.front().q.data(), &q_expected[i * dof],
                                dof * sizeof(double)) == 0);
      }
    }
  }
  const std::vector<double> short_seed(3, 0.0);
  std::vector<double> q(n * dof);
  std::vector<IkStatus> status(n);
  EXPECT_NE(error_of([&] {
              batch.solve(targets, q, status, {}, short_seed);
            }).find("one seed of 6 joint values"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              batch.solve(targets, std::span<double>(q).first(6), status);
            }).find("joint values (row-major)"),
            std::string::npos);
}

TEST(IkSolverBatch, RrpArmUsesTheClosedFormForPositionsAndPoses) {
  const RrpParameters p;
  const Model model = make_rrp_model(p);
  const int tool = model.tool_frame();
  IkSolver batch(model, tool);
  ASSERT_NE(batch.rrp(), nullptr);
  const RrpIk ik(p);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.7, 0.7);
  std::vector<IkTarget> targets;
  Data data(model);
  for (int i = 0; i < 3000; ++i) targets.push_back(IkTarget::position({u(rng), u(rng), u(rng)}));
  targets.push_back(IkTarget::position({0.0, 0.0, 0.31 + 0.45}));  // on the base axis: singular
  for (int i = 0; i < 50; ++i) {
    forward_kinematics(model, data, random_configuration(model, rng));
    Eigen::Isometry3d T = data.T_root_frame[static_cast<size_t>(tool)];
    targets.push_back(IkTarget::pose(T));
    T.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()) * T.linear();
    targets.push_back(IkTarget::pose(T));  // an orientation this arm cannot take there
  }
  const Eigen::VectorXd seed = Eigen::Vector3d(0.5, 0.1, 0.1);
  const std::span<const double> seeds(seed.data(), 3);
  std::vector<IkResult> reference(targets.size());
  for (const BatchOptions& options : thread_counts()) {
    std::vector<IkResult> results(targets.size());
    batch.solve(targets, results, options, seeds);
    for (std::size_t i = 0; i < targets.size(); ++i) {
      const IkTarget& t = targets[i];
      const IkResult expected =
          t.position_only
              ? ik.solve(t.T_root_tip.translation(), Eigen::Vector3d(seed))
              : rrp_pose_ik(ik, model, data, tool, t.T_root_tip, Eigen::Vector3d(seed), 1e-5);
      ASSERT_EQ(results[i].status, expected.status) << i;
      ASSERT_EQ(results[i].solutions.size(), expected.solutions.size()) << i;
      for (std::size_t s = 0; s < expected.solutions.size(); ++s) {
        ASSERT_TRUE(results[i].solutions[s].q == expected.solutions[s].q) << i;
        ASSERT_EQ(results[i].solutions[s].valid, expected.solutions[s].valid) << i;
      }
      EXPECT_EQ(results[i].message, expected.message);
    }
  }
  std::vector<IkResult> results(targets.size());
  batch.solve(targets, results, {2, 1}, seeds);
  int unreachable_poses = 0, singular = 0;
  for (const IkResult& r : results) {
    unreachable_poses += r.status == IkStatus::unreachable && !r.solutions.empty();
    singular += r.status == IkStatus::singular;
  }
  EXPECT_EQ(unreachable_poses, 50);
  EXPECT_GE(singular, 1);
}

}  // namespace
}  // namespace armkin
