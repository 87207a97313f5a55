// Joint-space trajectories: the closed forms of the rest-to-rest profiles, the edge cases
// (start = goal, zero-length segments, waypoints outside the limits), exact waypoints, velocity
// limits from the URDF, evaluation without allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "alloc_counter.hpp"
#include "armkin/error.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/io/urdf_limits.hpp"
#include "armkin/motion/joint_trajectory.hpp"
#include "armkin/robots/registry.hpp"
#include "armkin/robots/rrp.hpp"
#include "robot_catalog.hpp"

namespace armkin {
namespace {

using testing::error_of;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// The textbook minimum time of a rest-to-rest S-curve over d, case by case (independent of the
/// library's peak-speed formulation).
double scurve_time_closed_form(double d, double v, double a, double j) {
  const bool a_reached_at_v = v * j >= a * a;
  // Distance needed to reach v and stop again.
  const double d_at_v = a_reached_at_v ? v * (v / a + a / j) : 2.0 * v * std::sqrt(v / j);
  if (d >= d_at_v) return a_reached_at_v ? d / v + v / a + a / j : d / v + 2.0 * std::sqrt(v / j);
  const double d_at_a = 2.0 * a * a * a / (j * j);  // peak acceleration a, no constant phase
  if (d >= d_at_a) return a / j + std::sqrt(a * a / (j * j) + 4.0 * d / a);
  return 4.0 * std::cbrt(d / (2.0 * j));
}

TEST(MotionProfile, SCurveDurationMatchesClosedFormInEveryCase) {
  struct Case {
    double d, v, a, j;
  };
  // v and a reached; v reached, a not; a reached, v not; neither.
  for (const Case c : {Case{2.0, 1.0, 2.0, 10.0}, Case{2.0, 0.2, 2.0, 10.0},
                       Case{0.5, 10.0, 1.0, 10.0}, Case{0.001, 10.0, 5.0, 10.0}}) {
    const RestToRest r = fastest_rest_to_rest(c.d, c.v, c.a, c.j);
    EXPECT_NEAR(r.duration(), scurve_time_closed_form(c.d, c.v, c.a, c.j), 1e-12)
        << c.d << " " << c.v << " " << c.a << " " << c.j;
    EXPECT_LE(r.peak_velocity, c.v * (1 + 1e-12));
    EXPECT_LE(r.peak_acceleration, c.a * (1 + 1e-12));
  }
  // Trapezoid (j = inf): d/v + v/a with a cruise, 2 sqrt(d/a) without.
  EXPECT_NEAR(fastest_rest_to_rest(2.0, 1.0, 2.0, kInf).duration(), 2.0 + 0.5, 1e-12);
  EXPECT_NEAR(fastest_rest_to_rest(0.1, 1.0, 2.0, kInf).duration(), 2.0 * std::sqrt(0.05), 1e-12);
  // No acceleration limit: jerk and speed only.
  EXPECT_NEAR(fastest_rest_to_rest(0.001, 10.0, kInf, 10.0).duration(),
              4.0 * std::cbrt(0.001 / 20.0), 1e-12);
  EXPECT_EQ(fastest_rest_to_rest(0.0, 1.0, 1.0, 1.0).duration(), 0.0);
}

TEST(MotionProfile, StretchedProfileTakesTheGivenTimeAndEndsAtTheGoal) {
  for (double j : {10.0, kInf}) {
    for (double d : {-0.7, 1e-6, 0.3, 3.0}) {
      for (double T : {2.0, 5.0, 40.0}) {
        const RestToRest r = rest_to_rest_in(d, T, 1.0, 2.0, j);
        if (fastest_rest_to_rest(d, 1.0, 2.0, j).duration() > T) continue;
        EXPECT_NEAR(r.duration(), T, 1e-9 * T) << d << " " << T << " " << j;
        std::vector<MotionPiece> pieces;
        append_rest_to_rest(r, 1.0, d, 0.0, pieces);
        const MotionPiece& last = pieces.back();
        const double s = T - last.start;
        const auto& c = last.c;
        EXPECT_NEAR(c[0] + s * (c[1] + s * (c[2] + s * c[3])), 1.0 + d, 1e-12);
      }
    }
  }
}

std::vector<Eigen::VectorXd> points(std::initializer_list<std::initializer_list<double>> rows) {
  std::vector<Eigen::VectorXd> out;
  for (auto row : rows) {
    Eigen::VectorXd v(static_cast<Eigen::Index>(row.size()));
    int i = 0;
    for (double x : row) v[i++] = x;
    out.push_back(v);
  }
  return out;
}

TEST(JointTrajectory, StartEqualsGoalTakesNoTimeAndHolds) {
  const auto w = points({{0.1, -0.2}, {0.1, -0.2}});
  const JointMotionLimits lim = JointMotionLimits::uniform(2, 1.0, 2.0, 10.0);
  for (auto profile :
       {TrajectoryProfile::quintic, TrajectoryProfile::trapezoid, TrajectoryProfile::jerk}) {
    JointTrajectoryOptions o;
    o.profile = profile;
    const JointTrajectory traj = JointTrajectory::plan(w, lim, o);
    EXPECT_EQ(traj.duration(), 0.0);
    Eigen::VectorXd q(2), qd(2), qdd(2);
    traj.evaluate(3.0, q, qd, qdd);
    EXPECT_EQ(q, w[0]);
    EXPECT_EQ(qd, Eigen::VectorXd::Zero(2));
    EXPECT_EQ(traj.sample_times(100.0), std::vector<double>{0.0});
  }
  // A single waypoint, quintic with a duration: holds still that long.
  JointTrajectoryOptions o;
  o.profile = TrajectoryProfile::quintic;
  o.duration = 1.5;
  const JointTrajectory hold = JointTrajectory::plan(std::span(w).first(1), lim, o);
  EXPECT_EQ(hold.duration(), 1.5);
  EXPECT_EQ(hold.position(0.7), w[0]);
  EXPECT_EQ(hold.sample_times(2.0), (std::vector<double>{0.0, 0.5, 1.0, 1.5}));
}

TEST(JointTrajectory, ZeroLengthSegmentsTakeNoTimeAndWaypointsAreHitExactly) {
  const auto w = points({{0.0, 1.0}, {0.5, 1.0}, {0.5, 1.0}, {0.5, -0.25}, {-0.3, 0.4}});
  const JointMotionLimits lim = JointMotionLimits::uniform(2, 1.0, 2.0, 10.0);
  for (auto profile :
       {TrajectoryProfile::quintic, TrajectoryProfile::trapezoid, TrajectoryProfile::jerk}) {
    JointTrajectoryOptions o;
    o.profile = profile;
    const JointTrajectory traj = JointTrajectory::plan(w, lim, o);
    const auto& times = traj.waypoint_times();
    ASSERT_EQ(times.size(), w.size());
    EXPECT_EQ(times[1], times[2]) << to_string(profile);
    for (size_t k = 0; k < w.size(); ++k) {
      Eigen::VectorXd q(2), qd(2), qdd(2);
      traj.evaluate(times[k], q, qd, qdd);
      EXPECT_EQ(q, w[k]) << to_string(profile) << " waypoint " << k;
      EXPECT_LT(qd.norm(), 1e-12);
    }
  }
}

TEST(JointTrajectory, BadInputIsOneClearError) {
  const Model rrp = make_rrp_model();
  const JointMotionLimits lim = default_motion_limits(rrp);
  auto w = points({{0.0, 0.0, 0.0}, {0.1, 3.0, 0.0}});
  EXPECT_CONTAINS(error_of([&] { (void)JointTrajectory::plan(w, lim, {}, &rrp); }),
                  "waypoint 1: joint 'theta2' = 3 rad is outside its limits");
  w = points({{0.0, 0.0, 0.0}, {0.1, 0.0}});
  EXPECT_CONTAINS(error_of([&] { (void)JointTrajectory::plan(w, lim, {}, &rrp); }),
                  "waypoint 1 has 2 values, expected 3");
  w = points({{0.0, 0.0, 0.0}, {0.1, NAN, 0.0}});
  EXPECT_CONTAINS(error_of([&] { (void)JointTrajectory::plan(w, lim, {}, &rrp); }),
                  "waypoint 1: joint 'theta2' is nan, expected a finite value");
  EXPECT_CONTAINS(error_of([&] { (void)JointTrajectory::plan({}, lim); }),
                  "expected at least one waypoint");
  w = points({{0.0, 0.0, 0.0}, {0.1, 0.2, 0.0}});
  JointMotionLimits bad = lim;
  bad.acceleration[1] = 0.0;
  EXPECT_CONTAINS(error_of([&] { (void)JointTrajectory::plan(w, bad, {}, &rrp); }),
                  "acceleration limit of joint 'theta2' is 0, expected a value > 0");
  bad = lim;
  bad.acceleration[0] = kInf;
  JointTrajectoryOptions trapezoid;
  trapezoid.profile = TrajectoryProfile::trapezoid;
  EXPECT_CONTAINS(error_of([&] { (void)JointTrajectory::plan(w, bad, trapezoid, &rrp); }),
                  "trapezoid profile needs a finite acceleration limit for joint 'theta1'");
  bad.jerk[0] = kInf;
  EXPECT_CONTAINS(error_of([&] { (void)JointTrajectory::plan(w, bad, {}, &rrp); }),
                  "needs a finite acceleration or jerk limit for joint 'theta1'");
  JointTrajectoryOptions quintic;
  quintic.profile = TrajectoryProfile::quintic;
  quintic.duration = 0.01;
  EXPECT_CONTAINS(error_of([&] { (void)JointTrajectory::plan(w, lim, quintic, &rrp); }),
                  "the motion needs at least");
  quintic.segment_durations = {0.01};
  EXPECT_CONTAINS(error_of([&] { (void)JointTrajectory::plan(w, lim, quintic, &rrp); }),
                  "segment 0 (0 -> 1) needs at least");
  quintic.segment_durations = {1.0, 2.0};
  EXPECT_CONTAINS(error_of([&] { (void)JointTrajectory::plan(w, lim, quintic, &rrp); }),
                  "2 segment durations given, expected 1");
  const JointTrajectory traj = JointTrajectory::plan(w, lim, {}, &rrp);
  EXPECT_CONTAINS(error_of([&] { (void)traj.position(NAN); }), "evaluation time is NaN");
  EXPECT_CONTAINS(error_of([&] { (void)traj.sample_times(0.0); }), "sample rate is 0");
  EXPECT_EQ(parse_trajectory_profile("trapezoid"), TrajectoryProfile::trapezoid);
  EXPECT_CONTAINS(error_of([] { (void)parse_trajectory_profile("cubic"); }),
                  "expected quintic, trapezoid or jerk");
}

TEST(JointTrajectory, QuinticTakesTheGivenDurations) {
  const auto w = points({{0.0}, {1.0}, {1.0}, {3.0}});
  const JointMotionLimits lim = JointMotionLimits::uniform(1, 2.0, 100.0, kInf);
  JointTrajectoryOptions o;
  o.profile = TrajectoryProfile::quintic;
  o.duration = 6.0;
  JointTrajectory traj = JointTrajectory::plan(w, lim, o);
  EXPECT_DOUBLE_EQ(traj.duration(), 6.0);
  // Shared in proportion to the shortest times (speed-bound here: 1.875 d / v).
  EXPECT_NEAR(traj.waypoint_times()[1], 2.0, 1e-12);
  o.segment_durations = {1.5, 0.5, 2.5};
  traj = JointTrajectory::plan(w, lim, o);
  EXPECT_EQ(traj.waypoint_times(), (std::vector<double>{0.0, 1.5, 2.0, 4.5}));
  EXPECT_EQ(traj.position(1.75), w[1]);  // a zero-length segment with a time: holds still
  EXPECT_NEAR(traj.position(0.75)[0], 0.5, 1e-15);  // the quintic's midpoint
  o.segment_durations = {1.5, 0.0, 0.0};            // 0: the shortest
  traj = JointTrajectory::plan(w, lim, o);
  EXPECT_EQ(traj.waypoint_times(), (std::vector<double>{0.0, 1.5, 1.5, 1.5 + 1.875}));
}

TEST(JointTrajectory, JointsArriveTogether) {
  const auto w = points({{0.0, 0.0, 0.0}, {2.0, 0.1, -1e-7}});
  const JointMotionLimits lim = JointMotionLimits::uniform(3, 1.0, 2.0, 10.0);
  const JointTrajectory traj = JointTrajectory::plan(w, lim);
  const double T = traj.duration();
  EXPECT_NEAR(T, scurve_time_closed_form(2.0, 1.0, 2.0, 10.0), 1e-12);
  // Every joint still moves until just before T.
  Eigen::VectorXd q(3), qd(3), qdd(3);
  traj.evaluate(T * 0.99, q, qd, qdd);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NE(q[i], w[1][i]) << i;
    EXPECT_LT(std::abs(q[i] - w[1][i]), 0.01 * std::abs(w[1][i])) << i;
  }
}

TEST(JointTrajectory, VelocityLimitsComeFromTheUrdf) {
  const std::string file = testing::robot_file("ur5.urdf");
  const Model ur5 = load_urdf_file(file, {"base_link", "tool0"});
  const Eigen::VectorXd v = urdf_velocity_limits_file(file, ur5);
  EXPECT_EQ(v[0], 3.15);
  EXPECT_EQ(v[5], 3.2);
  const JointMotionLimits lim = default_motion_limits(ur5, v);
  EXPECT_EQ(lim.velocity[3], 3.2);
  EXPECT_EQ(lim.acceleration[3], kDefaultAccelerationPerSpeed * 3.2);
  // velocity="0" (urdfdom's reading of a missing value) is no limit; the defaults step in.
  const std::string dh_file = testing::robot_file("ur5_dh.urdf");
  const Model dh = load_urdf_file(dh_file, {"base_link", "flange"});
  EXPECT_TRUE(std::isinf(urdf_velocity_limits_file(dh_file, dh)[0]));
  EXPECT_EQ(default_motion_limits(dh, urdf_velocity_limits_file(dh_file, dh)).velocity[0],
            kDefaultAngularSpeed);
  const Model rrp = make_rrp_model();
  EXPECT_EQ(default_motion_limits(rrp).velocity[2], kDefaultLinearSpeed);
  EXPECT_CONTAINS(error_of([&] { (void)urdf_velocity_limits_file(dh_file, ur5); }),
                  "no joint 'shoulder_pan_joint'");
  EXPECT_CONTAINS(error_of([&] { (void)default_motion_limits(rrp, v); }),
                  "6 speed limits given, expected 3");
  // A long UR5 move is bound by the URDF's 3.15 rad/s.
  Eigen::VectorXd a = Eigen::VectorXd::Zero(6), b = a;
  b[0] = 6.0;
  const std::vector<Eigen::VectorXd> w = {a, b};
  JointTrajectoryOptions o;
  o.profile = TrajectoryProfile::trapezoid;
  const JointTrajectory traj = JointTrajectory::plan(w, lim, o, &ur5);
  EXPECT_NEAR(traj.duration(), 6.0 / 3.15 + 3.15 / lim.acceleration[0], 1e-12);
}

TEST(JointTrajectory, EvaluationDoesNotAllocate) {
  const Model model = make_builtin_robot("rrp");
  Eigen::VectorXd a(3), b(3), c(3);
  a << 0.0, 0.0, 0.0;
  b << 1.0, 0.5, 0.1;
  c << -1.0, 0.2, 0.05;
  const std::vector<Eigen::VectorXd> w = {a, b, c};
  const JointTrajectory traj = JointTrajectory::plan(w, default_motion_limits(model), {}, &model);
  Eigen::VectorXd q(3), qd(3), qdd(3), qddd(3);
  const long before = testing::thread_allocations();
  double sum = 0.0;
  for (int k = 0; k <= 1000; ++k) {
    traj.evaluate(traj.duration() * k / 1000.0, q, qd, qdd, qddd);
    sum += q.sum() + qd.sum() + qdd.sum() + qddd.sum();
  }
  if (testing::counts_allocations()) {
    EXPECT_EQ(testing::thread_allocations(), before);
  }
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace armkin
