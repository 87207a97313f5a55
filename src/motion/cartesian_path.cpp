// Cartesian paths: runs of lines, arcs and blends (path_geometry.hpp) time-scaled under tool
// limits, IK per sample seeded from the previous one, uniform slow-down for joint speed limits, and
// the checks that stop a path.
#include "armkin/motion/cartesian_path.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "armkin/data.hpp"
#include "armkin/error.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/manipulability.hpp"
#include "cartesian_ik.hpp"
#include "path_geometry.hpp"

namespace armkin {

namespace {

/// Sub-steps of a step that moves a joint too fast, to tell a fast but continuous motion from a
/// jump to another branch.
constexpr int kContinuitySubsteps = 8;
/// A sub-step that carries more than this share of the step's largest joint motion is a jump.
constexpr double kJumpShare = 0.5;
/// Condition number above which a jump counts as crossing a singularity.
constexpr double kSingularCondition = 1e4;
/// Samplings of a segment, each slower than the last, before it counts as singular.
constexpr int kMaxPasses = 12;

void check_options(const CartesianOptions& o) {
  const auto positive = [](double v, const char* what, const char* unit) {
    if (!(v > 0.0)) {
      throw Error(fmt::format("cartesian path: {} is {}, expected a value > 0 {}", what, v, unit));
    }
  };
  positive(o.max_speed, "max_speed", "m/s");
  positive(o.max_acceleration, "max_acceleration", "m/s^2");
  positive(o.max_angular_speed, "max_angular_speed", "rad/s");
  positive(o.max_angular_acceleration, "max_angular_acceleration", "rad/s^2");
  positive(o.rate_hz, "rate_hz", "Hz");
  if (!(o.blend_radius_m >= 0.0) || !std::isfinite(o.blend_radius_m)) {
    throw Error(fmt::format("cartesian path: blend_radius_m is {}, expected a finite value >= 0 m",
                            o.blend_radius_m));
  }
  if (!(o.max_slowdown >= 1.0)) {
    throw Error(
        fmt::format("cartesian path: max_slowdown is {}, expected a value >= 1", o.max_slowdown));
  }
}

/// Sample times at rate_hz over `duration` s: 0, 1/rate, ... and the duration last.
void sample_times(double duration, double rate_hz, std::vector<double>& t) {
  const double count = std::floor(duration * rate_hz);
  if (count > 1e8) {
    throw Error(fmt::format("cartesian path: {:.6g} s at {} Hz is {:.3g} samples, more than 1e8",
                            duration, rate_hz, count));
  }
  t.clear();
  for (long k = 0;; ++k) {
    const double time = static_cast<double>(k) / rate_hz;
    if (time >= duration - 1e-9 / rate_hz) break;
    t.push_back(time);
  }
  t.push_back(duration);
}

/// Why a sample failed, and where.
struct Stop {
  CartesianStatus status = CartesianStatus::ok;
  std::string reason;
  double t = 0.0;  ///< s from the run's start
};

/// Plans and checks one segment; the planner's state between segments.
class Planner {
 public:
  Planner(const Model& model, int tool_frame, const JointMotionLimits& limits,
          const CartesianOptions& options)
      : model_(model),
        tool_(tool_frame),
        limits_(limits),
        o_(options),
        ik_(model, tool_frame),
        data_(model) {}

  /// Samples of one run from q_from (at the run's start): times (from 0), q per sample, the
  /// path's poses, the path coordinate. Stops at the first failing sample (stop set); samples up
  /// to it are kept.
  void run(const detail::PathRun& path, const Eigen::VectorXd& q_from, std::vector<double>& t,
           Eigen::MatrixXd& q, std::vector<Eigen::Isometry3d>& poses, std::vector<double>& u,
           Stop& stop, int& stop_index) {
    stop = {};
    stop_index = -1;
    timing_.reset();
    if (path.pieces.empty()) {  // the same pose again: no motion, one sample
      t.assign(1, 0.0);
      q = q_from;
      poses.assign(1, path.T_end);
      u.assign(1, 0.0);
      return;
    }
    double slowdown = 1.0;
    for (int pass = 0; pass < kMaxPasses; ++pass) {
      timing_.emplace(path, slowdown);
      const detail::PathTiming& timing = *timing_;
      sample_times(timing.duration(), o_.rate_hz, t);
      const int n = static_cast<int>(t.size());
      q.resize(model_.dof(), n);
      poses.resize(static_cast<size_t>(n));
      u.resize(static_cast<size_t>(n));
      q.col(0) = q_from;
      poses[0] = path.pose(0.0);
      u[0] = 0.0;
      stop = {};
      stop_index = -1;
      double needed = 1.0;  // slow-down the joint speeds ask for
      int first_fast = -1;  // the first step too fast for a joint
      for (int k = 1; k < n; ++k) {
        u[k] = timing.coordinate(t[k]);
        poses[k] = path.pose(u[k]);
        prev_ = q.col(k - 1);
        const Eigen::VectorXd& prev = prev_;
        Eigen::VectorXd& next = next_;
        // The seed: the previous sample, moved on by the last step (time steps are nearly equal;
        // the solver then needs fewer iterations and stays on the previous sample's branch).
        seed_ = prev;
        if (k >= 2) seed_ += (t[k] - t[k - 1]) / (t[k - 1] - t[k - 2]) * (prev - q.col(k - 2));
        if (!solve(poses[k], seed_, next, stop)) {
          stop_index = k;
          stop.t = t[k];
          return;
        }
        const double ratio = speed_ratio(prev, next, t[k] - t[k - 1]);
        if (ratio > 1.0) {
          if (!continuous(path, u[k - 1], u[k], prev, next, stop)) {
            stop_index = k;
            stop.t = t[k];
            return;
          }
          needed = std::max(needed, ratio);
          if (first_fast < 0) first_fast = k;
        }
        q.col(k) = next;
      }
      if (needed <= 1.0) return;
      slowdown *= needed * (1.0 + 1e-3);
      if (slowdown > o_.max_slowdown || pass + 1 == kMaxPasses) {
        stop.status = CartesianStatus::singular;
        stop.reason = fmt::format(
            "the joint speed limits would slow the segment by more than "
            "{:g} times (near a singularity)",
            o_.max_slowdown);
        // Keep the samples before the first step that is too fast.
        stop_index = first_fast;
        stop.t = t[static_cast<size_t>(first_fast)];
        return;
      }
    }
  }

  /// The time scaling of the last run's last pass.
  const std::optional<detail::PathTiming>& timing() const { return timing_; }

 private:
  /// IK of pose T seeded from `seed` into q; false (stop set) when it fails.
  bool solve(const Eigen::Isometry3d& T, const Eigen::VectorXd& seed, Eigen::VectorXd& q,
             Stop& stop) {
    const IkTarget target =
        o_.position_only ? IkTarget::position(T.translation()) : IkTarget::pose(T);
    const IkResult& r = ik_.solve(target, seed);
    if (r.ok()) {
      q = r.solutions.front().q;
      return true;
    }
    stop.status = r.status == IkStatus::outside_limits ? CartesianStatus::outside_limits
                                                       : CartesianStatus::unreachable;
    stop.reason =
        fmt::format("IK {}{}{}", to_string(r.status), r.message.empty() ? "" : ": ", r.message);
    return false;
  }

  /// Largest |dq_i| / (v_i dt) over the joints.
  double speed_ratio(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double dt) const {
    double ratio = 0.0;
    for (int i = 0; i < a.size(); ++i) {
      ratio = std::max(ratio, std::abs(b[i] - a[i]) / (limits_.velocity[i] * dt));
    }
    return ratio;
  }

  /// True when the joints move from qa to qb continuously along the path from ua to ub (no
  /// sub-step carries most of the motion); else stop says why.
  bool continuous(const detail::PathRun& path, double ua, double ub, const Eigen::VectorXd& qa,
                  const Eigen::VectorXd& qb, Stop& stop) {
    const double total = (qb - qa).cwiseAbs().maxCoeff();
    Eigen::VectorXd prev = qa, next;
    for (int m = 1; m <= kContinuitySubsteps; ++m) {
      const double s = static_cast<double>(m) / kContinuitySubsteps;
      if (!solve(path.pose(ua + s * (ub - ua)), prev, next, stop)) return false;
      if ((next - prev).cwiseAbs().maxCoeff() > kJumpShare * total) {
        forward_kinematics(model_, data_, prev);
        const Manipulability m_prev = manipulability(model_, data_, tool_);
        const double condition = o_.position_only ? m_prev.position_condition : m_prev.condition;
        if (condition > kSingularCondition) {
          stop.status = CartesianStatus::singular;
          stop.reason = fmt::format(
              "the joints jump by {:.3g} (rad or m) next to a "
              "singularity (condition number {:.3g})",
              total, condition);
        } else {
          stop.status = CartesianStatus::branch_change;
          stop.reason = fmt::format(
              "the joints would jump by {:.3g} (rad or m) to another IK "
              "branch",
              total);
        }
        return false;
      }
      prev = next;
    }
    return true;
  }

  const Model& model_;
  int tool_;
  const JointMotionLimits& limits_;
  const CartesianOptions& o_;
  detail::CartesianIk ik_;
  Data data_;
  Eigen::VectorXd prev_, next_, seed_;  ///< joints of the previous and current sample, IK seed
  std::optional<detail::PathTiming> timing_;
};

/// Joint speeds and accelerations by finite differences on the (non-uniform) sample times; at
/// rest (0 speed) at the waypoints, whose sample indices are `rest`.
void differentiate(CartesianTrajectory& c, const std::vector<int>& rest) {
  const int n = c.size();
  c.qd.setZero(c.q.rows(), n);
  c.qdd.setZero(c.q.rows(), n);
  std::vector<char> at_rest(static_cast<size_t>(n), 0);
  for (int k : rest) {
    if (k < n) at_rest[static_cast<size_t>(k)] = 1;
  }
  for (int k = 0; k < n; ++k) {
    const bool has_prev = k > 0, has_next = k + 1 < n;
    if (has_prev && has_next) {
      const double h1 = c.t[k] - c.t[k - 1], h2 = c.t[k + 1] - c.t[k];
      const auto qm = c.q.col(k - 1), q0 = c.q.col(k), qp = c.q.col(k + 1);
      if (!at_rest[k]) {
        c.qd.col(k) =
            (h1 * h1 * qp - h2 * h2 * qm + (h2 * h2 - h1 * h1) * q0) / (h1 * h2 * (h1 + h2));
      }
      c.qdd.col(k) = 2.0 * (h1 * qp - (h1 + h2) * q0 + h2 * qm) / (h1 * h2 * (h1 + h2));
    } else if (has_next) {  // the start, at rest: q1 = q0 + a h^2 / 2
      const double h = c.t[k + 1] - c.t[k];
      c.qdd.col(k) = 2.0 * (c.q.col(k + 1) - c.q.col(k)) / (h * h);
    } else if (has_prev && at_rest[k]) {
      const double h = c.t[k] - c.t[k - 1];
      c.qdd.col(k) = 2.0 * (c.q.col(k - 1) - c.q.col(k)) / (h * h);
    } else if (has_prev) {  // a stop while moving: the last step's speed
      c.qd.col(k) = (c.q.col(k) - c.q.col(k - 1)) / (c.t[k] - c.t[k - 1]);
    }
  }
}

}  // namespace

std::string_view to_string(CartesianStatus status) {
  switch (status) {
    case CartesianStatus::ok:
      return "ok";
    case CartesianStatus::unreachable:
      return "unreachable";
    case CartesianStatus::outside_limits:
      return "outside_limits";
    case CartesianStatus::singular:
      return "singular";
    case CartesianStatus::branch_change:
      return "branch_change";
  }
  return "?";
}

void plan_cartesian_path(const Model& model, int tool_frame, const Eigen::VectorXd& q_start,
                         std::span<const CartesianWaypoint> waypoints,
                         const JointMotionLimits& limits, const CartesianOptions& options,
                         CartesianTrajectory& out) {
  check_options(options);
  if (tool_frame < 0 || tool_frame >= static_cast<int>(model.frames().size())) {
    throw Error(fmt::format("cartesian path: tool frame {} is out of range [0, {})", tool_frame,
                            model.frames().size()));
  }
  if (q_start.size() != model.dof() || !q_start.allFinite()) {
    throw Error(
        fmt::format("cartesian path: start configuration has {} values{}, expected {} "
                    "finite values",
                    q_start.size(), q_start.allFinite() ? "" : " (not finite)", model.dof()));
  }
  if (!within_limits(model, q_start)) {
    throw Error("cartesian path: the start configuration is outside the joint limits");
  }
  if (limits.velocity.size() != model.dof() || !(limits.velocity.array() > 0.0).all()) {
    throw Error(fmt::format("cartesian path: expected {} joint speed limits > 0, got {}",
                            model.dof(), limits.velocity.size()));
  }
  Data data(model);
  forward_kinematics(model, data, q_start);
  // Every buffer of `out` keeps its storage: a caller that plans again reuses it (fresh memory
  // of a 1,000-sample path costs as much in page faults as its IK).
  const int dof = model.dof();
  out.t.assign(1, 0.0);
  out.T_root_tool.assign(1, data.T_root_frame[static_cast<size_t>(tool_frame)]);
  out.waypoint_times.assign(1, 0.0);
  out.status = CartesianStatus::ok;
  out.stop_sample = -1;
  out.stop_time = 0.0;
  out.message.clear();
  const std::vector<detail::PathRun> runs =
      detail::build_path(out.T_root_tool[0], waypoints, options);
  std::vector<int> rest = {0};
  Planner planner(model, tool_frame, limits, options);
  // Per-thread scratch of the runs, kept between calls up to a few MB: fresh buffers of this
  // size come from the kernel on every call, and their page faults cost as much as the IK.
  struct Scratch {
    std::vector<double> t, u;
    Eigen::MatrixXd q;
    std::vector<Eigen::Isometry3d> poses;
    std::vector<double> q_all;  ///< the path's joint values, column after column
  };
  thread_local Scratch scratch;
  std::vector<double>& t = scratch.t;
  std::vector<double>& u = scratch.u;
  Eigen::MatrixXd& q = scratch.q;
  std::vector<Eigen::Isometry3d>& poses = scratch.poses;
  struct Release {  // drop buffers that grew past the cap when the call ends (or throws)
    Scratch& s;
    ~Release() {
      constexpr std::size_t kKeepBytes = std::size_t{4} << 20;
      if (s.poses.capacity() * sizeof(Eigen::Isometry3d) > kKeepBytes) s = Scratch{};
    }
  } release{scratch};
  std::vector<double>& q_all = scratch.q_all;
  q_all.assign(q_start.data(), q_start.data() + dof);
  for (const detail::PathRun& run : runs) {
    Stop stop;
    int stop_index = -1;
    const Eigen::VectorXd q_from =
        Eigen::Map<const Eigen::VectorXd>(q_all.data() + q_all.size() - dof, dof);
    planner.run(run, q_from, t, q, poses, u, stop, stop_index);
    // Append the samples after the first (the previous run's last).
    const int keep = stop_index < 0 ? static_cast<int>(t.size()) : stop_index;
    const double t0 = out.t.back();
    for (int k = 1; k < keep; ++k) {
      out.t.push_back(t0 + t[k]);
      q_all.insert(q_all.end(), q.col(k).data(), q.col(k).data() + dof);
      out.T_root_tool.push_back(poses[k]);
    }
    const int first = run.last_waypoint + 1 - static_cast<int>(run.waypoint_u.size());
    if (stop.status != CartesianStatus::ok) {
      // The waypoint it was heading for: the first one of the run not yet passed.
      const double u_stop = u[static_cast<size_t>(stop_index)];
      int w = first;
      while (w < run.last_waypoint && run.waypoint_u[static_cast<size_t>(w - first)] < u_stop) {
        out.waypoint_times.push_back(
            t0 + planner.timing()->time_at(run.waypoint_u[static_cast<size_t>(w - first)]));
        ++w;
      }
      out.status = stop.status;
      out.stop_sample = out.size();
      out.stop_time = t0 + stop.t;
      out.message =
          fmt::format("stopped at t = {:.6g} s, sample {} (on the way to pose {}): {}: {}",
                      out.stop_time, out.stop_sample, w, to_string(stop.status), stop.reason);
      break;
    }
    // Blended corners: when the middle of their arc is passed.
    for (size_t j = 0; j + 1 < run.waypoint_u.size(); ++j) {
      out.waypoint_times.push_back(t0 + planner.timing()->time_at(run.waypoint_u[j]));
    }
    out.waypoint_times.push_back(out.t.back());
    rest.push_back(out.size() - 1);
  }
  out.q = Eigen::Map<const Eigen::MatrixXd>(q_all.data(), dof, out.size());
  differentiate(out, rest);
}

CartesianTrajectory plan_cartesian_path(const Model& model, int tool_frame,
                                        const Eigen::VectorXd& q_start,
                                        std::span<const CartesianWaypoint> waypoints,
                                        const JointMotionLimits& limits,
                                        const CartesianOptions& options) {
  CartesianTrajectory out;
  plan_cartesian_path(model, tool_frame, q_start, waypoints, limits, options, out);
  return out;
}

CartesianTrajectory plan_cartesian_path(const Model& model, int tool_frame,
                                        const Eigen::VectorXd& q_start,
                                        std::span<const Eigen::Isometry3d> T_root_tool_waypoints,
                                        const JointMotionLimits& limits,
                                        const CartesianOptions& options) {
  std::vector<CartesianWaypoint> lines;
  lines.reserve(T_root_tool_waypoints.size());
  for (const Eigen::Isometry3d& T : T_root_tool_waypoints)
    lines.push_back(CartesianWaypoint::line(T));
  return plan_cartesian_path(model, tool_frame, q_start, lines, limits, options);
}

}  // namespace armkin
