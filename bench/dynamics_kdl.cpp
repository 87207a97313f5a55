// Dynamics speed, armkin and KDL in one run on the same chains and states: inverse dynamics
// (armkin RNEA vs ChainIdSolver_RNE), the mass matrix (CRBA vs ChainDynParam::JntToMass) and
// forward dynamics (RNEA bias + CRBA + Cholesky vs ChainFdSolver_RNE), for the Panda and the
// iiwa14, one thread. Each iteration cycles through 64 random in-limit states.
//   build/bench/dynamics_kdl --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <fstream>
#include <iostream>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfdsolver_recursive_newton_euler.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "armkin/dynamics/algorithms.hpp"
#include "armkin/io/urdf.hpp"

namespace {

struct Arm {
  armkin::Model model;
  KDL::Chain chain;
  std::vector<Eigen::VectorXd> q, qd, qdd;
};

Arm make_arm(const std::string& file, const std::string& base, const std::string& tip) {
  const std::string path = std::string(ARMKIN_DATA_DIR) + "/robots/" + file;
  Arm arm{armkin::load_urdf_file(path, {base, tip}), {}, {}, {}, {}};
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  KDL::Tree tree;
  std::streambuf* saved = std::cerr.rdbuf(nullptr);  // kdl_parser's root-inertia warning
  const bool ok =
      kdl_parser::treeFromString(text.str(), tree) && tree.getChain(base, tip, arm.chain);
  std::cerr.rdbuf(saved);
  if (!ok) throw std::runtime_error("KDL could not load " + path);
  std::mt19937_64 rng(42);
  const int dof = arm.model.dof();
  const Eigen::VectorXd lo = arm.model.lower_limits(), hi = arm.model.upper_limits();
  for (int k = 0; k < 64; ++k) {
    Eigen::VectorXd q(dof), qd(dof), qdd(dof);
    for (int i = 0; i < dof; ++i) {
      q[i] =
          std::uniform_real_distribution<double>(std::max(lo[i], -3.0), std::min(hi[i], 3.0))(rng);
      qd[i] = std::uniform_real_distribution<double>(-1, 1)(rng);
      qdd[i] = std::uniform_real_distribution<double>(-1, 1)(rng);
    }
    arm.q.push_back(q);
    arm.qd.push_back(qd);
    arm.qdd.push_back(qdd);
  }
  return arm;
}

// The Panda to its hand (the fingers, behind prismatic joints off the chain, left out by both).
const Arm& panda() {
  static const Arm arm = make_arm("panda.urdf", "panda_link0", "panda_hand");
  return arm;
}
const Arm& iiwa() {
  static const Arm arm = make_arm("iiwa14.urdf", "base", "iiwa_link_7");
  return arm;
}

const Arm& arm_of(const benchmark::State& state) {
  return state.range(0) == 0 ? panda() : iiwa();
}

void name_arm(benchmark::State& state) {
  state.SetLabel(state.range(0) == 0 ? "panda" : "iiwa14");
}

void BM_ArmkinRnea(benchmark::State& state) {
  const Arm& arm = arm_of(state);
  armkin::DynamicsData data(arm.model);
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        armkin::inverse_dynamics(arm.model, data, arm.q[k], arm.qd[k], arm.qdd[k]).data());
    k = (k + 1) & 63;
  }
  name_arm(state);
}

void BM_KdlRnea(benchmark::State& state) {
  const Arm& arm = arm_of(state);
  KDL::ChainIdSolver_RNE solver(arm.chain, KDL::Vector(0, 0, -9.81));
  const unsigned n = arm.chain.getNrOfJoints();
  KDL::JntArray q(n), qd(n), qdd(n), tau(n);
  KDL::Wrenches f(arm.chain.getNrOfSegments(), KDL::Wrench::Zero());
  size_t k = 0;
  for (auto _ : state) {
    q.data = arm.q[k];
    qd.data = arm.qd[k];
    qdd.data = arm.qdd[k];
    solver.CartToJnt(q, qd, qdd, f, tau);
    benchmark::DoNotOptimize(tau.data.data());
    k = (k + 1) & 63;
  }
  name_arm(state);
}

void BM_ArmkinMassMatrix(benchmark::State& state) {
  const Arm& arm = arm_of(state);
  armkin::DynamicsData data(arm.model);
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(armkin::mass_matrix(arm.model, data, arm.q[k]).data());
    k = (k + 1) & 63;
  }
  name_arm(state);
}

void BM_KdlMassMatrix(benchmark::State& state) {
  const Arm& arm = arm_of(state);
  KDL::ChainDynParam solver(arm.chain, KDL::Vector(0, 0, -9.81));
  const unsigned n = arm.chain.getNrOfJoints();
  KDL::JntArray q(n);
  KDL::JntSpaceInertiaMatrix M(n);
  size_t k = 0;
  for (auto _ : state) {
    q.data = arm.q[k];
    solver.JntToMass(q, M);
    benchmark::DoNotOptimize(M.data.data());
    k = (k + 1) & 63;
  }
  name_arm(state);
}

void BM_ArmkinForwardDynamics(benchmark::State& state) {
  const Arm& arm = arm_of(state);
  armkin::DynamicsData data(arm.model);
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        armkin::forward_dynamics(arm.model, data, arm.q[k], arm.qd[k], arm.qdd[k]).data());
    k = (k + 1) & 63;
  }
  name_arm(state);
}

void BM_KdlForwardDynamics(benchmark::State& state) {
  const Arm& arm = arm_of(state);
  KDL::ChainFdSolver_RNE solver(arm.chain, KDL::Vector(0, 0, -9.81));
  const unsigned n = arm.chain.getNrOfJoints();
  KDL::JntArray q(n), qd(n), tau(n), qdd(n);
  KDL::Wrenches f(arm.chain.getNrOfSegments(), KDL::Wrench::Zero());
  size_t k = 0;
  for (auto _ : state) {
    q.data = arm.q[k];
    qd.data = arm.qd[k];
    tau.data = arm.qdd[k];
    solver.CartToJnt(q, qd, tau, f, qdd);
    benchmark::DoNotOptimize(qdd.data.data());
    k = (k + 1) & 63;
  }
  name_arm(state);
}

}  // namespace

BENCHMARK(BM_ArmkinRnea)->Arg(0)->Arg(1);
BENCHMARK(BM_KdlRnea)->Arg(0)->Arg(1);
BENCHMARK(BM_ArmkinMassMatrix)->Arg(0)->Arg(1);
BENCHMARK(BM_KdlMassMatrix)->Arg(0)->Arg(1);
BENCHMARK(BM_ArmkinForwardDynamics)->Arg(0)->Arg(1);
BENCHMARK(BM_KdlForwardDynamics)->Arg(0)->Arg(1);
