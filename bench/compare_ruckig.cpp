// armkin's jerk-limited time-optimal plan against Ruckig's (a peer built from a fetched source
// tree: -DARMKIN_RUCKIG_DIR=<ruckig checkout>, never vendored), one run, bench_motion's 256 random
// 7-DoF rest-to-rest problems with Panda-like limits (jerk_problems.hpp). Counters: the largest
// relative difference of the two durations (both are time-optimal, so they should agree) and the
// mean duration.
//   compare_ruckig --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <ruckig/ruckig.hpp>
#include <stdexcept>
#include <vector>

#include "armkin/motion/joint_trajectory.hpp"
#include "jerk_problems.hpp"

namespace {

constexpr int kDof = armkin_bench::kJerkDof;

/// bench_motion's problems (jerk_problems.hpp), and the same as Ruckig inputs.
struct Problems {
  const std::vector<std::vector<Eigen::VectorXd>>& waypoints;
  const armkin::JointMotionLimits& limits;
  std::vector<ruckig::InputParameter<kDof>> inputs;
};

const Problems& problems() {
  static const Problems p = [] {
    const armkin_bench::JerkProblems& jp = armkin_bench::jerk_problems();
    Problems out{jp.waypoints, jp.limits, {}};
    for (const std::vector<Eigen::VectorXd>& w : jp.waypoints) {
      ruckig::InputParameter<kDof> in;
      for (int i = 0; i < kDof; ++i) {
        const auto d = static_cast<size_t>(i);
        in.current_position[d] = w[0][i];
        in.target_position[d] = w[1][i];
        in.max_velocity[d] = jp.limits.velocity[i];
        in.max_acceleration[d] = jp.limits.acceleration[i];
        in.max_jerk[d] = jp.limits.jerk[i];
      }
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
