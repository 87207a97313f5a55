#pragma once
// Cartesian trajectories: the tool along straight lines and circular arcs between poses
// (orientation by slerp), corners optionally blended with a radius, time-scaled under tool speed
// and acceleration limits, with IK at every sample seeded from the previous one, slowed down where
// a joint would exceed its speed limit.
#include <Eigen/Geometry>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "armkin/model.hpp"
#include "armkin/motion/limits.hpp"

namespace armkin {

/// How a Cartesian trajectory ended.
enum class CartesianStatus {
  ok,              ///< every waypoint reached
  unreachable,     ///< IK found no configuration for a sample: the path leaves the workspace
  outside_limits,  ///< a sample is reachable only with a joint outside its limits
  singular,        ///< the path crosses (or passes too near) a singularity
  branch_change,   ///< the joint path would jump to another IK branch
};

/// "ok", "unreachable", "outside_limits", "singular" or "branch_change".
std::string_view to_string(CartesianStatus status);

/// Options of plan_cartesian_path.
struct CartesianOptions {
  double max_speed = 0.25;                ///< tool translation, m/s (> 0)
  double max_acceleration = 1.0;          ///< tool translation, m/s^2 (> 0)
  double max_angular_speed = 1.0;         ///< tool rotation, rad/s (> 0)
  double max_angular_acceleration = 4.0;  ///< tool rotation, rad/s^2 (> 0)
  double rate_hz = 100.0;                 ///< samples per second (> 0)
  /// Follow the position only (the orientation is free): for arms of fewer than 6 joints.
  bool position_only = false;
  /// A segment that joint speed limits would slow by more than this factor counts as singular.
  double max_slowdown = 100.0;
  /// m (>= 0): each corner between two lines is replaced by the circular arc tangent to both whose
  /// tangent points lie min(R, half of each line) from the corner, and the tool does not stop
  /// there; 0: every waypoint is reached, at rest.
  double blend_radius_m = 0.0;
};

/// The shape of the tool's path to a waypoint.
enum class CartesianSegment {
  line,  ///< straight
  arc,   ///< the circle through the previous position, the via point and the waypoint's position
};

/// A pose to reach and how to get there.
struct CartesianWaypoint {
  Eigen::Isometry3d T_root_tool = Eigen::Isometry3d::Identity();  ///< the pose (root frame, m)
  CartesianSegment kind = CartesianSegment::line;
  /// arc: a point (root frame, m) the tool passes between the previous pose and this one.
  Eigen::Vector3d p_via_m = Eigen::Vector3d::Zero();

  /// A straight line to T.
  static CartesianWaypoint line(const Eigen::Isometry3d& T) { return {T}; }
  /// An arc through p_via_m to T.
  static CartesianWaypoint arc(const Eigen::Vector3d& p_via_m, const Eigen::Isometry3d& T) {
    return {T, CartesianSegment::arc, p_via_m};
  }
};

/// A sampled Cartesian trajectory: samples 0 .. size()-1 all reached. When status is not ok, it
/// stopped before sample `stop_sample` at time `stop_time` (the samples end there) and `message`
/// says why.
struct CartesianTrajectory {
  std::vector<double> t;  ///< s, increasing
  Eigen::MatrixXd q;      ///< dof x size(): rad, m
  Eigen::MatrixXd qd;     ///< joint speeds (finite differences; 0 where the tool stops)
  Eigen::MatrixXd qdd;    ///< joint accelerations (finite differences)
  std::vector<Eigen::Isometry3d> T_root_tool;  ///< the path's pose at each sample (m)
  /// s; front() = 0, then each waypoint's time (a blended corner's: the middle of its arc).
  std::vector<double> waypoint_times;
  CartesianStatus status = CartesianStatus::ok;
  int stop_sample = -1;    ///< index of the sample that failed; -1 when ok
  double stop_time = 0.0;  ///< s, time of that sample
  std::string message;     ///< "" when ok; else names the time, the sample and the reason

  int size() const { return static_cast<int>(t.size()); }
};

/// The tool frame `tool_frame` from FK(q_start) through each waypoint (root frame, m) along lines
/// or arcs, the orientation by slerp over each segment (ignored with position_only; across a blend
/// from the pose where it starts to the pose where it ends). Between two stops (the start, the
/// end, and every waypoint not blended) one time scaling under the tool limits: speed,
/// acceleration along the path, v^2 / r <= max_acceleration on arcs, angular speed and
/// acceleration; slowed down uniformly until no joint exceeds `limits.velocity` between samples.
/// IK seeded from the previous sample (the closed form or the numerical solver, as IkSolver
/// picks). Throws Error for a q_start of the wrong size or outside the limits, a non-finite pose,
/// an arc whose three points span no circle (naming the waypoint) or bad options; stops (see
/// CartesianTrajectory) where the path cannot be followed. Never returns a NaN.
CartesianTrajectory plan_cartesian_path(const Model& model, int tool_frame,
                                        const Eigen::VectorXd& q_start,
                                        std::span<const CartesianWaypoint> waypoints,
                                        const JointMotionLimits& limits,
                                        const CartesianOptions& options = {});

/// The same into `out`, whose sample storage is reused: a planning loop that keeps one
/// trajectory gets no fresh memory for the samples once it has planned a path as long (fresh
/// memory for a 1,000-sample path costs about as much in page faults as its IK). The answer is
/// the same as the overload above; after a throw, `out` holds nothing to read.
void plan_cartesian_path(const Model& model, int tool_frame, const Eigen::VectorXd& q_start,
                         std::span<const CartesianWaypoint> waypoints,
                         const JointMotionLimits& limits, const CartesianOptions& options,
                         CartesianTrajectory& out);

/// The same with straight lines to each pose of `T_root_tool_waypoints` (root frame, m).
CartesianTrajectory plan_cartesian_path(const Model& model, int tool_frame,
                                        const Eigen::VectorXd& q_start,
                                        std::span<const Eigen::Isometry3d> T_root_tool_waypoints,
                                        const JointMotionLimits& limits,
                                        const CartesianOptions& options = {});

}  // namespace armkin
