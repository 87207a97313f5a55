// The geometric Jacobian against central finite differences of FK, for every built-in robot and
// every URDF chain of data/robots, at seeded random in-limit configurations (ARMKIN_TEST_SEED,
// ARMKIN_TEST_COUNT), every frame of each model.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "armkin/io/urdf.hpp"
#include "armkin/jacobian.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/robots/registry.hpp"
#include "robot_catalog.hpp"

namespace armkin {
namespace {

using testing::random_configuration;

constexpr double kStep = 1e-6;       // rad or m
constexpr double kTolerance = 2e-8;  // m/s or rad/s per unit joint speed

// Rotation vector w with exp([w]) = R.
Eigen::Vector3d log_rotation(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

// Central differences of FK for every frame: column i of frame f is [dp/dq_i; w_i] with w_i from
// the log of R(q + h e_i) R(q - h e_i)^T (rotation in the root frame).
std::vector<Jacobian> finite_difference_jacobians(const Model& model, const Eigen::VectorXd& q) {
  const size_t frames = model.frames().size();
  std::vector<Jacobian> J(frames, Jacobian::Zero(6, model.dof()));
  Data plus(model);
  Data minus(model);
  for (int i = 0; i < model.dof(); ++i) {
    Eigen::VectorXd qp = q;
    Eigen::VectorXd qm = q;
    qp[i] += kStep;
    qm[i] -= kStep;
    forward_kinematics(model, plus, qp);
    forward_kinematics(model, minus, qm);
    for (size_t f = 0; f < frames; ++f) {
      const auto& Tp = plus.T_root_frame[f];
      const auto& Tm = minus.T_root_frame[f];
      J[f].col(i).head<3>() = (Tp.translation() - Tm.translation()) / (2 * kStep);
      J[f].col(i).tail<3>() = log_rotation(Tp.linear() * Tm.linear().transpose()) / (2 * kStep);
    }
  }
  return J;
}

// Largest |J - J_fd| over every frame and configuration; also checks the local-frame Jacobian.
double worst_jacobian_error(const Model& model, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Data data(model);
  Jacobian J(6, model.dof());
  Jacobian J_local(6, model.dof());
  double worst = 0.0;
  for (int n = 0; n < count; ++n) {
    const Eigen::VectorXd q = random_configuration(model, rng);
    const auto J_fd = finite_difference_jacobians(model, q);
    forward_kinematics(model, data, q);
    for (size_t f = 0; f < model.frames().size(); ++f) {
      frame_jacobian(model, data, static_cast<int>(f), JacobianFrame::root, J);
      worst = std::max(worst, (J - J_fd[f]).cwiseAbs().maxCoeff());
      frame_jacobian(model, data, static_cast<int>(f), JacobianFrame::local, J_local);
      const Eigen::Matrix3d R = data.T_root_frame[f].linear();
      Jacobian rotated(6, model.dof());
      rotated.topRows<3>() = R * J_local.topRows<3>();
      rotated.bottomRows<3>() = R * J_local.bottomRows<3>();
      worst = std::max(worst, (rotated - J).cwiseAbs().maxCoeff());
    }
  }
  return worst;
}

TEST(Jacobian, MatchesFiniteDifferencesForEveryBuiltinRobot) {
  const int count = testing::test_count(200);
  for (const auto& robot : builtin_robots()) {
    const Model model = robot.build({});
    const double worst = worst_jacobian_error(model, count, testing::test_seed());
    EXPECT_LT(worst, kTolerance) << robot.name;
    std::cout << fmt::format("[jacobian fd] {:<14} dof {} max |J - J_fd| = {:.2e}\n", robot.name,
                             model.dof(), worst);
  }
}

TEST(Jacobian, MatchesFiniteDifferencesForEveryUrdfChain) {
  const int count = testing::test_count(200);
  for (const auto& c : testing::urdf_chain_cases()) {
    const Model model = load_urdf_file(testing::robot_file(c.file), {c.base, c.tip});
    const double worst = worst_jacobian_error(model, count, testing::test_seed());
    EXPECT_LT(worst, kTolerance) << c.file << " " << c.base << " -> " << c.tip;
    std::cout << fmt::format("[jacobian fd] {:<24} {} -> {} dof {} max |J - J_fd| = {:.2e}\n",
                             c.file, c.base, c.tip, model.dof(), worst);
  }
}

TEST(Jacobian, MimicJointsAddToTheirSourceColumn) {
  // j2 follows j1 with multiplier -2; j3 (prismatic, tilted axis) follows j1 with 0.5.
  const char* xml = R"(<robot name='mimic'>
    <link name='a'/><link name='b'/><link name='c'/><link name='d'/><link name='e'/>
    <joint name='j1' type='revolute'><parent link='a'/><child link='b'/>
      <origin xyz='0 0 0.2' rpy='0.3 0 0'/><axis xyz='0 1 0'/>
      <limit lower='-2' upper='2' effort='1' velocity='1'/></joint>
    <joint name='j2' type='revolute'><parent link='b'/><child link='c'/>
      <origin xyz='0.3 0 0' rpy='0 0 0.4'/><axis xyz='0 0 1'/>
      <limit lower='-5' upper='5' effort='1' velocity='1'/>
      <mimic joint='j1' multiplier='-2' offset='0.1'/></joint>
    <joint name='j3' type='prismatic'><parent link='c'/><child link='d'/>
      <origin xyz='0.2 0.1 0' rpy='0 0.2 0'/><axis xyz='1 0 1'/>
      <limit lower='-1' upper='1' effort='1' velocity='1'/>
      <mimic joint='j1' multiplier='0.5'/></joint>
    <joint name='j4' type='continuous'><parent link='d'/><child link='e'/>
      <origin xyz='0 0 0.1'/><axis xyz='1 0 0'/></joint>
  </robot>)";
  const Model model = load_urdf_string(xml, {"a", "e"});
  ASSERT_EQ(model.dof(), 2);
  EXPECT_LT(worst_jacobian_error(model, testing::test_count(200), testing::test_seed()),
            kTolerance);
}

}  // namespace
}  // namespace armkin
