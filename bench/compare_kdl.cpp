// armkin against KDL on the same chains and configurations, in one process: FK of the tool pose
// and the tool Jacobian. Prints Google Benchmark's table, then medians side by side with ratios.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "armkin/io/urdf.hpp"
#include "armkin/jacobian.hpp"
#include "armkin/kinematics.hpp"

namespace {

struct Arm {
  std::string name, file, base, tip;
};

const Arm kArms[] = {
    {"ur5", "ur5.urdf", "base_link", "tool0"},
    {"panda", "panda.urdf", "panda_link0", "panda_link8"},
    {"iiwa14", "iiwa14.urdf", "base", "iiwa_link_7"},
};

constexpr int kConfigurations = 1024;  // cycled through, so branch prediction cannot learn one

std::vector<Eigen::VectorXd> random_configurations(const armkin::Model& model) {
  std::mt19937_64 rng(5);
  std::vector<Eigen::VectorXd> out;
  for (int k = 0; k < kConfigurations; ++k) {
    Eigen::VectorXd q(model.dof());
    for (int i = 0; i < model.dof(); ++i) {
      const double lo = std::max(model.lower_limits()[i], -3.1);
      const double hi = std::min(model.upper_limits()[i], 3.1);
      q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    out.push_back(q);
  }
  return out;
}

struct Setup {
  armkin::Model model;
  KDL::Chain chain;
  std::vector<Eigen::VectorXd> qs;
};

Setup load(const Arm& arm) {
  const std::string path = std::string(ARMKIN_DATA_DIR) + "/robots/" + arm.file;
  Setup s{armkin::load_urdf_file(path, {arm.base, arm.tip}), {}, {}};
  KDL::Tree tree;
  if (!kdl_parser::treeFromFile(path, tree) || !tree.getChain(arm.base, arm.tip, s.chain)) {
    throw std::runtime_error("KDL cannot read the chain of " + path);
  }
  s.qs = random_configurations(s.model);
  return s;
}

void register_arm(const Arm& arm) {
  auto setup = std::make_shared<Setup>(load(arm));
  benchmark::RegisterBenchmark(("fk/armkin/" + arm.name).c_str(), [setup](benchmark::State& st) {
    armkin::Data data(setup->model);
    size_t i = 0;
    for (auto _ : st) {
      armkin::forward_kinematics(setup->model, data, setup->qs[i++ % kConfigurations]);
      benchmark::DoNotOptimize(data.T_root_frame.back());
    }
  });
  benchmark::RegisterBenchmark(("fk/kdl/" + arm.name).c_str(), [setup](benchmark::State& st) {
    KDL::ChainFkSolverPos_recursive fk(setup->chain);
    KDL::JntArray q(setup->chain.getNrOfJoints());
    KDL::Frame frame;
    size_t i = 0;
    for (auto _ : st) {
      q.data = setup->qs[i++ % kConfigurations];
      fk.JntToCart(q, frame);
      benchmark::DoNotOptimize(frame);
    }
  });
  benchmark::RegisterBenchmark(("jacobian/armkin/" + arm.name).c_str(),
                               [setup](benchmark::State& st) {
    armkin::Data data(setup->model);
    armkin::Jacobian J(6, setup->model.dof());
    size_t i = 0;
    for (auto _ : st) {
      armkin::forward_kinematics(setup->model, data, setup->qs[i++ % kConfigurations]);
      armkin::frame_jacobian(setup->model, data, setup->model.tool_frame(),
                             armkin::JacobianFrame::root, J);
      benchmark::DoNotOptimize(J.data());
    }
  });
  benchmark::RegisterBenchmark(("jacobian/kdl/" + arm.name).c_str(),
                               [setup](benchmark::State& st) {
    KDL::ChainJntToJacSolver solver(setup->chain);
    KDL::JntArray q(setup->chain.getNrOfJoints());
    KDL::Jacobian J(setup->chain.getNrOfJoints());
    size_t i = 0;
    for (auto _ : st) {
      q.data = setup->qs[i++ % kConfigurations];
      solver.JntToJac(q, J);
      benchmark::DoNotOptimize(J.data.data());
    }
  });
}

/// Keeps the median CPU time (ns) of every benchmark as the console reporter prints it.
class MedianCollector : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> median_ns;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.aggregate_name == "median" || (run.aggregate_name.empty() && runs.size() == 1)) {
        median_ns[run.run_name.function_name] = run.GetAdjustedCPUTime();
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace

int main(int argc, char** argv) {
  for (const Arm& arm : kArms) register_arm(arm);
  benchmark::Initialize(&argc, argv);
  MedianCollector reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  fmt::print("\nmedian CPU time per call (ns), armkin and KDL in the same run\n");
  fmt::print("{:<8} {:>11} {:>9} {:>7}   {:>13} {:>12} {:>7}\n", "arm", "armkin FK", "KDL FK",
             "ratio", "armkin Jac", "KDL Jac", "ratio");
  for (const Arm& arm : kArms) {
    auto get = [&](const std::string& key) {
      auto it = reporter.median_ns.find(key + "/" + arm.name);
      return it == reporter.median_ns.end() ? 0.0 : it->second;
    };
    const double a = get("fk/armkin"), k = get("fk/kdl");
    const double ja = get("jacobian/armkin"), jk = get("jacobian/kdl");
    fmt::print("{:<8} {:>11.1f} {:>9.1f} {:>6.2f}x   {:>13.1f} {:>12.1f} {:>6.2f}x\n", arm.name, a,
               k, a > 0 ? k / a : 0.0, ja, jk, ja > 0 ? jk / ja : 0.0);
  }
  benchmark::Shutdown();
  return 0;
}
