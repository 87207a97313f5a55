// Random joint-space problems against the invariants of every trajectory: within the speed,
// acceleration and jerk limits (1e-9 relative) and between the waypoints (so within the joint
// limits), pieces that join continuously, position/velocity/acceleration consistent by finite
// differences, waypoints hit exactly, and time-optimal segments as long as the closed form of the
// slowest joint's S-curve (or trapezoid). 100,000 problems per run (about a second in Release);
// ARMKIN_MOTION_PROBLEMS=N runs N, ARMKIN_TEST_SEED changes the seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <vector>

#include "armkin/motion/joint_trajectory.hpp"
#include "robot_catalog.hpp"

namespace armkin {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kRel = 1e-9;

/// Minimum rest-to-rest time over d under v, a, j (j = inf: trapezoid), by cases.
double closed_form_time(double d, double v, double a, double j) {
  d = std::abs(d);
  if (d == 0.0) return 0.0;
  if (std::isinf(j)) return d >= v * v / a ? d / v + v / a : 2.0 * std::sqrt(d / a);
  const bool a_at_v = v * j >= a * a;
  const double d_at_v = a_at_v ? v * (v / a + a / j) : 2.0 * v * std::sqrt(v / j);
  if (d >= d_at_v) return a_at_v ? d / v + v / a + a / j : d / v + 2.0 * std::sqrt(v / j);
  if (d >= 2.0 * a * a * a / (j * j)) return a / j + std::sqrt(a * a / (j * j) + 4.0 * d / a);
  return 4.0 * std::cbrt(d / (2.0 * j));
}

int problem_count() {
  const char* text = std::getenv("ARMKIN_MOTION_PROBLEMS");
  const int n = text != nullptr ? std::atoi(text) : 0;
  return n > 0 ? n : 100000;
}

struct Problem {
  std::vector<Eigen::VectorXd> waypoints;
  JointMotionLimits limits;
  JointTrajectoryOptions options;
};

Problem random_problem(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto log_uniform = [&](double lo, double hi) { return lo * std::pow(hi / lo, u(rng)); };
  Problem p;
  const int dof = 1 + static_cast<int>(rng() % 7);
  const int count = 2 + static_cast<int>(rng() % 4);
  p.options.profile = static_cast<TrajectoryProfile>(rng() % 3);
  p.limits = JointMotionLimits::uniform(dof, 1.0, 1.0, 1.0);
  for (int i = 0; i < dof; ++i) {
    p.limits.velocity[i] = rng() % 10 == 0 ? kInf : log_uniform(0.05, 10.0);
    p.limits.acceleration[i] = log_uniform(0.1, 50.0);
    p.limits.jerk[i] = log_uniform(0.5, 1000.0);
    if (p.options.profile == TrajectoryProfile::jerk && rng() % 10 == 0) {
      p.limits.acceleration[i] = kInf;
    }
  }
  Eigen::VectorXd q = Eigen::VectorXd::Zero(dof);
  for (int k = 0; k < count; ++k) {
    if (k > 0 && rng() % 8 != 0) {  // one in eight: a repeated waypoint
      for (int i = 0; i < dof; ++i) {
        const int kind = static_cast<int>(rng() % 10);
        const double size = kind == 0   ? 0.0
                            : kind == 1 ? log_uniform(1e-9, 1e-4)
                                        : log_uniform(1e-3, 4.0);
        q[i] += u(rng) < 0.5 ? -size : size;
      }
    }
    p.waypoints.push_back(q);
  }
  if (p.options.profile == TrajectoryProfile::quintic && rng() % 2 == 0) {
    p.options.duration = 0.0;  // the shortest; else stretched below
  }
  return p;
}

/// Value of piece `p` and its derivatives at local time s.
void piece_at(const MotionPiece& p, double s, double& x, double& v, double& a) {
  const auto& c = p.c;
  x = c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))));
  v = c[1] + s * (2 * c[2] + s * (3 * c[3] + s * (4 * c[4] + s * 5 * c[5])));
  a = 2 * c[2] + s * (6 * c[3] + s * (12 * c[4] + s * 20 * c[5]));
}

TEST(JointTrajectoryProperties, RandomProblemsKeepEveryInvariant) {
  std::mt19937_64 rng(testing::test_seed());
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int problems = problem_count();
  int failures = 0;
  for (int n = 0; n < problems && failures < 5; ++n) {
    Problem p = random_problem(rng);
    const int dof = static_cast<int>(p.waypoints[0].size());
    bool stretched = false;
    if (p.options.profile == TrajectoryProfile::quintic && rng() % 2 == 0) {
      const JointTrajectory shortest = JointTrajectory::plan(p.waypoints, p.limits, p.options);
      p.options.duration = shortest.duration() * (1.0 + 3.0 * u(rng));
      stretched = true;
    }
    const JointTrajectory traj = JointTrajectory::plan(p.waypoints, p.limits, p.options);
    const std::string where =
        (::testing::Message() << "problem " << n << " (" << to_string(p.options.profile) << ", dof "
                              << dof << ", " << p.waypoints.size() << " waypoints)")
            .GetString();
    const bool jerk_limited = p.options.profile != TrajectoryProfile::trapezoid;
    const auto& times = traj.waypoint_times();
    // Segment times: time-optimal = the slowest joint's closed form.
    for (size_t k = 0; k + 1 < p.waypoints.size(); ++k) {
      if (p.options.profile == TrajectoryProfile::quintic) break;
      double expected = 0.0;
      for (int i = 0; i < dof; ++i) {
        expected =
            std::max(expected, closed_form_time(p.waypoints[k + 1][i] - p.waypoints[k][i],
                                                p.limits.velocity[i], p.limits.acceleration[i],
                                                jerk_limited ? p.limits.jerk[i] : kInf));
      }
      const double got = times[k + 1] - times[k];
      if (std::abs(got - expected) > 1e-9 * std::max(expected, 1e-3)) {
        ADD_FAILURE() << where << ": segment " << k << " takes " << got << " s, closed form "
                      << expected;
        ++failures;
      }
    }
    if (stretched) {
      EXPECT_NEAR(traj.duration(), p.options.duration, 1e-9 * traj.duration());
    }
    Eigen::VectorXd q(dof), qd(dof), qdd(dof), qj(dof);
    // Waypoints exactly, at rest.
    for (size_t k = 0; k < p.waypoints.size(); ++k) {
      traj.evaluate(times[k], q, qd, qdd);
      if (q != p.waypoints[k] || qd.cwiseAbs().maxCoeff() > 1e-9) {
        ADD_FAILURE() << where << ": waypoint " << k << " is " << q.transpose() << ", expected "
                      << p.waypoints[k].transpose() << " (speed " << qd.transpose() << ")";
        ++failures;
      }
    }
    // Pieces join: position, speed and acceleration (jerk-limited profiles) continuous.
    for (int i = 0; i < dof; ++i) {
      const auto pieces = traj.pieces(i);
      const double scale = std::max(1.0, p.waypoints.back().cwiseAbs().maxCoeff() +
                                             p.waypoints.front().cwiseAbs().maxCoeff());
      for (size_t m = 0; m + 1 < pieces.size(); ++m) {
        double x, v, a;
        piece_at(pieces[m], pieces[m + 1].start - pieces[m].start, x, v, a);
        const auto& c = pieces[m + 1].c;
        const double da = std::abs(a - 2.0 * c[2]);
        if (std::abs(x - c[0]) > 1e-12 * scale ||
            std::abs(v - c[1]) > 1e-9 * std::min(p.limits.velocity[i], 1e3) ||
            (jerk_limited && da > 1e-9 * std::min(p.limits.acceleration[i], 1e4))) {
          ADD_FAILURE() << where << ": joint " << i << " pieces " << m << "/" << m + 1
                        << " jump by " << x - c[0] << ", " << v - c[1] << ", " << a - 2.0 * c[2];
          ++failures;
          break;
        }
      }
    }
    // Every joint arrives together: no joint comes to rest before its segment's end (1e-9).
    for (int i = 0; i < dof; ++i) {
      for (const MotionPiece& piece : traj.pieces(i)) {
        const bool holds =
            std::all_of(piece.c.begin() + 1, piece.c.end(), [](double c) { return c == 0.0; });
        const auto next = std::upper_bound(times.begin(), times.end(), piece.start);
        if (!holds || next == times.end() || piece.start == *(next - 1)) continue;
        if (*next - piece.start > 1e-9 * (*next - *(next - 1))) {
          ADD_FAILURE() << where << ": joint " << i << " rests from " << piece.start
                        << " s, before its segment ends at " << *next << " s";
          ++failures;
        }
      }
    }
    // Samples: limits, between the waypoints, finite differences.
    const double h = 1e-6 * std::max(traj.duration(), 1e-3);
    for (int s = 0; s < 24; ++s) {
      const double t = u(rng) * traj.duration();
      traj.evaluate(t, q, qd, qdd, qj);
      const size_t seg = std::min<size_t>(
          std::upper_bound(times.begin(), times.end(), t) - times.begin(), times.size() - 1);
      const Eigen::VectorXd& from = p.waypoints[seg == 0 ? 0 : seg - 1];
      const Eigen::VectorXd& to = p.waypoints[seg];
      Eigen::VectorXd qp(dof), qm(dof), vp(dof), vm(dof), ap(dof), am(dof);
      traj.evaluate(t + h, qp, vp, ap);
      traj.evaluate(t - h, qm, vm, am);
      for (int i = 0; i < dof; ++i) {
        const double lo = std::min(from[i], to[i]), hi = std::max(from[i], to[i]);
        const double span = std::max(hi - lo, 1e-300);
        const double a_max =
            std::isinf(p.limits.acceleration[i]) ? 1e300 : p.limits.acceleration[i];
        const double j_bound = jerk_limited ? std::max(std::abs(qj[i]), p.limits.jerk[i]) : 0.0;
        bool ok = q[i] >= lo - kRel * span && q[i] <= hi + kRel * span &&
                  std::abs(qd[i]) <= p.limits.velocity[i] * (1 + kRel) &&
                  std::abs(qdd[i]) <= p.limits.acceleration[i] * (1 + kRel);
        if (p.options.profile == TrajectoryProfile::jerk) {
          ok = ok && std::abs(qj[i]) <= p.limits.jerk[i] * (1 + kRel);
        }
        // |q(t+h) - q(t-h) - 2h v| <= (max |q''| near t) h^2, plus the rounding of q.
        const double a_near = jerk_limited && std::isfinite(p.limits.jerk[i])
                                  ? std::min(a_max, std::abs(qdd[i]) + j_bound * h)
                                  : a_max;
        const double fd_v = (qp[i] - qm[i]) - 2.0 * h * qd[i];
        ok = ok && std::abs(fd_v) <= a_near * h * h * (1 + 1e-6) + 1e-14 * (1.0 + std::abs(q[i]));
        if (jerk_limited) {
          const double fd_a = (vp[i] - vm[i]) - 2.0 * h * qdd[i];
          ok = ok && std::abs(fd_a) <= 2.0 * j_bound * h * h + 1e-12 * p.limits.velocity[i];
        }
        if (!ok) {
          ADD_FAILURE() << where << ": joint " << i << " at t = " << t << ": q " << q[i] << " in ["
                        << lo << ", " << hi << "], v " << qd[i] << " (limit "
                        << p.limits.velocity[i] << "), a " << qdd[i] << " (limit "
                        << p.limits.acceleration[i] << "), j " << qj[i] << " (limit "
                        << p.limits.jerk[i] << "), fd_v " << fd_v << ", waypoint times "
                        << ::testing::PrintToString(times) << ", duration " << traj.duration();
          ++failures;
          break;
        }
      }
    }
  }
}

}  // namespace
}  // namespace armkin
