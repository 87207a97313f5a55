// Motion planning: a 7-DoF time-optimal jerk-limited trajectory between two rest states (random
// distances and Panda-like limits, one plan per iteration), evaluating it at one time, and a
// 1,000-sample Cartesian line of the UR5 tool with IK at every sample, and a path of lines, an arc
// and a blended corner. Report medians:
//   bench_motion --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
// (Ruckig's published figure for the first case: about 9 us mean for 7 DoF on a desktop CPU.)
#include <benchmark/benchmark.h>

#include <vector>

#include "armkin/data.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/motion/cartesian_path.hpp"
#include "armkin/motion/joint_trajectory.hpp"
#include "jerk_problems.hpp"

namespace {

using armkin_bench::jerk_problems;
using Problems = armkin_bench::JerkProblems;

/// The UR5 of the Cartesian cases: its model, tool frame, start configuration and tool pose
/// there, default joint limits.
struct Ur5 {
  armkin::Model model = armkin::load_urdf_file(std::string(ARMKIN_DATA_DIR) + "/robots/ur5.urdf",
                                               {.base = "", .tip = "tool0"});
  int tool = model.tool_frame();
  Eigen::VectorXd q0 = (Eigen::VectorXd(6) << 0.2, -1.3, 1.6, -1.9, -1.5, 0.4).finished();
  Eigen::Isometry3d A = [this] {
    armkin::Data data(model);
    armkin::forward_kinematics(model, data, q0);
    return data.T_root_frame[static_cast<size_t>(tool)];
  }();
  armkin::JointMotionLimits limits = armkin::default_motion_limits(model);
};

const Ur5& ur5() {
  static const Ur5 arm;
  return arm;
}

/// The 1,000-sample line: 0.1375 m at 0.2 m/s, 1 m/s^2 (0.8875 s) sampled at 1126 Hz.
Eigen::Isometry3d line_goal() {
  Eigen::Isometry3d goal = ur5().A;
  goal.translation() += Eigen::Vector3d(0.1, -0.05, -0.08);
  return goal;
}
armkin::CartesianOptions line_options() {
  armkin::CartesianOptions o;
  o.max_speed = 0.2;
  o.max_acceleration = 1.0;
  o.rate_hz = 999.0 / (0.1374773 / 0.2 + 0.2 / 1.0);
  return o;
}

void BM_JerkLimited7DofRestToRest(benchmark::State& state) {
  const Problems& p = jerk_problems();
  size_t k = 0;
  for (auto _ : state) {
    armkin::JointTrajectory traj =
        armkin::JointTrajectory::plan(p.waypoints[k++ % p.waypoints.size()], p.limits);
    benchmark::DoNotOptimize(traj);
  }
}
BENCHMARK(BM_JerkLimited7DofRestToRest);

void BM_Evaluate7Dof(benchmark::State& state) {
  const Problems& p = jerk_problems();
  const armkin::JointTrajectory traj = armkin::JointTrajectory::plan(p.waypoints[0], p.limits);
  Eigen::VectorXd q(7), qd(7), qdd(7);
  double t = 0.0;
  const double dt = traj.duration() / 997.0;
  for (auto _ : state) {
    traj.evaluate(t, q, qd, qdd);
    benchmark::DoNotOptimize(q.data());
    t = t + dt > traj.duration() ? 0.0 : t + dt;
  }
}
BENCHMARK(BM_Evaluate7Dof);

void BM_Ur5CartesianLine1000Samples(benchmark::State& state) {
  const Ur5& arm = ur5();
  const std::vector<Eigen::Isometry3d> poses = {line_goal()};
  const armkin::CartesianOptions o = line_options();
  int samples = 0;
  for (auto _ : state) {
    const armkin::CartesianTrajectory c =
        armkin::plan_cartesian_path(arm.model, arm.tool, arm.q0, poses, arm.limits, o);
    samples = c.size();
    benchmark::DoNotOptimize(c.q.data());
  }
  state.counters["samples"] = samples;
}
BENCHMARK(BM_Ur5CartesianLine1000Samples)->Unit(benchmark::kMicrosecond);

/// The same line planned again and again into one trajectory (plan_cartesian_path's overload
/// that reuses the caller's storage), as a planning loop would.
void BM_Ur5CartesianLine1000SamplesReused(benchmark::State& state) {
  const Ur5& arm = ur5();
  const std::vector<armkin::CartesianWaypoint> path = {
      armkin::CartesianWaypoint::line(line_goal())};
  const armkin::CartesianOptions o = line_options();
  armkin::CartesianTrajectory c;
  for (auto _ : state) {
    armkin::plan_cartesian_path(arm.model, arm.tool, arm.q0, path, arm.limits, o, c);
    benchmark::DoNotOptimize(c.q.data());
  }
  state.counters["samples"] = c.size();
}
BENCHMARK(BM_Ur5CartesianLine1000SamplesReused)->Unit(benchmark::kMicrosecond);

/// The UR5 tool along a line, an arc through a via point and two more lines whose corner is
/// blended with a 20 mm radius, at 1 kHz (the samples counter says how many).
void BM_Ur5CartesianArcAndBlend(benchmark::State& state) {
  const Ur5& arm = ur5();
  const Eigen::Isometry3d& A = arm.A;
  const auto at = [&](double x, double y, double z) {
    Eigen::Isometry3d T = A;
    T.translation() += Eigen::Vector3d(x, y, z);
    return T;
  };
  const std::vector<armkin::CartesianWaypoint> path = {
      armkin::CartesianWaypoint::line(at(0.06, 0, 0)),
      armkin::CartesianWaypoint::arc(A.translation() + Eigen::Vector3d(0.09, 0.04, -0.01),
                                     at(0.1, 0.09, -0.03)),
      armkin::CartesianWaypoint::line(at(0.0, 0.09, -0.06)),
      armkin::CartesianWaypoint::line(at(0.0, 0.0, -0.06))};
  armkin::CartesianOptions o;
  o.max_speed = 0.2;
  o.rate_hz = 1000.0;
  o.blend_radius_m = 0.02;
  int samples = 0;
  for (auto _ : state) {
    const armkin::CartesianTrajectory c =
        armkin::plan_cartesian_path(arm.model, arm.tool, arm.q0, path, arm.limits, o);
    if (c.status != armkin::CartesianStatus::ok) state.SkipWithError(c.message.c_str());
    samples = c.size();
    benchmark::DoNotOptimize(c.q.data());
  }
  state.counters["samples"] = samples;
}
BENCHMARK(BM_Ur5CartesianArcAndBlend)->Unit(benchmark::kMicrosecond);

}  // namespace
