// IK never hangs: every solver stops within its iteration, restart and time budgets on adversarial
// targets (singular poses, targets just outside the reach, inside the workspace's hole, chains
// with zero-length links), with the default options the command line uses, and never answers NaN.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <thread>
#include <vector>

#include "armkin/ik/numeric.hpp"
#include "armkin/ik/rrp.hpp"
#include "armkin/io/dh.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/robots/dh_arms.hpp"
#include "armkin/robots/planar.hpp"
#include "armkin/robots/rrp.hpp"
#include "ik/numeric_lm.hpp"

namespace armkin {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::Isometry3d tool_pose(const Model& model, const Eigen::VectorXd& q) {
  Data data(model);
  forward_kinematics(model, data, q);
  return data.T_root_frame[static_cast<size_t>(model.tool_frame())];
}

/// Every joint at the same point: the axes meet, the links have no length.
Model zero_length_chain() {
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  ModelBuilder b("zero_length", "base");
  b.add_joint("j1", JointType::revolute, "base", "l1", I, Eigen::Vector3d::UnitZ(), -3, 3);
  b.add_joint("j2", JointType::revolute, "l1", "l2", I, Eigen::Vector3d::UnitY(), -3, 3);
  b.add_joint("j3", JointType::revolute, "l2", "l3", I, Eigen::Vector3d::UnitX(), -3, 3);
  b.add_joint("j4", JointType::continuous, "l3", "tool", I, Eigen::Vector3d::UnitZ());
  return std::move(b).build();
}

struct Case {
  const char* what;
  IkTarget target;
};

/// Solves `target` with `options` and checks the budgets and the answer.
void expect_bounded(const Model& model, const NumericIkOptions& options, const Case& c) {
  SCOPED_TRACE(std::string(model.name()) + ": " + c.what);
  NumericIk ik(model, model.tool_frame(), options);
  const auto t0 = std::chrono::steady_clock::now();
  const IkResult r = ik.solve(c.target);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LE(r.iterations, options.max_iterations);
  EXPECT_LE(r.restarts, options.max_restarts);
  // The CPU-time cap stops a solve; the wall clock may include time preempted on a busy machine,
  // so this bound only says "no hang", it measures nothing.
  if (std::isfinite(options.max_time_s)) {
    EXPECT_LT(wall_s, 2.0) << to_string(r.status);
  }
  EXPECT_NE(r.status, IkStatus::invalid_input) << r.message;
  for (const IkSolution& s : r.solutions) {
    EXPECT_TRUE(s.q.allFinite());
    EXPECT_TRUE(std::isfinite(s.position_error));
    EXPECT_TRUE(std::isfinite(s.orientation_error));
  }
  if (!r.ok()) {
    EXPECT_FALSE(r.message.empty());
  }
}

std::vector<Case> adversarial_cases(const Model& model) {
  NumericIk probe(model, model.tool_frame());
  const SerialChain& chain = probe.chain();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.dof());
  const Eigen::Isometry3d T_zero = tool_pose(model, zero);
  std::vector<Case> cases;
  cases.push_back({"the pose at q = 0 (often singular: a stretched arm)", IkTarget::pose(T_zero)});
  Eigen::Isometry3d turned = T_zero;
  turned.rotate(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()));
  cases.push_back({"that position turned by pi", IkTarget::pose(turned)});
  const Eigen::Vector3d c = chain.reach_centre();
  Eigen::Vector3d out = T_zero.translation() - c;
  if (out.norm() < 1e-9) out = Eigen::Vector3d::UnitX();
  out.normalize();
  if (std::isfinite(chain.reach_radius())) {
    for (double beyond : {1e-9, 1e-6, 1e-3}) {
      cases.push_back({"just outside the reach sphere",
                       IkTarget::position(c + out * (chain.reach_radius() + beyond))});
    }
    cases.push_back({"just inside the reach sphere",
                     IkTarget::position(c + out * (chain.reach_radius() * (1 - 1e-9)))});
  }
  cases.push_back({"the first joint's origin", IkTarget::position(c)});
  cases.push_back({"far away", IkTarget::position(Eigen::Vector3d(1e12, -1e12, 1e12))});
  return cases;
}

TEST(IkBudgets, NumericIkStopsOnAdversarialTargets) {
  const std::vector<Model> models = {make_dh_model(ur5_dh_table()),
                                     make_dh_model(planar_dh_table("planar2r", {0.3, 0.2})),
                                     make_rrp_model(), zero_length_chain()};
  NumericIkOptions with_cap;  // the defaults: the command line's
  NumericIkOptions iterations_only;
  iterations_only.max_time_s = kInf;
  iterations_only.max_iterations = 3000;
  for (const Model& model : models) {
    for (const Case& c : adversarial_cases(model)) {
      expect_bounded(model, with_cap, c);
      expect_bounded(model, iterations_only, c);
    }
  }
}

TEST(IkBudgets, OnlyTheTimeCapStopsAnEndlessBudget) {
  // Budgets that never run out: the 5 ms CPU-time cap ends the solve, and says so.
  NumericIkOptions o;
  o.max_iterations = std::numeric_limits<int>::max();
  o.max_restarts = std::numeric_limits<int>::max();
  const Model planar = make_dh_model(planar_dh_table("planar2r", {0.3, 0.2}));
  NumericIk ik(planar, planar.tool_frame(), o);
  const auto t0 = std::chrono::steady_clock::now();
  const IkResult r = ik.solve(IkTarget::position(Eigen::Vector3d(0.1, 0, 0.1)));  // off its plane
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, IkStatus::not_converged);
  EXPECT_NE(r.message.find("time cap"), std::string::npos) << r.message;
  EXPECT_LT(wall_s, 2.0);
  EXPECT_GT(r.iterations, 0);
}

// The cap counts the thread's CPU time, not the wall time: sleeping does not spend it, working
// does; an infinite budget never passes.
TEST(IkBudgets, TimeCapCountsCpuTimeNotWallTime) {
  const CpuDeadline asleep(5e-3);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_FALSE(asleep.passed());

  const CpuDeadline busy(5e-3);
  volatile double sink = 0.0;
  const double start = thread_cpu_seconds();
  while (thread_cpu_seconds() - start < 10e-3) sink = sink + 1.0;
  EXPECT_TRUE(busy.passed());

  const CpuDeadline never(std::numeric_limits<double>::infinity());
  while (thread_cpu_seconds() - start < 20e-3) sink = sink + 1.0;
  EXPECT_FALSE(never.passed());
  EXPECT_TRUE(CpuDeadline(0.0).passed());
}

TEST(IkBudgets, ZeroLengthChainTargetsAtItsOnlyPoint) {
  // Every position but the origin is out of reach; any orientation is reachable.
  const Model model = zero_length_chain();
  NumericIk ik(model, model.tool_frame());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(2.0, Eigen::Vector3d(1, 2, 3).normalized()));
  const IkResult at_origin = ik.solve(IkTarget::pose(T));
  EXPECT_EQ(at_origin.status, IkStatus::solved) << at_origin.message;
  const IkResult off = ik.solve(IkTarget::position(Eigen::Vector3d(0.1, 0, 0)));
  EXPECT_EQ(off.status, IkStatus::unreachable);
  EXPECT_NEAR(off.distance_outside, 0.1, 1e-12);
}

TEST(IkBudgets, RrpClosedFormTakesConstantWorkOnEveryEdge) {
  // No loop depends on the input: a sweep of edge targets finishes, each with a status.
  RrpParameters p;
  p.d_lower = -0.4;  // the boom may pass through the shoulder: four branches
  p.theta1_lower = -1e16;
  p.theta1_upper = 1e16;
  const RrpIk ik(p);
  const double edges[] = {0.0, 1e-300, 1e-13, 1e-12, 0.1, p.L1, 0.6, 0.6 + 1e-12, 1e300};
  int answered = 0;
  for (double x : edges) {
    for (double y : edges) {
      for (double z : edges) {
        const IkResult r = ik.solve(Eigen::Vector3d(x, -y, z), Eigen::Vector3d(1e15, 0, 0));
        EXPECT_LE(r.solutions.size(), 64u);
        for (const IkSolution& s : r.solutions) EXPECT_TRUE(s.q.allFinite());
        ++answered;
      }
    }
  }
  EXPECT_EQ(answered, 9 * 9 * 9);
}

}  // namespace
}  // namespace armkin
