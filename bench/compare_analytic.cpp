// The analytic 6R solvers against the numerical solver and KDL's LMA on the same targets, one
// run: all solutions of one pose target (AnalyticIk into a reused result), the nearest one alone
// (solve_nearest), the numerical solver's
// first solution, KDL LMA's solution, and the detection of the family per model. The Panda with
// joint 7 locked (its family read from the tip) on its locked chain: the analytic and numerical
// solvers and the detection (KDL and EAIK have no locked chain).
// build-bench/bench/compare_analytic --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "armkin/data.hpp"
#include "armkin/ik/analytic.hpp"
#include "armkin/ik/joint_lock.hpp"
#include "armkin/ik/numeric.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/kinematics.hpp"

#ifdef ARMKIN_HAVE_EAIK
#include <EAIK.h>
#endif

namespace {

constexpr int kTargets = 256;

struct Arm {
  std::string name, file, base, tip;
  std::string lock = "";  ///< a joint held at lock_value (rad): the chain that is left
  double lock_value = 0.0;
};

struct Setup {
  armkin::Model model;
  KDL::Chain chain;
  std::vector<Eigen::Isometry3d> targets;
};

std::shared_ptr<Setup> load(const Arm& arm) {
  const std::string path = std::string(ARMKIN_DATA_DIR) + "/robots/" + arm.file;
  armkin::Model model = armkin::load_urdf_file(path, {arm.base, arm.tip});
  if (!arm.lock.empty()) {
    const armkin::JointLock lock[] = {armkin::lock_joint(model, arm.lock, arm.lock_value)};
    model = armkin::lock_joints(model, lock).model;
  }
  auto s = std::make_shared<Setup>(Setup{std::move(model), {}, {}});
  KDL::Tree tree;
  if (arm.lock.empty() &&
      (!kdl_parser::treeFromFile(path, tree) || !tree.getChain(arm.base, arm.tip, s->chain))) {
    throw std::runtime_error("KDL cannot read the chain of " + path);
  }
  std::mt19937_64 rng(7);
  armkin::Data data(s->model);
  for (int k = 0; k < kTargets; ++k) {
    Eigen::VectorXd q(s->model.dof());
    for (int i = 0; i < s->model.dof(); ++i) {
      const double lo = std::max(s->model.lower_limits()[i], -3.1);
      const double hi = std::min(s->model.upper_limits()[i], 3.1);
      q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    armkin::forward_kinematics(s->model, data, q);
    s->targets.push_back(data.T_root_frame.back());
  }
  return s;
}

KDL::Frame kdl_frame(const Eigen::Isometry3d& T) {
  KDL::Frame f;
  for (int r = 0; r < 3; ++r) {
    f.p(r) = T.translation()[r];
    for (int c = 0; c < 3; ++c) f.M(r, c) = T.linear()(r, c);
  }
  return f;
}

/// The closed-form solver of the chain, or none (the benchmark skipped, with the reason).
std::optional<armkin::AnalyticIk> analytic(const Setup& s, int tip, benchmark::State& st) {
  const armkin::AnalyticDetection d = armkin::detect_analytic(s.model, tip);
  if (!d.structure) {
    st.SkipWithError(d.reason.c_str());
    return std::nullopt;
  }
  return armkin::AnalyticIk(s.model, *d.structure);
}

void register_arm(const Arm& arm) {
  auto s = load(arm);
  const int tip = s->model.tool_frame();
  benchmark::RegisterBenchmark(
      ("analytic_all/" + arm.name).c_str(), [s, tip](benchmark::State& st) {
        const std::optional<armkin::AnalyticIk> ik = analytic(*s, tip, st);
        if (!ik) return;
        armkin::IkResult result;
        for (int k = 0; k < kTargets; ++k) ik->solve(s->targets[k], nullptr, result);  // warm
        std::size_t i = 0, solutions = 0;
        for (auto _ : st) {
          ik->solve(s->targets[i++ % kTargets], nullptr, result);
          solutions += result.solutions.size();
          benchmark::DoNotOptimize(result.solutions.data());
        }
        st.counters["solutions"] =
            static_cast<double>(solutions) / static_cast<double>(st.iterations());
      });
  benchmark::RegisterBenchmark(("analytic_nearest/" + arm.name).c_str(),
                               [s, tip](benchmark::State& st) {
                                 const std::optional<armkin::AnalyticIk> ik = analytic(*s, tip, st);
                                 if (!ik) return;
                                 armkin::IkResult result;
                                 for (int k = 0; k < kTargets; ++k)
                                   ik->solve_nearest(s->targets[k], nullptr, result);
                                 std::size_t i = 0;
                                 for (auto _ : st) {
                                   ik->solve_nearest(s->targets[i++ % kTargets], nullptr, result);
                                   benchmark::DoNotOptimize(result.solutions.data());
                                 }
                               });
  benchmark::RegisterBenchmark(
      ("numeric_first/" + arm.name).c_str(), [s, tip](benchmark::State& st) {
        armkin::NumericIk ik(s->model, tip);
        armkin::IkResult result;
        std::size_t i = 0;
        for (auto _ : st) {
          ik.solve(armkin::IkTarget::pose(s->targets[i++ % kTargets]), result);
          benchmark::DoNotOptimize(result.solutions.data());
        }
      });
  benchmark::RegisterBenchmark(("detect/" + arm.name).c_str(), [s, tip](benchmark::State& st) {
    for (auto _ : st) {
      armkin::AnalyticDetection d = armkin::detect_analytic(s->model, tip);
      benchmark::DoNotOptimize(d.structure);
    }
  });
  if (!arm.lock.empty()) return;
#ifdef ARMKIN_HAVE_EAIK
  // EAIK's C++ solver on the same chain: H (axes) and P (offsets from joint to joint) of the
  // detected structure at q = 0, in the root frame; R6T the tip's rotation at q = 0.
  benchmark::RegisterBenchmark(("eaik/" + arm.name).c_str(), [s, tip](benchmark::State& st) {
    const armkin::AnalyticDetection d = armkin::detect_analytic(s->model, tip);
    if (!d.structure) {
      st.SkipWithError(d.reason.c_str());
      return;
    }
    const armkin::AnalyticStructure& a = *d.structure;
    Eigen::MatrixXd H(3, 6), P(3, 7);
    for (int i = 0; i < 6; ++i) {
      H.col(i) = a.h[i];
      P.col(i) = i == 0 ? a.p[0] : Eigen::Vector3d(a.p[i] - a.p[i - 1]);
    }
    P.col(6) = a.M.translation() - a.p[5];
    const EAIK::Robot robot(H, P, a.M.linear());
    // Check the conversion: some EAIK solution of the first target reaches it (FK of armkin).
    armkin::Data data(s->model);
    double best = std::numeric_limits<double>::infinity();
    for (const std::vector<double>& q : robot.calculate_IK(s->targets[0].matrix()).Q) {
      Eigen::VectorXd x = Eigen::VectorXd::Zero(s->model.dof());
      for (int i = 0; i < 6; ++i) x[a.q_index[i]] = q[static_cast<std::size_t>(i)];
      armkin::forward_kinematics(s->model, data, x);
      best = std::min(best, (data.T_root_frame[static_cast<std::size_t>(tip)].translation() -
                             s->targets[0].translation())
                                .norm());
    }
    if (!(best < 1e-6)) {
      st.SkipWithError("EAIK's solutions miss the target: the H-P conversion is wrong");
      return;
    }
    std::size_t i = 0, solutions = 0;
    for (auto _ : st) {
      const IKS::IK_Solution r = robot.calculate_IK(s->targets[i++ % kTargets].matrix());
      solutions += r.Q.size();
      benchmark::DoNotOptimize(r.Q.data());
    }
    st.counters["solutions"] =
        static_cast<double>(solutions) / static_cast<double>(st.iterations());
    st.SetLabel(robot.get_kinematic_family());
  });
#endif
  benchmark::RegisterBenchmark(("kdl_lma/" + arm.name).c_str(), [s](benchmark::State& st) {
    KDL::ChainIkSolverPos_LMA ik(s->chain);
    KDL::JntArray q0(s->chain.getNrOfJoints()), q(s->chain.getNrOfJoints());
    std::size_t i = 0;
    for (auto _ : st) {
      benchmark::DoNotOptimize(ik.CartToJnt(q0, kdl_frame(s->targets[i++ % kTargets]), q));
    }
  });
}

const bool registered = [] {
  for (const Arm& arm : {Arm{"ur5", "ur5.urdf", "base_link", "tool0"},
                         Arm{"kr210", "kuka_kr210.urdf", "base_link", "tool0"},
                         Arm{"irb2400", "abb_irb2400.urdf", "base_link", "tool0"},
                         Arm{"panda_q7_locked", "panda.urdf", "panda_link0", "panda_hand_tcp",
                             "panda_joint7", 0.6}}) {
    register_arm(arm);
  }
  return true;
}();

}  // namespace
