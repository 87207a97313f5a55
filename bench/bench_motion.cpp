// Motion planning: a 7-DoF time-optimal jerk-limited trajectory between two rest states (random
// distances and Panda-like limits, one plan per iteration), evaluating it at one time, and a
// 1,000-sample Cartesian line of the UR5 tool with IK at every sample, and a path of lines, an arc
// and a blended corner. Report medians:
//   bench_motion --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
// (Ruckig's published figure for the first case: about 9 us mean for 7 DoF on a desktop CPU.)
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "armkin/data.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/motion/cartesian_path.hpp"
#include "armkin/motion/joint_trajectory.hpp"

namespace {

/// Pairs of random 7-DoF rest states and their limits.
struct Problems {
  std::vector<std::vector<Eigen::VectorXd>> waypoints;
  armkin::JointMotionLimits limits;
};

const Problems& problems() {
  static const Problems p = [] {
    Problems out;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-2.5, 2.5);
    for (int k = 0; k < 256; ++k) {
      Eigen::VectorXd a(7), b(7);
      for (int i = 0; i < 7; ++i) {
        a[i] = u(rng);
        b[i] = u(rng);
      }
      out.waypoints.push_back({a, b});
    }
    out.limits.velocity.resize(7);
    out.limits.velocity << 2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61;  // Panda, rad/s
    out.limits.acceleration = 7.5 * Eigen::VectorXd::Ones(7);
    out.limits.jerk = 3750.0 * Eigen::VectorXd::Ones(7);
    return out;
  }();
  return p;
}

void BM_JerkLimited7DofRestToRest(benchmark::State& state) {
  const Problems& p = problems();
  size_t k = 0;
  for (auto _ : state) {
    armkin::JointTrajectory traj =
        armkin::JointTrajectory::plan(p.waypoints[k++ % p.waypoints.size()], p.limits);
    benchmark::DoNotOptimize(traj);
  }
}
BENCHMARK(BM_JerkLimited7DofRestToRest);

void BM_Evaluate7Dof(benchmark::State& state) {
  const Problems& p = problems();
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
  static const armkin::Model ur5 = armkin::load_urdf_file(
      std::string(ARMKIN_DATA_DIR) + "/robots/ur5.urdf", {.base = "", .tip = "tool0"});
  const int tool = ur5.tool_frame();
  Eigen::VectorXd q0(6);
  q0 << 0.2, -1.3, 1.6, -1.9, -1.5, 0.4;
  armkin::Data data(ur5);
  armkin::forward_kinematics(ur5, data, q0);
  Eigen::Isometry3d goal = data.T_root_frame[static_cast<size_t>(tool)];
  goal.translation() += Eigen::Vector3d(0.1, -0.05, -0.08);
  const std::vector<Eigen::Isometry3d> poses = {goal};
  armkin::CartesianOptions o;
  o.max_speed = 0.2;
  o.max_acceleration = 1.0;
  // 0.1375 m at 0.2 m/s, 1 m/s^2: 0.8875 s; sampled at 1126 Hz for 1,000 samples.
  o.rate_hz = 999.0 / (0.1374773 / 0.2 + 0.2 / 1.0);
  const armkin::JointMotionLimits limits = armkin::default_motion_limits(ur5);
  int samples = 0;
  for (auto _ : state) {
    const armkin::CartesianTrajectory c =
        armkin::plan_cartesian_path(ur5, tool, q0, poses, limits, o);
    samples = c.size();
    benchmark::DoNotOptimize(c.q.data());
  }
  state.counters["samples"] = samples;
}
BENCHMARK(BM_Ur5CartesianLine1000Samples)->Unit(benchmark::kMicrosecond);

/// The same line planned again and again into one trajectory (plan_cartesian_path's overload
/// that reuses the caller's storage), as a planning loop would.
void BM_Ur5CartesianLine1000SamplesReused(benchmark::State& state) {
  static const armkin::Model ur5 = armkin::load_urdf_file(
      std::string(ARMKIN_DATA_DIR) + "/robots/ur5.urdf", {.base = "", .tip = "tool0"});
  const int tool = ur5.tool_frame();
  Eigen::VectorXd q0(6);
  q0 << 0.2, -1.3, 1.6, -1.9, -1.5, 0.4;
  armkin::Data data(ur5);
  armkin::forward_kinematics(ur5, data, q0);
  Eigen::Isometry3d goal = data.T_root_frame[static_cast<size_t>(tool)];
  goal.translation() += Eigen::Vector3d(0.1, -0.05, -0.08);
  const std::vector<armkin::CartesianWaypoint> path = {armkin::CartesianWaypoint::line(goal)};
  armkin::CartesianOptions o;
  o.max_speed = 0.2;
  o.max_acceleration = 1.0;
  o.rate_hz = 999.0 / (0.1374773 / 0.2 + 0.2 / 1.0);  // 1,000 samples, as above
  const armkin::JointMotionLimits limits = armkin::default_motion_limits(ur5);
  armkin::CartesianTrajectory c;
  for (auto _ : state) {
    armkin::plan_cartesian_path(ur5, tool, q0, path, limits, o, c);
    benchmark::DoNotOptimize(c.q.data());
  }
  state.counters["samples"] = c.size();
}
BENCHMARK(BM_Ur5CartesianLine1000SamplesReused)->Unit(benchmark::kMicrosecond);

/// The UR5 tool along a line, an arc through a via point and two more lines whose corner is
/// blended with a 20 mm radius, at 1 kHz (the samples counter says how many).
void BM_Ur5CartesianArcAndBlend(benchmark::State& state) {
  static const armkin::Model ur5 = armkin::load_urdf_file(
      std::string(ARMKIN_DATA_DIR) + "/robots/ur5.urdf", {.base = "", .tip = "tool0"});
  const int tool = ur5.tool_frame();
  Eigen::VectorXd q0(6);
  q0 << 0.2, -1.3, 1.6, -1.9, -1.5, 0.4;
  armkin::Data data(ur5);
  armkin::forward_kinematics(ur5, data, q0);
  const Eigen::Isometry3d A = data.T_root_frame[static_cast<size_t>(tool)];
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
  const armkin::JointMotionLimits limits = armkin::default_motion_limits(ur5);
  int samples = 0;
  for (auto _ : state) {
    const armkin::CartesianTrajectory c =
        armkin::plan_cartesian_path(ur5, tool, q0, path, limits, o);
    if (c.status != armkin::CartesianStatus::ok) state.SkipWithError(c.message.c_str());
    samples = c.size();
    benchmark::DoNotOptimize(c.q.data());
  }
  state.counters["samples"] = samples;
}
BENCHMARK(BM_Ur5CartesianArcAndBlend)->Unit(benchmark::kMicrosecond);

}  // namespace
