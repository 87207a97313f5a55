#pragma once
// The JSON API of `armkin serve`, kept free of HTTP so it can be unit-tested and fuzzed: every
// handler takes the request (body text, query values) and returns a status code and JSON text.
// Lengths and angles are in the display units the server was started with (mm, deg by default).
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "armkin/motion/limits.hpp"
#include "output.hpp"
#include "robot_options.hpp"
#include "trajectory_log.hpp"
#include "units.hpp"
#include "viewer_meshes.hpp"

namespace armkin::cli {

/// What a handler answers: an HTTP status code and a JSON body.
struct ApiResponse {
  int status = 200;  ///< 200 ok, 400 bad request, 404 unknown path, 405 wrong method, 501 no solver
  std::string body;  ///< JSON text; errors are {"error": "<sentence>", "status": <code>}
};

/// Largest request body the handlers parse, in bytes; a longer one gets a 400.
inline constexpr std::size_t kApiMaxBodyBytes = 64 * 1024;
/// Deepest nesting of JSON arrays and objects a request may have; a deeper one gets a 400.
inline constexpr int kApiMaxDepth = 8;
/// Most points one GET /api/workspace may ask for.
inline constexpr int kApiMaxWorkspaceSamples = 20000;
/// Points GET /api/workspace returns when the query does not say.
inline constexpr int kApiDefaultWorkspaceSamples = 3000;

/// Most samples a trajectory of the player may have (POST /api/trajectory, serve --trajectory).
inline constexpr std::size_t kApiMaxTrajectorySamples = 20000;

/// Query parameters of a GET request, name to value (already percent-decoded).
using ApiQuery = std::map<std::string, std::string>;

/// The API over one robot. The handlers are const and keep no state between calls; they are
/// not meant to run concurrently (the IK solver may keep scratch), so the server serialises them.
class ViewerApi {
 public:
  /// Serves `setup` (model, tool frame, IK solver), reading and writing values in `units`, with
  /// the robot's URDF visuals (none for built-in and DH models).
  ViewerApi(RobotSetup setup, Units units, ViewerVisuals visuals = {});

  /// GET /api/model: name, units, joints (limits, slider ranges, home value), frames, IK solver,
  /// reach (largest distance of a frame origin from the root, length units), the URDF visuals
  /// (shape, frame, origin, size, colour, mesh URL) and a warning per mesh not found.
  ApiResponse model() const;
  /// POST /api/fk, body {"q": [one value per joint]}: the tool pose (as `armkin fk --json`), every
  /// frame's pose in the root frame, and every moving joint's anchor point and axis.
  ApiResponse fk(std::string_view body) const;
  /// POST /api/ik, body {"target": [x, y, z], "quaternion": [qx, qy, qz, qw] or "rpy": [r, p, y]
  /// (optional: without them the target is a position only), "seed": [q...] (optional)}: status,
  /// a sentence saying what happened, every solution (valid ones first), the preferred one's
  /// index, and for an unreachable or unconverged target the closest approach instead.
  ApiResponse ik(std::string_view body) const;
  /// GET /api/workspace?samples=N&seed=S: tool positions at N configurations drawn uniformly
  /// within the joint limits (seeded; the same query gives the same points).
  ApiResponse workspace(const ApiQuery& query) const;
  /// GET /api/trajectory: {"trajectory": the trajectory set by set_trajectory (serve --trajectory),
  /// or null}. A trajectory: source, samples, start and duration (s), times t, per joint its name,
  /// unit, position limits, speed limit (and acceleration limit when known), the samples q, qd,
  /// qdd (q[joint][sample], joint units, /s, /s^2), and the tool path (FK of each sample).
  ApiResponse trajectory() const;
  /// POST /api/trajectory, body {"to": [[q...], ...], "start": [q...], "rate": Hz, "profile":
  /// "jerk"|"trapezoid"|"quintic", "duration": s, "vel"/"acc"/"jerk": a number or one per joint}
  /// (all but "to" optional; the options of `armkin trajectory`): {"trajectory": ...} planned as
  /// the command plans it, with the limits used. More than kApiMaxTrajectorySamples samples: 400.
  ApiResponse plan_trajectory(std::string_view body) const;

  /// Serves `log` at GET /api/trajectory (its joints must be the model's).
  void set_trajectory(TrajectoryLog log);
  /// The speed limits the model gives (model_speed_limits: a URDF's; empty: the defaults), for
  /// the limits the trajectories are drawn and planned with.
  void set_model_speed_limits(Eigen::VectorXd speed);

  /// Routes a request to its handler: 404 for an unknown path, 405 for a known path with the
  /// wrong method. `path` is the request path without the query string.
  ApiResponse handle(std::string_view method, std::string_view path, std::string_view body,
                     const ApiQuery& query) const;

  /// The robot served.
  const RobotSetup& setup() const { return setup_; }
  /// The units of every value in requests and responses.
  const Units& units() const { return units_; }
  /// The trajectory GET /api/trajectory serves, or null.
  const TrajectoryLog* served_trajectory() const { return trajectory_ ? &*trajectory_ : nullptr; }
  /// The robot's visuals and the mesh files served.
  const ViewerVisuals& visuals() const { return visuals_; }

 private:
  // The handlers proper: they throw Error for a bad request; the public ones turn that into 400.
  Json model_json() const;
  Json fk_json(std::string_view body) const;
  Json ik_json(std::string_view body) const;
  Json workspace_json(const ApiQuery& query) const;
  Json visuals_json() const;
  Json served_trajectory_json() const;
  Json plan_trajectory_json(std::string_view body) const;
  /// A trajectory's JSON (see trajectory()); acceleration limits drawn only when `acceleration`.
  Json trajectory_json(const TrajectoryLog& log, const JointMotionLimits& limits,
                       bool acceleration) const;

  RobotSetup setup_;
  Units units_;
  ViewerVisuals visuals_;
  double reach_m_ = 0.0;  ///< largest distance of a frame origin from the root over samples, m
  std::optional<TrajectoryLog> trajectory_;  ///< what GET /api/trajectory serves
  Eigen::VectorXd model_speed_;              ///< the model's speed limits (rad/s, m/s); empty: none
};

/// An error response {"error": message, "status": status}.
ApiResponse api_error(int status, std::string_view message);

}  // namespace armkin::cli
