// Joint-space trajectories: segment timing (quintic, time-optimal and synchronised), the pieces
// of every joint, and their evaluation.
#include "armkin/motion/joint_trajectory.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "armkin/error.hpp"

namespace armkin {

namespace {

std::string joint_name(const Model* model, int i) {
  if (model == nullptr) return fmt::format("q[{}]", i);
  return fmt::format("joint '{}'", model->joints()[static_cast<size_t>(model->dof_joint(i))].name);
}

void check_inputs(std::span<const Eigen::VectorXd> waypoints, const JointMotionLimits& limits,
                  TrajectoryProfile profile, const Model* model) {
  if (waypoints.empty()) throw Error("trajectory: expected at least one waypoint, got none");
  const Eigen::Index dof = waypoints[0].size();
  if (model != nullptr && dof != model->dof()) {
    throw Error(
        fmt::format("trajectory: waypoint 0 has {} values, expected {} (the model's "
                    "degrees of freedom)",
                    dof, model->dof()));
  }
  for (size_t k = 0; k < waypoints.size(); ++k) {
    const Eigen::VectorXd& w = waypoints[k];
    if (w.size() != dof) {
      throw Error(
          fmt::format("trajectory: waypoint {} has {} values, expected {}", k, w.size(), dof));
    }
    for (int i = 0; i < dof; ++i) {
      if (!std::isfinite(w[i])) {
        throw Error(fmt::format("trajectory: waypoint {}: {} is {}, expected a finite value", k,
                                joint_name(model, i), w[i]));
      }
      if (model == nullptr) continue;
      const Joint& joint = model->joints()[static_cast<size_t>(model->dof_joint(i))];
      if (w[i] < joint.lower || w[i] > joint.upper) {
        const char* unit = joint.type == JointType::prismatic ? "m" : "rad";
        throw Error(
            fmt::format("trajectory: waypoint {}: {} = {} {} is outside its limits "
                        "[{}, {}] {}",
                        k, joint_name(model, i), w[i], unit, joint.lower, joint.upper, unit));
      }
    }
  }
  const auto check = [&](const Eigen::VectorXd& v, const char* what, const char* unit) {
    if (v.size() != dof) {
      throw Error(
          fmt::format("trajectory: {} limits have {} values, expected {}", what, v.size(), dof));
    }
    for (int i = 0; i < dof; ++i) {
      if (!(v[i] > 0.0)) {
        throw Error(
            fmt::format("trajectory: {} limit of {} is {}, expected a value > 0 (+inf "
                        "for none) in {}",
                        what, joint_name(model, i), v[i], unit));
      }
    }
  };
  check(limits.velocity, "velocity", "units/s");
  check(limits.acceleration, "acceleration", "units/s^2");
  check(limits.jerk, "jerk", "units/s^3");
  for (int i = 0; i < dof; ++i) {
    const bool a_inf = std::isinf(limits.acceleration[i]);
    if (profile == TrajectoryProfile::trapezoid && a_inf) {
      throw Error(
          fmt::format("trajectory: the trapezoid profile needs a finite acceleration "
                      "limit for {}, got +inf",
                      joint_name(model, i)));
    }
    if (profile == TrajectoryProfile::jerk && a_inf && std::isinf(limits.jerk[i])) {
      throw Error(
          fmt::format("trajectory: the jerk profile needs a finite acceleration or jerk "
                      "limit for {}, got +inf for both",
                      joint_name(model, i)));
    }
  }
}

/// Segment times of a quintic trajectory: the shortest within the limits, stretched to the
/// options' durations.
std::vector<double> quintic_times(std::span<const Eigen::VectorXd> w, const JointMotionLimits& lim,
                                  const JointTrajectoryOptions& o, const Model* model) {
  const size_t n = w.size() - 1;
  std::vector<double> shortest(n, 0.0);
  std::vector<int> lead(n, 0);
  for (size_t k = 0; k < n; ++k) {
    for (int i = 0; i < w[0].size(); ++i) {
      const double T = quintic_min_duration(w[k + 1][i] - w[k][i], lim.velocity[i],
                                            lim.acceleration[i], lim.jerk[i]);
      if (T > shortest[k]) {
        shortest[k] = T;
        lead[k] = i;
      }
    }
  }
  for (size_t k = 0; k < n; ++k) {
    if (shortest[k] == 0.0 && w[k + 1] != w[k] && o.duration == 0.0 &&
        (o.segment_durations.empty() || o.segment_durations.size() != n ||
         o.segment_durations[k] == 0.0)) {
      throw Error(
          fmt::format("trajectory: segment {} of the quintic profile has no duration "
                      "and no finite limit to time it: give a duration or limits",
                      k));
    }
  }
  if (!o.segment_durations.empty()) {
    if (o.segment_durations.size() != n) {
      throw Error(
          fmt::format("trajectory: {} segment durations given, expected {} (one per "
                      "segment between {} waypoints)",
                      o.segment_durations.size(), n, w.size()));
    }
    std::vector<double> T(n);
    for (size_t k = 0; k < n; ++k) {
      const double given = o.segment_durations[k];
      if (!std::isfinite(given) || given < 0.0) {
        throw Error(
            fmt::format("trajectory: duration of segment {} is {}, expected a finite "
                        "value >= 0 s",
                        k, given));
      }
      if (given > 0.0 && given < shortest[k] * (1.0 - 1e-12)) {
        throw Error(
            fmt::format("trajectory: segment {} ({} -> {}) needs at least {:.6g} s for "
                        "{} within its limits, got {:.6g} s",
                        k, k, k + 1, shortest[k], joint_name(model, lead[k]), given));
      }
      T[k] = given > 0.0 ? given : shortest[k];
    }
    return T;
  }
  if (!std::isfinite(o.duration) || o.duration < 0.0) {
    throw Error(
        fmt::format("trajectory: duration is {}, expected a finite value >= 0 s", o.duration));
  }
  if (o.duration == 0.0) return shortest;
  double total = 0.0;
  for (double T : shortest) total += T;
  if (total == 0.0) {  // every waypoint equal: hold still for the duration
    return std::vector<double>(n, o.duration / static_cast<double>(n));
  }
  if (o.duration < total * (1.0 - 1e-12)) {
    throw Error(
        fmt::format("trajectory: the motion needs at least {:.6g} s within the limits, "
                    "got a duration of {:.6g} s",
                    total, o.duration));
  }
  std::vector<double> T(n);
  for (size_t k = 0; k < n; ++k) T[k] = shortest[k] * (o.duration / total);
  return T;
}

/// Appends a piece that holds x from time t, unless the joint's last piece (at or after index
/// `first`) holds x already.
void push_hold(std::vector<MotionPiece>& pieces, size_t first, double t, double x) {
  if (pieces.size() > first) {
    const MotionPiece& last = pieces.back();
    if (last.c[0] == x && last.c[1] == 0.0 && last.c[2] == 0.0 && last.c[3] == 0.0 &&
        last.c[4] == 0.0 && last.c[5] == 0.0) {
      return;
    }
  }
  MotionPiece hold;
  hold.start = t;
  hold.c[0] = x;
  pieces.push_back(hold);
}

}  // namespace

std::string_view to_string(TrajectoryProfile profile) {
  switch (profile) {
    case TrajectoryProfile::quintic:
      return "quintic";
    case TrajectoryProfile::trapezoid:
      return "trapezoid";
    case TrajectoryProfile::jerk:
      return "jerk";
  }
  return "?";
}

TrajectoryProfile parse_trajectory_profile(std::string_view name) {
  for (auto p :
       {TrajectoryProfile::quintic, TrajectoryProfile::trapezoid, TrajectoryProfile::jerk}) {
    if (name == to_string(p)) return p;
  }
  throw Error(fmt::format("trajectory profile '{}': expected quintic, trapezoid or jerk", name));
}

JointTrajectory JointTrajectory::plan(std::span<const Eigen::VectorXd> waypoints,
                                      const JointMotionLimits& limits,
                                      const JointTrajectoryOptions& options, const Model* model) {
  check_inputs(waypoints, limits, options.profile, model);
  const bool quintic = options.profile == TrajectoryProfile::quintic;
  if (quintic && waypoints.size() == 1 && options.duration > 0.0) {  // hold still that long
    const Eigen::VectorXd twice[2] = {waypoints[0], waypoints[0]};
    return plan(twice, limits, options, model);
  }
  const int dof = static_cast<int>(waypoints[0].size());
  const size_t n = waypoints.size() - 1;
  const bool unlimited_jerk = options.profile == TrajectoryProfile::trapezoid;
  const auto jerk_limit = [&](int i) {
    return unlimited_jerk ? std::numeric_limits<double>::infinity() : limits.jerk[i];
  };

  // Segment times; for the time-optimal profiles, every joint's profile too.
  std::vector<double> T(n, 0.0);
  std::vector<RestToRest> profiles(quintic ? 0 : n * static_cast<size_t>(dof));
  if (quintic) {
    T = quintic_times(waypoints, limits, options, model);
  } else {
    for (size_t k = 0; k < n; ++k) {
      for (int i = 0; i < dof; ++i) {
        profiles[k * dof + i] =
            fastest_rest_to_rest(waypoints[k + 1][i] - waypoints[k][i], limits.velocity[i],
                                 limits.acceleration[i], jerk_limit(i));
        T[k] = std::max(T[k], profiles[k * dof + i].duration());
      }
      double slowest = T[k];
      for (int i = 0; i < dof; ++i) {
        RestToRest& p = profiles[k * dof + i];
        if (p.duration() < T[k]) {
          p = rest_to_rest_in(waypoints[k + 1][i] - waypoints[k][i], T[k], limits.velocity[i],
                              limits.acceleration[i], jerk_limit(i));
        }
        slowest = std::max(slowest, p.duration());
      }
      T[k] = slowest;
    }
  }

  JointTrajectory traj;
  traj.waypoints_.assign(waypoints.begin(), waypoints.end());
  traj.waypoint_times_.assign(1, 0.0);
  for (size_t k = 0; k < n; ++k) traj.waypoint_times_.push_back(traj.waypoint_times_[k] + T[k]);
  traj.duration_ = traj.waypoint_times_.back();
  traj.first_piece_.assign(1, 0);
  for (int i = 0; i < dof; ++i) {
    std::vector<MotionPiece>& pieces = traj.pieces_;
    const size_t first = pieces.size();
    for (size_t k = 0; k < n; ++k) {
      const double t0 = traj.waypoint_times_[k];
      const double t1 = traj.waypoint_times_[k + 1];
      const double x0 = waypoints[k][i];
      const double dx = waypoints[k + 1][i] - x0;
      if (!(t1 > t0)) continue;
      if (dx == 0.0) {
        push_hold(pieces, first, t0, x0);
        continue;
      }
      double end = t1;
      if (quintic) {
        pieces.push_back(quintic_rest_to_rest(x0, dx, T[k], t0));
      } else {
        const RestToRest& p = profiles[k * dof + i];
        const size_t segment_first = pieces.size();
        append_rest_to_rest(p, x0, dx, t0, pieces);
        end = t0 + p.duration();
        // Phases that rounding pushed to the segment's end would break the time order.
        while (pieces.size() > segment_first + 1 && pieces.back().start >= t1) pieces.pop_back();
      }
      if (end < t1) push_hold(pieces, first, end, waypoints[k + 1][i]);
    }
    push_hold(pieces, first, traj.duration_, waypoints.back()[i]);
    traj.first_piece_.push_back(static_cast<int>(pieces.size()));
  }
  return traj;
}

template <bool kJerk>
void JointTrajectory::evaluate_impl(double t, double* q, double* qd, double* qdd,
                                    double* qddd) const {
  if (std::isnan(t)) throw Error("trajectory: evaluation time is NaN, expected a time in s");
  t = std::clamp(t, 0.0, duration_);
  const int n = dof();
  for (int i = 0; i < n; ++i) {
    const MotionPiece* begin = pieces_.data() + first_piece_[i];
    const MotionPiece* end = pieces_.data() + first_piece_[i + 1];
    const MotionPiece* p =
        std::upper_bound(begin + 1, end, t,
                         [](double time, const MotionPiece& piece) { return time < piece.start; }) -
        1;
    const double s = t - p->start;
    const auto& c = p->c;
    q[i] = c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))));
    qd[i] = c[1] + s * (2.0 * c[2] + s * (3.0 * c[3] + s * (4.0 * c[4] + s * 5.0 * c[5])));
    qdd[i] = 2.0 * c[2] + s * (6.0 * c[3] + s * (12.0 * c[4] + s * 20.0 * c[5]));
    if constexpr (kJerk) qddd[i] = 6.0 * c[3] + s * (24.0 * c[4] + s * 60.0 * c[5]);
  }
}

namespace {
void check_size(Eigen::Index size, int dof, const char* what) {
  if (size != dof) {
    throw Error(fmt::format("trajectory: {} has {} values, expected {} (dof)", what, size, dof));
  }
}
}  // namespace

void JointTrajectory::evaluate(double t, Eigen::Ref<Eigen::VectorXd> q,
                               Eigen::Ref<Eigen::VectorXd> qd,
                               Eigen::Ref<Eigen::VectorXd> qdd) const {
  check_size(q.size(), dof(), "q");
  check_size(qd.size(), dof(), "qd");
  check_size(qdd.size(), dof(), "qdd");
  evaluate_impl<false>(t, q.data(), qd.data(), qdd.data(), nullptr);
}

void JointTrajectory::evaluate(double t, Eigen::Ref<Eigen::VectorXd> q,
                               Eigen::Ref<Eigen::VectorXd> qd, Eigen::Ref<Eigen::VectorXd> qdd,
                               Eigen::Ref<Eigen::VectorXd> qddd) const {
  check_size(q.size(), dof(), "q");
  check_size(qd.size(), dof(), "qd");
  check_size(qdd.size(), dof(), "qdd");
  check_size(qddd.size(), dof(), "qddd");
  evaluate_impl<true>(t, q.data(), qd.data(), qdd.data(), qddd.data());
}

Eigen::VectorXd JointTrajectory::position(double t) const {
  Eigen::VectorXd q(dof()), qd(dof()), qdd(dof());
  evaluate(t, q, qd, qdd);
  return q;
}

std::vector<double> JointTrajectory::sample_times(double rate_hz) const {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    throw Error(
        fmt::format("trajectory: sample rate is {}, expected a finite value > 0 Hz", rate_hz));
  }
  const double count = std::floor(duration_ * rate_hz);
  if (count > 1e8) {
    throw Error(fmt::format("trajectory: {:.6g} s at {} Hz is {:.3g} samples, more than 1e8",
                            duration_, rate_hz, count));
  }
  std::vector<double> times;
  times.reserve(static_cast<size_t>(count) + 2);
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) / rate_hz;
    if (t >= duration_ - 1e-9 / rate_hz) break;
    times.push_back(t);
  }
  times.push_back(duration_);
  return times;
}

std::span<const MotionPiece> JointTrajectory::pieces(int i) const {
  return {pieces_.data() + first_piece_[static_cast<size_t>(i)],
          pieces_.data() + first_piece_[static_cast<size_t>(i) + 1]};
}

}  // namespace armkin
