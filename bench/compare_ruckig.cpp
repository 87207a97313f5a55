// armkin's jerk-limited time-optimal plan against Ruckig's (a peer built from a fetched source
// tree: -DARMKIN_RUCKIG_DIR=<ruckig checkout>, never vendored), one run, the same 256 random
// 7-DoF rest-to-rest problems with Panda-like limits. Counters: the largest relative difference
// of the two durations (both are time-optimal, so they should agree) and the mean duration.
//   compare_ruckig --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <ruckig/ruckig.hpp>
#include <stdexcept>
#include <vector>

#include "armkin/motion/joint_trajectory.hpp"

namespace {

constexpr int kDof = 7;

struct Problems {
  std::vector<std::vector<Eigen::VectorXd>> waypoints;
  armkin::JointMotionLimits limits;
  std::vector<ruckig::InputParameter<kDof>> inputs;
};

const Problems& problems() {
  static const Problems p = [] {
    Problems out;
    out.limits.velocity.resize(kDof);
    out.limits.velocity << 2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61;  // Panda, rad/s
    out.limits.acceleration = 7.5 * Eigen::VectorXd::Ones(kDof);
    out.limits.jerk = 3750.0 * Eigen::VectorXd::Ones(kDof);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-2.5, 2.5);
    for (int k = 0; k < 256; ++k) {
      Eigen::VectorXd a(kDof), b(kDof);
      ruckig::InputParameter<kDof> in;
      for (int i = 0; i < kDof; ++i) {
        a[i] = u(rng);
        b[i] = u(rng);
        in.current_position[static_cast<size_t>(i)] = a[i];
        in.target_position[static_cast<size_t>(i)] = b[i];
        in.max_velocity[static_cast<size_t>(i)] = out.limits.velocity[i];
        in.max_acceleration[static_cast<size_t>(i)] = out.limits.acceleration[i];
        in.max_jerk[static_cast<size_t>(i)] = out.limits.jerk[i];
      }
      out.waypoints.push_back({a, b});
      out.inputs.push_back(in);
    }
    return out;
  }();
  return p;
}

/// Largest relative difference of the durations over all problems, and their mean (s).
void agreement(benchmark::State& state) {
  const Problems& p = problems();
  ruckig::Ruckig<kDof> otg;
  ruckig::Trajectory<kDof> traj;
  double worst = 0.0, sum = 0.0;
  for (size_t k = 0; k < p.inputs.size(); ++k) {
    if (otg.calculate(p.inputs[k], traj) != ruckig::Result::Working) {
      throw std::runtime_error("Ruckig failed on a benchmark problem");
    }
    const double ours = armkin::JointTrajectory::plan(p.waypoints[k], p.limits).duration();
    worst = std::max(worst, std::abs(ours - traj.get_duration()) / traj.get_duration());
    sum += ours;
  }
  state.counters["duration_rel_diff_max"] = worst;
  state.counters["duration_mean_s"] = sum / static_cast<double>(p.inputs.size());
}

void BM_ArmkinJerk7DofRestToRest(benchmark::State& state) {
  const Problems& p = problems();
  size_t k = 0;
  for (auto _ : state) {
    armkin::JointTrajectory traj =
        armkin::JointTrajectory::plan(p.waypoints[k++ % p.waypoints.size()], p.limits);
    benchmark::DoNotOptimize(traj);
  }
  agreement(state);
}
BENCHMARK(BM_ArmkinJerk7DofRestToRest);

void BM_RuckigJerk7DofRestToRest(benchmark::State& state) {
  const Problems& p = problems();
  ruckig::Ruckig<kDof> otg;
  ruckig::Trajectory<kDof> traj;
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(otg.calculate(p.inputs[k++ % p.inputs.size()], traj));
    benchmark::DoNotOptimize(traj);
  }
}
BENCHMARK(BM_RuckigJerk7DofRestToRest);

}  // namespace
