// The trajectory player's API (api.hpp): GET /api/trajectory serves the trajectory of
// `armkin serve --trajectory FILE`, POST /api/trajectory plans one from waypoints with the options
// of `armkin trajectory` (joint_plan.hpp). Both answer the same JSON: the samples in the page's
// units, the joint limits, and the tool path by FK.
#include <fmt/format.h>

#include <cmath>

#include "api.hpp"
#include "armkin/data.hpp"
#include "armkin/error.hpp"
#include "armkin/kinematics.hpp"
#include "joint_plan.hpp"
#include "json_request.hpp"

namespace armkin::cli {

namespace {

/// `value` rounded to `decimals` decimals (short JSON; far below what the page draws).
Json rounded(double value, int decimals) {
  const double scaled = value * std::pow(10.0, decimals);
  return json_number(std::isfinite(scaled) ? std::round(scaled) / std::pow(10.0, decimals) : value);
}

/// A limit option of the request: a number for every joint or an array of one per joint; none
/// when absent or null.
std::vector<double> limit_values(const nlohmann::json& request, const std::string& key) {
  if (!request.contains(key) || request.at(key).is_null()) return {};
  const nlohmann::json& value = request.at(key);
  std::vector<double> out;
  if (!value.is_array()) {
    out.push_back(json_finite_number(value, fmt::format("trajectory: '{}'", key)));
    return out;
  }
  for (size_t i = 0; i < value.size(); ++i) {
    out.push_back(json_finite_number(value[i], fmt::format("trajectory: {}[{}]", key, i)));
  }
  return out;
}

}  // namespace

void ViewerApi::set_trajectory(TrajectoryLog log) {
  trajectory_ = std::move(log);
}

void ViewerApi::set_model_speed_limits(Eigen::VectorXd speed) {
  model_speed_ = std::move(speed);
}

Json ViewerApi::served_trajectory_json() const {
  Json out = Json::object();
  out["trajectory"] =
      trajectory_
          ? trajectory_json(*trajectory_, default_motion_limits(setup_.model, model_speed_), false)
          : Json(nullptr);
  return out;
}

Json ViewerApi::plan_trajectory_json(std::string_view body) const {
  const Model& model = setup_.model;
  const nlohmann::json request = parse_json_object(
      body, "trajectory", {"acc", "duration", "jerk", "profile", "rate", "start", "to", "vel"},
      kApiMaxBodyBytes, kApiMaxDepth);
  std::vector<std::string> labels;
  for (int i = 0; i < model.dof(); ++i) {
    const Joint& joint = dof_joint(model, i);
    labels.push_back(fmt::format("{} [{}]", joint.name, units_.joint_unit(joint)));
  }
  const auto waypoint = [&](const nlohmann::json& value, const std::string& name) {
    const std::vector<double> v =
        json_number_array(nlohmann::json{{name, value}}, name, labels, "trajectory");
    Eigen::VectorXd q(model.dof());
    for (int i = 0; i < model.dof(); ++i) {
      q[i] = units_.joint_to_si(dof_joint(model, i), v[static_cast<size_t>(i)]);
    }
    return q;
  };
  std::vector<Eigen::VectorXd> waypoints;
  if (request.contains("start") && !request.at("start").is_null()) {
    waypoints.push_back(waypoint(request.at("start"), "start"));
  }
  if (request.contains("to")) {
    const nlohmann::json& to = request.at("to");
    if (!to.is_array()) {
      throw Error(fmt::format("trajectory: 'to' must be an array of waypoints [[{}], ...], got {}",
                              fmt::join(labels, ", "), to.type_name()));
    }
    for (size_t k = 0; k < to.size(); ++k) {
      waypoints.push_back(waypoint(to[k], fmt::format("to[{}]", k)));
    }
  }
  if (waypoints.empty()) {
    throw Error(fmt::format("trajectory: no waypoints: expected {{\"to\": [[{}], ...]}}",
                            fmt::join(labels, ", ")));
  }
  JointPlanOptions options;
  options.style = OptionStyle::json;
  if (request.contains("profile") && !request.at("profile").is_null()) {
    if (!request.at("profile").is_string()) {
      throw Error(fmt::format("trajectory: 'profile' must be jerk, trapezoid or quintic, got {}",
                              request.at("profile").dump()));
    }
    options.profile = request.at("profile").get<std::string>();
  }
  if (request.contains("duration") && !request.at("duration").is_null()) {
    options.duration = json_finite_number(request.at("duration"), "trajectory: 'duration'");
  }
  double rate = 100.0;
  if (request.contains("rate") && !request.at("rate").is_null()) {
    rate = json_finite_number(request.at("rate"), "trajectory: 'rate'");
  }
  if (!(rate > 0.0)) {
    throw Error(fmt::format("trajectory: 'rate' is {} Hz, expected a value > 0", rate));
  }
  options.vel = limit_values(request, "vel");
  options.acc = limit_values(request, "acc");
  options.jerk = limit_values(request, "jerk");
  const JointMotionLimits limits = joint_plan_limits(model, units_, model_speed_, options);
  const JointTrajectory traj = plan_joint_trajectory(model, units_, waypoints, limits, options);
  // The samples sample_times gives, counted before they are made.
  const double count = std::floor(traj.duration() * rate) + 2.0;
  if (count > static_cast<double>(kApiMaxTrajectorySamples)) {
    throw Error(
        fmt::format("trajectory: {:.6g} s at {} Hz is {:.0f} samples, more than the {} "
                    "the viewer plays: lower 'rate'",
                    traj.duration(), rate, count, kApiMaxTrajectorySamples));
  }
  TrajectoryLog log = TrajectoryLog::empty_for(model, "request");
  Eigen::VectorXd q(model.dof()), qd(model.dof()), qdd(model.dof());
  for (double t : traj.sample_times(rate)) {
    traj.evaluate(t, q, qd, qdd);
    for (int i = 0; i < model.dof(); ++i) {
      const Joint& joint = dof_joint(model, i);
      q[i] = units_.joint_from_si(joint, q[i]);
      qd[i] = units_.joint_from_si(joint, qd[i]);
      qdd[i] = units_.joint_from_si(joint, qdd[i]);
    }
    log.add(t, q.data(), qd.data(), qdd.data());
  }
  Json out = Json::object();
  out["trajectory"] = trajectory_json(log, limits, true);
  return out;
}

Json ViewerApi::trajectory_json(const TrajectoryLog& log, const JointMotionLimits& limits,
                                bool acceleration_limits) const {
  const Model& model = setup_.model;
  Json out = Json::object();
  out["source"] = log.name;
  out["samples"] = log.size();
  out["start"] = json_number(log.t.front());
  out["duration"] = json_number(log.t.back() - log.t.front());
  out["rows_without_values"] = log.rows_without_values;
  Json times = Json::array();
  for (double t : log.t) times.push_back(rounded(t, 9));
  out["t"] = std::move(times);
  Json joints = Json::array();
  Json q = Json::array(), qd = Json::array(), qdd = Json::array();
  for (int i = 0; i < model.dof(); ++i) {
    const Joint& joint = dof_joint(model, i);
    const auto index = static_cast<size_t>(i);
    const int decimals = units_.joint_decimals(joint, 6);
    const auto series = [&](const std::vector<double>& values) {
      Json array = Json::array();
      for (double v : values) array.push_back(rounded(v, decimals));
      return array;
    };
    q.push_back(series(log.q[index]));
    qd.push_back(series(log.qd[index]));
    qdd.push_back(series(log.qdd[index]));
    Json entry = Json::object();
    entry["name"] = joint.name;
    entry["unit"] = std::string(units_.joint_unit(joint));
    entry["limits"] = limits_json(joint, units_);
    entry["velocity_limit"] = json_number(units_.joint_from_si(joint, limits.velocity[i]));
    entry["acceleration_limit"] =
        acceleration_limits ? json_number(units_.joint_from_si(joint, limits.acceleration[i]))
                            : Json(nullptr);
    joints.push_back(std::move(entry));
  }
  out["joints"] = std::move(joints);
  out["q"] = std::move(q);
  out["qd"] = std::move(qd);
  out["qdd"] = std::move(qdd);
  // The tool path: FK of every sample, so that it is where the drawn robot's tool goes.
  Data data(model);
  Eigen::VectorXd q_si(model.dof());
  const int decimals = units_.length_decimals(4);
  Json path = Json::array();
  for (size_t k = 0; k < log.size(); ++k) {
    for (int i = 0; i < model.dof(); ++i) {
      q_si[i] = units_.joint_to_si(dof_joint(model, i), log.q[static_cast<size_t>(i)][k]);
    }
    forward_kinematics(model, data, q_si);
    const Eigen::Vector3d p =
        data.T_root_frame[static_cast<size_t>(setup_.tool_frame)].translation();
    path.push_back(Json::array({rounded(units_.length_from_si(p.x()), decimals),
                                rounded(units_.length_from_si(p.y()), decimals),
                                rounded(units_.length_from_si(p.z()), decimals)}));
  }
  out["path"] = std::move(path);
  out["frame"] = model.frames()[static_cast<size_t>(setup_.tool_frame)].name;
  out["relative_to"] = model.frames().front().name;
  out["units"] = units_.to_json();
  return out;
}

}  // namespace armkin::cli
