// armkin against KDL on the same chains and configurations, in one process: FK of the tool pose
// and the tool Jacobian on the RRP arm, UR5, Panda and iiwa14, and the RRP arm's closed form over
// many points against KDL's FK and LMA IK on the same points. Prints Google Benchmark's table,
// then medians side by side with ratios.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "armkin/ik/rrp_batch.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/jacobian.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/robots/rrp.hpp"

namespace {

struct Arm {
  std::string name, file, base, tip;
};

const Arm kArms[] = {
    {"rrp", "", "base", "tool"},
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

/// The seed's RRP arm as a KDL chain: base joint about z, the shoulder L1 above it about x, the
/// boom sliding along y with the tool L2 out at d = 0 (armkin/robots/rrp.hpp).
KDL::Chain rrp_chain(const armkin::RrpParameters& p) {
  KDL::Chain chain;
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame(KDL::Vector(0, 0, p.L1))));
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotX), KDL::Frame::Identity()));
  chain.addSegment(
      KDL::Segment(KDL::Joint(KDL::Joint::TransY), KDL::Frame(KDL::Vector(0, p.L2, 0))));
  return chain;
}

Setup load_rrp() {
  const armkin::RrpParameters p;
  Setup s{armkin::make_rrp_model(p), rrp_chain(p), {}};
  s.qs = random_configurations(s.model);
  return s;
}

Setup load(const Arm& arm) {
  if (arm.file.empty()) return load_rrp();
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
  benchmark::RegisterBenchmark(
      ("jacobian/armkin/" + arm.name).c_str(), [setup](benchmark::State& st) {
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
  benchmark::RegisterBenchmark(("jacobian/kdl/" + arm.name).c_str(), [setup](benchmark::State& st) {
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

constexpr int kPoints = 1 << 16;  // the closed form's batch: points per call

/// The RRP arm's closed form per point (rrp_fk_batch, rrp_ik_batch over kPoints in-limit
/// configurations and their tool positions) against KDL's FK and LMA IK on the same points.
void register_rrp_batch() {
  struct Batch {
    armkin::RrpParameters p;
    armkin::RrpIk ik{armkin::RrpParameters{}};
    KDL::Chain chain = rrp_chain(p);
    std::vector<double> q1, q2, d, x, y, z, o1, o2, o3;
    std::vector<armkin::IkStatus> status;
  };
  auto b = std::make_shared<Batch>();
  std::mt19937_64 rng(11);
  auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  for (int i = 0; i < kPoints; ++i) {
    b->q1.push_back(uniform(b->p.theta1_lower, b->p.theta1_upper));
    b->q2.push_back(uniform(b->p.theta2_lower, b->p.theta2_upper));
    b->d.push_back(uniform(b->p.d_lower, b->p.d_upper));
  }
  b->x.resize(kPoints), b->y.resize(kPoints), b->z.resize(kPoints);
  b->o1.resize(kPoints), b->o2.resize(kPoints), b->o3.resize(kPoints), b->status.resize(kPoints);
  armkin::rrp_fk_batch(b->p, {b->q1, b->q2, b->d}, {b->x, b->y, b->z});
  auto per_point = [](benchmark::State& st, int points) {
    st.counters["ns_per_point"] = benchmark::Counter(
        static_cast<double>(points),
        benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  };
  benchmark::RegisterBenchmark("rrp_fk_point/armkin/batch", [b, per_point](benchmark::State& st) {
    for (auto _ : st) {
      armkin::rrp_fk_batch(b->p, {b->q1, b->q2, b->d}, {b->o1, b->o2, b->o3});
      benchmark::DoNotOptimize(b->o1.data());
    }
    per_point(st, kPoints);
  });
  benchmark::RegisterBenchmark("rrp_fk_point/kdl/recursive", [b, per_point](benchmark::State& st) {
    KDL::ChainFkSolverPos_recursive fk(b->chain);
    KDL::JntArray q(3);
    KDL::Frame frame;
    for (auto _ : st) {
      for (int i = 0; i < kPoints; ++i) {
        q(0) = b->q1[i], q(1) = b->q2[i], q(2) = b->d[i];
        fk.JntToCart(q, frame);
        b->o1[i] = frame.p.x();
      }
      benchmark::DoNotOptimize(b->o1.data());
    }
    per_point(st, kPoints);
  });
  benchmark::RegisterBenchmark("rrp_ik_point/armkin/batch", [b, per_point](benchmark::State& st) {
    for (auto _ : st) {
      armkin::rrp_ik_batch(b->ik, {b->x, b->y, b->z}, {b->o1, b->o2, b->o3}, b->status);
      benchmark::DoNotOptimize(b->o1.data());
    }
    per_point(st, kPoints);
  });
  constexpr int kLmaPoints = 256;  // KDL's iterative solver is far slower: a sample of the points
  benchmark::RegisterBenchmark("rrp_ik_point/kdl/lma", [b, per_point](benchmark::State& st) {
    Eigen::Matrix<double, 6, 1> weights;
    weights << 1, 1, 1, 0, 0, 0;  // position only: the arm has 3 DoF
    KDL::ChainIkSolverPos_LMA ik(b->chain, weights);
    KDL::JntArray seed(3), q(3);
    seed(2) = 0.5 * (b->p.d_lower + b->p.d_upper);
    for (auto _ : st) {
      for (int i = 0; i < kLmaPoints; ++i) {
        ik.CartToJnt(seed, KDL::Frame(KDL::Vector(b->x[i], b->y[i], b->z[i])), q);
        b->o1[i] = q(0);
      }
      benchmark::DoNotOptimize(b->o1.data());
    }
    per_point(st, kLmaPoints);
  });
}

/// Keeps the median CPU time (ns) of every benchmark as the console reporter prints it.
class MedianCollector : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> median_ns;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.aggregate_name == "median" || (run.aggregate_name.empty() && runs.size() == 1)) {
        const auto per_point = run.counters.find("ns_per_point");
        median_ns[run.run_name.function_name] = per_point != run.counters.end()
                                                    ? per_point->second.value * 1e9
                                                    : run.GetAdjustedCPUTime();
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace

int main(int argc, char** argv) {
  for (const Arm& arm : kArms) register_arm(arm);
  register_rrp_batch();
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
  auto get = [&](const std::string& key) {
    auto it = reporter.median_ns.find(key);
    return it == reporter.median_ns.end() ? 0.0 : it->second;
  };
  const double fa = get("rrp_fk_point/armkin/batch"), fk = get("rrp_fk_point/kdl/recursive");
  const double ia = get("rrp_ik_point/armkin/batch"), ik = get("rrp_ik_point/kdl/lma");
  fmt::print(
      "\nRRP arm, median CPU time per point (ns): armkin closed-form batch, KDL per point\n");
  fmt::print("{:<8} {:>11} {:>9} {:>7}   {:>13} {:>12} {:>7}\n", "", "armkin FK", "KDL FK", "ratio",
             "armkin IK", "KDL LMA IK", "ratio");
  fmt::print("{:<8} {:>11.2f} {:>9.1f} {:>6.0f}x   {:>13.2f} {:>12.1f} {:>6.0f}x\n", "rrp", fa, fk,
             fa > 0 ? fk / fa : 0.0, ia, ik, ia > 0 ? ik / ia : 0.0);
  benchmark::Shutdown();
  return 0;
}
