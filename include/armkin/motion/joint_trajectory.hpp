#pragma once
// Joint-space trajectories through waypoints, evaluated analytically at any time.
#include <Eigen/Core>
#include <span>
#include <string_view>
#include <vector>

#include "armkin/model.hpp"
#include "armkin/motion/limits.hpp"
#include "armkin/motion/profile.hpp"

namespace armkin {

/// How each segment between two waypoints is timed.
enum class TrajectoryProfile {
  quintic,    ///< quintic polynomial per joint; duration given or the shortest within the limits
  trapezoid,  ///< time-optimal under speed and acceleration limits (jerk unlimited)
  jerk,       ///< time-optimal under speed, acceleration and jerk limits (7-phase S-curve)
};

/// "quintic", "trapezoid" or "jerk".
std::string_view to_string(TrajectoryProfile profile);
/// The profile named by to_string; throws Error listing the names otherwise.
TrajectoryProfile parse_trajectory_profile(std::string_view name);

/// Options of JointTrajectory::plan.
struct JointTrajectoryOptions {
  TrajectoryProfile profile = TrajectoryProfile::jerk;
  /// Quintic only: total time, s, shared among the segments in proportion to their shortest
  /// times; 0: every segment as short as the limits allow.
  double duration = 0.0;
  /// Quintic only: one time per segment, s (overrides duration); 0 for a segment: its shortest.
  std::vector<double> segment_durations;
};

/// A motion of every joint through a list of waypoints, starting and ending at rest, and at rest
/// at each waypoint (every joint arrives together). Each joint is a list of polynomial pieces, so
/// evaluation is analytic and allocation-free. Between two waypoints each joint moves
/// monotonically, so a motion between waypoints within the joint limits stays within them.
class JointTrajectory {
 public:
  /// Plans through `waypoints` (each of size dof: rad, m; the first is the start) under `limits`.
  /// Consecutive equal waypoints take no time; a single waypoint (or all equal) gives a motion of
  /// duration 0 (quintic with a duration: holds still that long). With a model, each waypoint must
  /// lie within the joint limits and errors name the joints. Throws Error for sizes that disagree,
  /// a non-finite waypoint, limits that are not > 0 (or that a profile needs finite: trapezoid an
  /// acceleration, jerk an acceleration or a jerk), or quintic durations too short for the limits.
  static JointTrajectory plan(std::span<const Eigen::VectorXd> waypoints,
                              const JointMotionLimits& limits,
                              const JointTrajectoryOptions& options = {},
                              const Model* model = nullptr);

  int dof() const { return static_cast<int>(first_piece_.size()) - 1; }
  /// Total time, s.
  double duration() const { return duration_; }
  /// Time (s) at which each waypoint is reached, non-decreasing; front() = 0, back() = duration().
  const std::vector<double>& waypoint_times() const { return waypoint_times_; }
  /// The waypoints as given (rad, m).
  const std::vector<Eigen::VectorXd>& waypoints() const { return waypoints_; }

  /// Position, velocity and acceleration at t (s; clamped to [0, duration]) into vectors of size
  /// dof (rad, rad/s, rad/s^2 or m, m/s, m/s^2). Throws Error for a NaN t. Does not allocate.
  void evaluate(double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd,
                Eigen::Ref<Eigen::VectorXd> qdd) const;
  /// The same and the jerk (rad/s^3, m/s^3; at a phase switch, the jerk of the phase that starts).
  void evaluate(double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd,
                Eigen::Ref<Eigen::VectorXd> qdd, Eigen::Ref<Eigen::VectorXd> qddd) const;
  /// Position only at t.
  Eigen::VectorXd position(double t) const;

  /// Sample times at `rate_hz` (> 0): 0, 1/rate, 2/rate, ... and duration() last.
  std::vector<double> sample_times(double rate_hz) const;

  /// The polynomial pieces of degree of freedom i, in time order (first start 0).
  std::span<const MotionPiece> pieces(int i) const;

 private:
  template <bool kJerk>
  void evaluate_impl(double t, double* q, double* qd, double* qdd, double* qddd) const;

  std::vector<MotionPiece> pieces_;  ///< every joint's pieces, joint after joint
  std::vector<int> first_piece_;     ///< joint i's pieces are [first_piece_[i], first_piece_[i+1])
  std::vector<double> waypoint_times_;
  std::vector<Eigen::VectorXd> waypoints_;
  double duration_ = 0.0;
};

}  // namespace armkin
