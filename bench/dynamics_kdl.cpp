// Dynamics speed, armkin and KDL in one run on the same chains and states: inverse dynamics
// (armkin RNEA vs ChainIdSolver_RNE), the mass matrix (CRBA vs ChainDynParam::JntToMass) and
// forward dynamics (RNEA bias + CRBA + L D L^T vs ChainFdSolver_RNE), for the Panda and the
// iiwa14, one thread. Each iteration cycles through 64 random in-limit states. With
// -DARMKIN_PINOCCHIO_DIR=<Pinocchio checkout> (bench/CMakeLists.txt), Pinocchio's RNEA, CRBA and
// ABA join the run, on its own URDF model of the same chains (checked against armkin's torques).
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

#if ARMKIN_HAVE_PINOCCHIO
#include <algorithm>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/model.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/parsers/urdf.hpp>
#endif

namespace {

struct Arm {
  armkin::Model model;
  KDL::Chain chain;
  std::vector<Eigen::VectorXd> q, qd, qdd;
  std::string path;  // the URDF file
};

Arm make_arm(const std::string& file, const std::string& base, const std::string& tip) {
  const std::string path = std::string(ARMKIN_DATA_DIR) + "/robots/" + file;
  Arm arm{armkin::load_urdf_file(path, {base, tip}), {}, {}, {}, {}, path};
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

#if ARMKIN_HAVE_PINOCCHIO
// Pinocchio's model of the same chain: its URDF model with every joint off armkin's chain locked
// (buildReducedModel) and the links behind them massless first, as armkin leaves them out. Its
// torques must match armkin's (else the benchmark stops).
struct PinocchioArm {
  pinocchio::Model model;
};

PinocchioArm make_pinocchio_arm(const Arm& arm) {
  pinocchio::Model full;
  pinocchio::urdf::buildModel(arm.path, full);
  const std::vector<std::string>& chain = arm.model.dof_names();
  std::vector<pinocchio::JointIndex> locked;
  for (pinocchio::JointIndex j = 1; j < full.joints.size(); ++j) {
    if (std::find(chain.begin(), chain.end(), full.names[j]) == chain.end()) locked.push_back(j);
  }
  for (const pinocchio::JointIndex j : locked) {  // the subtree behind a locked joint: no mass
    for (const pinocchio::JointIndex k : full.subtrees[j]) full.inertias[k].setZero();
  }
  PinocchioArm out{pinocchio::buildReducedModel(full, locked, pinocchio::neutral(full))};
  if (out.model.nv != arm.model.dof()) throw std::runtime_error("Pinocchio: wrong dof");
  pinocchio::Data data(out.model);
  armkin::DynamicsData ours(arm.model);
  const Eigen::VectorXd& tau = pinocchio::rnea(out.model, data, arm.q[0], arm.qd[0], arm.qdd[0]);
  const Eigen::VectorXd& expected =
      armkin::inverse_dynamics(arm.model, ours, arm.q[0], arm.qd[0], arm.qdd[0]);
  if (!((tau - expected).cwiseAbs().maxCoeff() <= 1e-9 * std::max(1.0, expected.norm()))) {
    throw std::runtime_error("Pinocchio's torques differ from armkin's on " + arm.path);
  }
  return out;
}

const PinocchioArm& pinocchio_arm_of(const benchmark::State& state) {
  static const PinocchioArm panda_arm = make_pinocchio_arm(panda());
  static const PinocchioArm iiwa_arm = make_pinocchio_arm(iiwa());
  return state.range(0) == 0 ? panda_arm : iiwa_arm;
}

void BM_PinocchioRnea(benchmark::State& state) {
  const Arm& arm = arm_of(state);
  const pinocchio::Model& model = pinocchio_arm_of(state).model;
  pinocchio::Data data(model);
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(pinocchio::rnea(model, data, arm.q[k], arm.qd[k], arm.qdd[k]).data());
    k = (k + 1) & 63;
  }
  name_arm(state);
}

// CRBA and ABA in Pinocchio's faster WORLD convention (its benchmark/timings.cpp times both);
// its CRBA fills the upper triangle of M only.
void BM_PinocchioMassMatrix(benchmark::State& state) {
  const Arm& arm = arm_of(state);
  const pinocchio::Model& model = pinocchio_arm_of(state).model;
  pinocchio::Data data(model);
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        pinocchio::crba(model, data, arm.q[k], pinocchio::Convention::WORLD).data());
    k = (k + 1) & 63;
  }
  name_arm(state);
}

void BM_PinocchioAba(benchmark::State& state) {
  const Arm& arm = arm_of(state);
  const pinocchio::Model& model = pinocchio_arm_of(state).model;
  pinocchio::Data data(model);
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        pinocchio::aba(model, data, arm.q[k], arm.qd[k], arm.qdd[k], pinocchio::Convention::WORLD)
            .data());
    k = (k + 1) & 63;
  }
  name_arm(state);
}
#endif

}  // namespace

BENCHMARK(BM_ArmkinRnea)->Arg(0)->Arg(1);
BENCHMARK(BM_KdlRnea)->Arg(0)->Arg(1);
BENCHMARK(BM_ArmkinMassMatrix)->Arg(0)->Arg(1);
BENCHMARK(BM_KdlMassMatrix)->Arg(0)->Arg(1);
BENCHMARK(BM_ArmkinForwardDynamics)->Arg(0)->Arg(1);
BENCHMARK(BM_KdlForwardDynamics)->Arg(0)->Arg(1);
#if ARMKIN_HAVE_PINOCCHIO
BENCHMARK(BM_PinocchioRnea)->Arg(0)->Arg(1);
BENCHMARK(BM_PinocchioMassMatrix)->Arg(0)->Arg(1);
BENCHMARK(BM_PinocchioAba)->Arg(0)->Arg(1);
#endif
