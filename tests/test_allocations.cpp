// The hot paths allocate nothing once their workspace exists: forward kinematics, Jacobians and
// relative poses on chains of every joint kind. Also home of the allocation counter
// (alloc_counter.hpp) that other tests use.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "alloc_counter.hpp"
#include "armkin/dynamics/algorithms.hpp"
#include "armkin/ik/numeric.hpp"
#include "armkin/ik/rrp.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/jacobian.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/robots/registry.hpp"
#include "armkin/robots/rrp.hpp"
#include "robot_catalog.hpp"
#include "sanitized.hpp"

#if defined(__GLIBC__) && !defined(ARMKIN_SANITIZED)
#define ARMKIN_COUNT_ALLOCATIONS 1
#endif

namespace {
thread_local long t_allocations = 0;
}

#if defined(ARMKIN_COUNT_ALLOCATIONS)
// glibc's own entry points: every C and C++ allocation of the process passes through one of the
// interposed functions below, which count and forward.
extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t count, size_t size);
void* __libc_realloc(void* p, size_t size);
void* __libc_memalign(size_t alignment, size_t size);

void* malloc(size_t size) noexcept {
  ++t_allocations;
  return __libc_malloc(size);
}
void* calloc(size_t count, size_t size) noexcept {
  ++t_allocations;
  return __libc_calloc(count, size);
}
void* realloc(void* p, size_t size) noexcept {
  ++t_allocations;
  return __libc_realloc(p, size);
}
void* aligned_alloc(size_t alignment, size_t size) noexcept {
  ++t_allocations;
  return __libc_memalign(alignment, size);
}
void* memalign(size_t alignment, size_t size) noexcept {
  ++t_allocations;
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, size_t alignment, size_t size) noexcept {
  ++t_allocations;
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
}
#endif

namespace armkin::testing {

bool counts_allocations() {
#if defined(ARMKIN_COUNT_ALLOCATIONS)
  return true;
#else
  return false;
#endif
}

long thread_allocations() {
  return t_allocations;
}

}  // namespace armkin::testing

namespace armkin {
namespace {

/// Every built-in robot and every URDF chain of the tests: coordinate and general axes, rotated
/// and translation-only origins, prismatic, fixed and mimic joints.
std::vector<Model> test_models() {
  std::vector<Model> models;
  for (const BuiltinRobot& robot : builtin_robots()) models.push_back(robot.build({}));
  for (const testing::UrdfChainCase& c : testing::urdf_chain_cases()) {
    models.push_back(load_urdf_file(testing::robot_file(c.file), {c.base, c.tip}));
  }
  return models;
}

TEST(Allocations, KinematicsAllocateNothingAfterDataIsBuilt) {
  if (!testing::counts_allocations()) GTEST_SKIP() << "allocations are not counted in this build";
  for (const Model& model : test_models()) {
    Data data(model);
    Jacobian J(6, model.dof());
    std::mt19937_64 rng(7);
    std::vector<Eigen::VectorXd> qs;
    for (int k = 0; k < 16; ++k) qs.push_back(testing::random_configuration(model, rng));
    const int tool = model.tool_frame();
    const long before = testing::thread_allocations();
    double sink = 0.0;
    for (const Eigen::VectorXd& q : qs) {
      forward_kinematics(model, data, q);
      frame_jacobian(model, data, tool, JacobianFrame::root, J);
      sink += J(0, 0);
      frame_jacobian(model, data, tool, JacobianFrame::local, J);
      sink += J(5, 0) + relative_pose(data, 1, tool).translation().x();
    }
    EXPECT_EQ(testing::thread_allocations() - before, 0) << model.name();
    EXPECT_TRUE(std::isfinite(sink)) << model.name();
  }
}

// The dynamics algorithms on every test model with inertias (prismatic, fixed and mimic joints,
// merged links), with a tool wrench acting.
TEST(Allocations, DynamicsAllocateNothingAfterDataIsBuilt) {
  if (!testing::counts_allocations()) GTEST_SKIP() << "allocations are not counted in this build";
  int tested = 0;
  for (const Model& model : test_models()) {
    if (!model.has_inertias()) continue;
    DynamicsData data(model);
    data.wrench_tool_root << 1, 2, 3, 0.1, 0.2, 0.3;
    std::mt19937_64 rng(7);
    std::vector<Eigen::VectorXd> qs;
    for (int k = 0; k < 8; ++k) qs.push_back(testing::random_configuration(model, rng));
    const Eigen::VectorXd qd = Eigen::VectorXd::Constant(model.dof(), 0.3);
    // Forward dynamics needs a positive definite mass matrix (not every chain has one).
    bool fd = true;
    try {
      (void)forward_dynamics(model, data, qs[0], qd, qd);
    } catch (const Error&) {
      fd = false;
    }
    const long before = testing::thread_allocations();
    double sink = 0.0;
    for (const Eigen::VectorXd& q : qs) {
      sink += inverse_dynamics(model, data, q, qd, qd)[0];
      sink += gravity_torques(model, data, q)[0] + coriolis_torques(model, data, q, qd)[0];
      sink += mass_matrix(model, data, q)(0, 0) + potential_energy(model, data, q);
      sink += kinetic_energy(model, data, q, qd);
      if (fd) sink += forward_dynamics(model, data, q, qd, qd)[0];
    }
    EXPECT_EQ(testing::thread_allocations() - before, 0) << model.name();
    EXPECT_TRUE(std::isfinite(sink)) << model.name();
    ++tested;
  }
  EXPECT_GE(tested, 10);
}

TEST(Allocations, CounterSeesAllocations) {
  // The counter itself works: a vector of 1000 doubles is one allocation or more.
  if (!testing::counts_allocations()) GTEST_SKIP() << "allocations are not counted in this build";
  const long before = testing::thread_allocations();
  auto* volatile v = new std::vector<double>(1000, 1.0);
  EXPECT_GE(testing::thread_allocations() - before, 2);
  delete v;
}

// One IK solve allocates nothing once the solver and its result exist: NumericIk on the UR5 and
// the Panda, and the RRP closed form, each after one warm-up solve into the same IkResult. The
// counted solves agree bit for bit with solves into fresh results (the old overload).
TEST(Allocations, NumericIkSolveAllocatesNothingAfterWarmUp) {
  if (!testing::counts_allocations()) GTEST_SKIP() << "allocations are not counted in this build";
  const testing::UrdfChainCase chains[] = {{"ur5.urdf", "base_link", "tool0", 6},
                                           {"panda.urdf", "panda_link0", "panda_link8", 7}};
  for (const testing::UrdfChainCase& c : chains) {
    const Model model = load_urdf_file(testing::robot_file(c.file), {c.base, c.tip});
    ASSERT_EQ(model.dof(), c.dof) << c.file;
    NumericIkOptions options;
    options.max_iterations = 20000;
    options.max_time_s = std::numeric_limits<double>::infinity();  // results never depend on load
    NumericIk ik(model, model.tool_frame(), options);
    Data data(model);
    std::mt19937_64 rng(11);
    constexpr int kTargets = 20;
    std::vector<IkTarget> targets;
    for (int k = 0; k <= kTargets; ++k) {  // the first one is the warm-up
      forward_kinematics(model, data, testing::random_configuration(model, rng));
      targets.push_back(IkTarget::pose(data.T_root_frame[static_cast<size_t>(model.tool_frame())]));
    }
    IkResult result;
    ik.solve(targets[0], result);
    ASSERT_EQ(result.status, IkStatus::solved) << c.file;
    std::vector<long> allocations(kTargets, -1);
    std::vector<IkStatus> statuses(kTargets, IkStatus::invalid_input);
    Eigen::MatrixXd q(model.dof(), kTargets);
    for (int k = 0; k < kTargets; ++k) {
      const long before = testing::thread_allocations();
      ik.solve(targets[static_cast<size_t>(k + 1)], result);
      allocations[static_cast<size_t>(k)] = testing::thread_allocations() - before;
      statuses[static_cast<size_t>(k)] = result.status;
      q.col(k) = result.solutions.front().q;
    }
    for (int k = 0; k < kTargets; ++k) {
      EXPECT_EQ(statuses[static_cast<size_t>(k)], IkStatus::solved) << c.file << " target " << k;
      EXPECT_EQ(allocations[static_cast<size_t>(k)], 0) << c.file << " target " << k;
      const IkResult fresh = ik.solve(targets[static_cast<size_t>(k + 1)]);
      ASSERT_EQ(fresh.solutions.size(), 1u) << c.file;
      EXPECT_TRUE(fresh.solutions.front().q == q.col(k)) << c.file << " target " << k;
    }
  }
}

TEST(Allocations, RrpSolveAllocatesNothingAfterWarmUp) {
  if (!testing::counts_allocations()) GTEST_SKIP() << "allocations are not counted in this build";
  const Model model = make_builtin_robot("rrp");
  const RrpParameters parameters;  // the built-in arm's defaults
  const RrpIk ik(parameters);
  std::mt19937_64 rng(13);
  constexpr int kTargets = 20;
  std::vector<Eigen::Vector3d> targets;
  for (int k = 0; k <= kTargets; ++k) {  // the first one is the warm-up
    const Eigen::VectorXd q = testing::random_configuration(model, rng);
    targets.push_back(rrp_tool_position(parameters, q.head<3>()));
  }
  const Eigen::Vector3d seed(0.1, 0.2, 0.05);
  for (const bool seeded : {false, true}) {
    const std::optional<Eigen::Vector3d> s = seeded ? std::optional(seed) : std::nullopt;
    IkResult result;
    ik.solve(targets[0], result, s);
    ASSERT_EQ(result.status, IkStatus::solved);
    std::vector<long> allocations(kTargets, -1);
    std::vector<IkStatus> statuses(kTargets, IkStatus::invalid_input);
    std::vector<size_t> counts(kTargets, 0);
    Eigen::Matrix3Xd q(3, kTargets);
    for (int k = 0; k < kTargets; ++k) {
      const long before = testing::thread_allocations();
      ik.solve(targets[static_cast<size_t>(k + 1)], result, s);
      allocations[static_cast<size_t>(k)] = testing::thread_allocations() - before;
      statuses[static_cast<size_t>(k)] = result.status;
      counts[static_cast<size_t>(k)] = result.solutions.size();
      q.col(k) = result.solutions.front().q;
    }
    for (int k = 0; k < kTargets; ++k) {
      EXPECT_EQ(statuses[static_cast<size_t>(k)], IkStatus::solved) << "target " << k;
      EXPECT_EQ(allocations[static_cast<size_t>(k)], 0) << "target " << k;
      const IkResult fresh = ik.solve(targets[static_cast<size_t>(k + 1)], s);
      EXPECT_EQ(fresh.solutions.size(), counts[static_cast<size_t>(k)]) << "target " << k;
      EXPECT_TRUE(fresh.solutions.front().q == q.col(k)) << "target " << k;
    }
  }
}

}  // namespace
}  // namespace armkin
