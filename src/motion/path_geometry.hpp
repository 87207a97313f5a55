#pragma once
// The geometry and time scaling of Cartesian paths: lines, arcs through three points and corner
// blends as pieces of a run between two stops, and one time scaling of a run's path coordinate.
#include <Eigen/Geometry>
#include <span>
#include <vector>

#include "armkin/motion/cartesian_path.hpp"

namespace armkin::detail {

/// One piece of a tool path: the position along a line or a circular arc, the orientation by
/// slerp from q_from to q_to in proportion to the path coordinate.
struct PathPiece {
  bool is_arc = false;
  Eigen::Isometry3d T_from = Eigen::Isometry3d::Identity();  ///< the pose at the start (m)
  Eigen::Isometry3d T_to = Eigen::Isometry3d::Identity();    ///< the pose at the end (m)
  Eigen::Quaterniond q_from = Eigen::Quaterniond::Identity(), q_to = Eigen::Quaterniond::Identity();
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();  ///< arc: p(s) = c + r (cos(s/r) e1 + ...
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitX();       ///< ... sin(s/r) e2), unit vectors
  Eigen::Vector3d e2 = Eigen::Vector3d::UnitY();
  double radius_m = 0.0;  ///< arc only
  /// Length of the path coordinate: m along the position, or rad for a pure rotation (> 0).
  double length = 0.0;
  double v_max = 0.0;  ///< limit on the coordinate's speed (m/s or rad/s)
  double a_max = 0.0;  ///< limit on the coordinate's acceleration (m/s^2 or rad/s^2)

  /// The pose at coordinate s in [0, length] (T_to exactly at the end).
  Eigen::Isometry3d pose(double s) const;
};

/// The pieces between two stops (at rest at both ends), in order.
struct PathRun {
  std::vector<PathPiece> pieces;  ///< empty: no motion (the same pose again)
  std::vector<double> start;      ///< coordinate at each piece's start; start[0] = 0
  double length = 0.0;            ///< total coordinate
  Eigen::Isometry3d T_end = Eigen::Isometry3d::Identity();  ///< the pose at the end
  int last_waypoint = 0;                                    ///< the waypoint the run stops at
  /// Coordinate at which each waypoint of the run is passed (a blend: the middle of its arc), for
  /// waypoints last_waypoint - waypoint_u.size() + 1 .. last_waypoint.
  std::vector<double> waypoint_u;

  /// The pose at coordinate u in [0, length] (clamped).
  Eigen::Isometry3d pose(double u) const;
};

/// The runs from T_start through `waypoints` under `options` (limits of each piece set; blends
/// where blend_radius_m > 0). Throws Error for an arc whose points span no circle (naming the
/// waypoint) and for non-finite waypoints.
std::vector<PathRun> build_path(const Eigen::Isometry3d& T_start,
                                std::span<const CartesianWaypoint> waypoints,
                                const CartesianOptions& options);

/// The time-optimal scaling of a run's coordinate from rest to rest under its pieces' limits,
/// each speed limit divided by `slowdown` and each acceleration limit by slowdown^2 (the same
/// motion, `slowdown` times slower); the speed is continuous across pieces.
class PathTiming {
 public:
  PathTiming(const PathRun& run, double slowdown);
  /// s
  double duration() const { return duration_; }
  /// The coordinate at time t (clamped to [0, duration]); the run's length at the end.
  double coordinate(double t) const;
  /// The first time the coordinate reaches u.
  double time_at(double u) const;

 private:
  struct Phase {
    double t0, u0, v0, a;  ///< start time, coordinate, speed; constant acceleration
  };
  std::vector<Phase> phases_;
  double duration_ = 0.0;
  double length_ = 0.0;
};

}  // namespace armkin::detail
