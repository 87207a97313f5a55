#include "api.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <exception>
#include <numbers>
#include <optional>
#include <regex>
#include <utility>
#include <vector>

#include "armkin/data.hpp"
#include "armkin/error.hpp"
#include "armkin/ik/random.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/pose.hpp"
#include "ik_output.hpp"
#include "json_request.hpp"
#include "skeleton.hpp"

namespace armkin::cli {

namespace {

using nlohmann::json;

/// JSON text of `value`; invalid UTF-8 (echoed from a query string) is replaced, never thrown.
std::string dump(const Json& value) {
  return value.dump(-1, ' ', false, Json::error_handler_t::replace);
}

/// A 501: the request is well formed but the model has no IK solver.
struct NoSolver : Error {
  using Error::Error;
};

/// The joint names with their units, "theta1 [deg]", in q order.
std::vector<std::string> joint_labels(const Model& model, const Units& units) {
  std::vector<std::string> out;
  for (int i = 0; i < model.dof(); ++i) {
    const Joint& joint = dof_joint(model, i);
    out.push_back(fmt::format("{} [{}]", joint.name, units.joint_unit(joint)));
  }
  return out;
}

Eigen::VectorXd q_from_display(const Model& model, const std::vector<double>& values,
                               const Units& units) {
  Eigen::VectorXd q(model.dof());
  for (int i = 0; i < model.dof(); ++i) {
    q[i] = units.joint_to_si(dof_joint(model, i), values[static_cast<size_t>(i)]);
  }
  return q;
}

/// The interval a joint is sampled and slid in, SI: its limits, or one turn / +-1 m when unlimited.
std::pair<double, double> finite_range(const Joint& joint) {
  const bool angle = joint.type != JointType::prismatic;
  const double lo = std::isfinite(joint.lower) ? joint.lower : (angle ? -std::numbers::pi : -1.0);
  const double hi = std::isfinite(joint.upper) ? joint.upper : (angle ? std::numbers::pi : 1.0);
  return {lo, hi};
}

Eigen::VectorXd random_configuration(const Model& model, Xoshiro256& random) {
  Eigen::VectorXd q(model.dof());
  for (int i = 0; i < model.dof(); ++i) {
    const auto [lo, hi] = finite_range(dof_joint(model, i));
    q[i] = random.uniform(lo, hi);
  }
  return q;
}

/// q with every joint at 0, clamped into its limits (the home pose the page starts from).
Eigen::VectorXd home_configuration(const Model& model) {
  Eigen::VectorXd q(model.dof());
  for (int i = 0; i < model.dof(); ++i) {
    const Joint& joint = dof_joint(model, i);
    q[i] = std::clamp(0.0, joint.lower, joint.upper);
  }
  return q;
}

Json vector_json(const Eigen::Vector3d& v) {
  return Json::array({json_number(v.x()), json_number(v.y()), json_number(v.z())});
}

Json length_vector_json(const Eigen::Vector3d& v, const Units& units) {
  return vector_json(Eigen::Vector3d(units.length_from_si(v.x()), units.length_from_si(v.y()),
                                     units.length_from_si(v.z())));
}

std::string frame_name(const Model& model, int frame) {
  return model.frames()[static_cast<size_t>(frame)].name;
}

/// The status in words, for the page to show as it is.
std::string ik_summary(const IkResult& result, const Units& units) {
  const size_t valid =
      static_cast<size_t>(std::count_if(result.solutions.begin(), result.solutions.end(),
                                        [](const IkSolution& s) { return s.valid; }));
  const std::string count =
      fmt::format("{} solution{}, {} within the joint limits", result.solutions.size(),
                  result.solutions.size() == 1 ? "" : "s", valid);
  switch (result.status) {
    case IkStatus::solved:
      return fmt::format("Solved: {}.", count);
    case IkStatus::singular:
      return fmt::format("Solved at a singular configuration (a joint is free): {}.", count);
    case IkStatus::unreachable:
      return fmt::format(
          "Unreachable: the target lies {} {} outside the workspace.",
          fixed(units.length_from_si(result.distance_outside), units.length_decimals(1)),
          units.length_name());
    case IkStatus::outside_limits:
      return "Outside the joint limits: the target is reachable only with a joint beyond its "
             "limits; the closest such solution is listed, the arm stays where it is.";
    case IkStatus::not_converged:
      return "Not converged: the numerical solver found no configuration that reaches the "
             "target; the arm stays where it is.";
    case IkStatus::invalid_input:
      return "Invalid target: a coordinate is not a finite number.";
  }
  return std::string(to_string(result.status));
}

/// A solver message with every length ("0.5 m", "350 mm") and angle ("0.1 rad", "5 deg") in the
/// display units, so that a millimetre page never shows metres.
std::string message_in_units(const std::string& message, const Units& units) {
  static const std::regex quantity(R"((-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?) (mm|m|rad|deg)\b)");
  std::string out;
  auto begin = std::sregex_iterator(message.begin(), message.end(), quantity);
  size_t at = 0;
  for (auto it = begin; it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    out += message.substr(at, static_cast<size_t>(m.position(0)) - at);
    at = static_cast<size_t>(m.position(0) + m.length(0));
    const double value = std::strtod(m.str(1).c_str(), nullptr);
    const std::string unit = m.str(2);
    if (unit == "mm" || unit == "m") {
      const double si = unit == "mm" ? value * 1e-3 : value;
      out += fmt::format("{:.6g} {}", units.length_from_si(si), units.length_name());
    } else {
      const double si = unit == "deg" ? value * std::numbers::pi / 180.0 : value;
      out += fmt::format("{:.6g} {}", units.angle_from_si(si), units.angle_name());
    }
  }
  return out + message.substr(at);
}

}  // namespace

ApiResponse api_error(int status, std::string_view message) {
  Json body = Json::object();
  body["error"] = std::string(message);
  body["status"] = status;
  return {status, dump(body)};
}

namespace {

/// Runs a handler: 200 with its JSON, or the error response for what it threw.
template <typename Handler>
ApiResponse guarded(Handler&& handler) {
  try {
    return {200, dump(handler())};
  } catch (const NoSolver& e) {
    return api_error(501, e.what());
  } catch (const Error& e) {
    return api_error(400, e.what());
  } catch (const std::exception& e) {
    return api_error(500, fmt::format("internal error: {}", e.what()));
  }
}

}  // namespace

ApiResponse ViewerApi::model() const {
  return guarded([&] { return model_json(); });
}

ApiResponse ViewerApi::fk(std::string_view body) const {
  return guarded([&] { return fk_json(body); });
}

ApiResponse ViewerApi::ik(std::string_view body) const {
  return guarded([&] { return ik_json(body); });
}

ApiResponse ViewerApi::workspace(const ApiQuery& query) const {
  return guarded([&] { return workspace_json(query); });
}

ApiResponse ViewerApi::trajectory() const {
  return guarded([&] { return served_trajectory_json(); });
}

ApiResponse ViewerApi::plan_trajectory(std::string_view body) const {
  return guarded([&] { return plan_trajectory_json(body); });
}

ViewerApi::ViewerApi(RobotSetup setup, Units units, ViewerVisuals visuals)
    : setup_(std::move(setup)), units_(units), visuals_(std::move(visuals)) {
  const Model& model = setup_.model;
  Data data(model);
  Xoshiro256 random(0);
  for (int k = 0; k <= 512; ++k) {
    forward_kinematics(model, data,
                       k == 0 ? home_configuration(model) : random_configuration(model, random));
    for (const Eigen::Isometry3d& T : data.T_root_frame) {
      reach_m_ = std::max(reach_m_, T.translation().norm());
    }
  }
  if (!(reach_m_ > 1e-6)) reach_m_ = 1.0;  // a model whose frames all stay at the root
}

Json ViewerApi::model_json() const {
  const Model& model = setup_.model;
  const Eigen::VectorXd home = home_configuration(model);
  Json out = Json::object();
  out["name"] = model.name();
  out["description"] = setup_.description;
  out["units"] = units_.to_json();
  out["decimals"] = {{"length", units_.length_decimals(3)}, {"angle", units_.angle_decimals(3)}};
  out["dof"] = model.dof();
  Json joints = Json::array();
  for (int i = 0; i < model.dof(); ++i) {
    const Joint& joint = dof_joint(model, i);
    auto [lo, hi] = finite_range(joint);
    if (joint.type == JointType::prismatic) {
      if (!std::isfinite(joint.lower)) lo = -reach_m_;
      if (!std::isfinite(joint.upper)) hi = reach_m_;
    }
    Json entry = Json::object();
    entry["name"] = joint.name;
    entry["type"] = std::string(to_string(joint.type));
    entry["unit"] = std::string(units_.joint_unit(joint));
    entry["limits"] = limits_json(joint, units_);
    entry["range"] = Json::array({json_number(units_.joint_from_si(joint, lo)),
                                  json_number(units_.joint_from_si(joint, hi))});
    entry["home"] = json_number(units_.joint_from_si(joint, home[i]));
    entry["decimals"] = units_.joint_decimals(joint, 3);
    joints.push_back(std::move(entry));
  }
  out["joints"] = std::move(joints);
  Json frames = Json::array();
  for (const Frame& frame : model.frames()) {
    Json entry = Json::object();
    entry["name"] = frame.name;
    entry["parent"] =
        frame.parent_frame < 0 ? Json(nullptr) : Json(frame_name(model, frame.parent_frame));
    frames.push_back(std::move(entry));
  }
  out["frames"] = std::move(frames);
  out["root_frame"] = frame_name(model, 0);
  out["tool_frame"] = frame_name(model, setup_.tool_frame);
  out["ik"] = {{"available", setup_.has_ik()}, {"solver", setup_.ik_solver_name()}};
  out["reach"] = json_number(units_.length_from_si(reach_m_));
  Json parameters = Json::array();
  for (const Parameter& p : model.parameters()) {
    parameters.push_back({{"name", p.name},
                          {"value", json_number(units_.parameter_from_si(p, p.value))},
                          {"unit", std::string(units_.parameter_unit(p))}});
  }
  out["parameters"] = std::move(parameters);
  out["visuals"] = visuals_json();
  out["visual_warnings"] = visuals_.warnings;
  return out;
}

Json ViewerApi::visuals_json() const {
  Json out = Json::array();
  for (size_t k = 0; k < visuals_.visuals.size(); ++k) {
    const UrdfVisual& v = visuals_.visuals[k];
    const Eigen::Quaterniond q(v.T_frame_visual.linear());
    Json entry = Json::object();
    entry["frame"] = v.frame;
    entry["link"] = v.link;
    entry["shape"] = std::string(to_string(v.shape));
    entry["position"] = length_vector_json(v.T_frame_visual.translation(), units_);
    entry["quaternion"] = Json::array(
        {json_number(q.x()), json_number(q.y()), json_number(q.z()), json_number(q.w())});
    if (v.shape == VisualShape::mesh) {
      entry["mesh"] = v.mesh;
      entry["url"] = visuals_.urls[k].empty() ? Json(nullptr) : Json(visuals_.urls[k].substr(1));
      entry["format"] = mesh_format(visuals_.urls[k]);
      entry["scale"] = vector_json(v.mesh_scale);
    } else {
      entry["size"] = length_vector_json(v.size, units_);
    }
    entry["color"] = v.rgba ? Json::array({json_number(v.rgba->x()), json_number(v.rgba->y()),
                                           json_number(v.rgba->z()), json_number(v.rgba->w())})
                            : Json(nullptr);
    entry["material"] = v.material;
    out.push_back(std::move(entry));
  }
  return out;
}

Json ViewerApi::fk_json(std::string_view body) const {
  const Model& model = setup_.model;
  const json request = parse_json_object(body, "fk", {"q"}, kApiMaxBodyBytes, kApiMaxDepth);
  if (!request.contains("q")) {
    throw Error(fmt::format("fk: missing key 'q': expected {{\"q\": [{}]}}",
                            fmt::join(joint_labels(model, units_), ", ")));
  }
  const Eigen::VectorXd q = q_from_display(
      model, json_number_array(request, "q", joint_labels(model, units_), "fk"), units_);
  Data data(model);
  forward_kinematics(model, data, q);

  Json out = Json::object();
  out["model"] = model.name();
  out["frame"] = frame_name(model, setup_.tool_frame);
  out["relative_to"] = frame_name(model, 0);
  add_pose_json(out, data.T_root_frame[static_cast<size_t>(setup_.tool_frame)], units_);
  out["joints"] = joints_json(model, q, units_);
  out["q"] = q_json(model, q, units_);
  Json violations = Json::array();
  for (const LimitViolation& v : limit_violations(model, q)) {
    const Joint& joint = dof_joint(model, v.dof);
    violations.push_back({{"joint", joint.name},
                          {"value", json_number(units_.joint_from_si(joint, v.value))},
                          {"limits", limits_json(joint, units_)}});
  }
  out["within_limits"] = violations.empty();
  out["limit_violations"] = std::move(violations);

  Json frames = Json::array();
  for (size_t f = 0; f < model.frames().size(); ++f) {
    Json entry = Json::object();
    entry["name"] = model.frames()[f].name;
    add_pose_json(entry, data.T_root_frame[f], units_);
    frames.push_back(std::move(entry));
  }
  out["frames"] = std::move(frames);
  // What the page draws: the skeleton `armkin render` draws (skeleton.hpp). Each moving joint's
  // anchor is fixed on its parent (the child's origin at q = 0); its axis is in the root frame.
  const Skeleton skeleton = skeleton_at(model, data);
  Json segments = Json::array();
  for (const SkeletonSegment& s : skeleton.segments) {
    segments.push_back({{"joint", model.joints()[static_cast<size_t>(s.joint)].name},
                        {"kind", s.rod ? "rod" : "link"},
                        {"parent", frame_name(model, s.parent_frame)},
                        {"child", frame_name(model, s.child_frame)},
                        {"from", length_vector_json(s.from, units_)},
                        {"to", length_vector_json(s.to, units_)}});
  }
  out["skeleton"] = {{"segments", std::move(segments)}};
  Json axes = Json::array();
  for (const SkeletonJoint& m : skeleton.joints) {
    const Joint& joint = model.joints()[static_cast<size_t>(m.joint)];
    Json entry = Json::object();
    entry["name"] = joint.name;
    entry["type"] = std::string(to_string(joint.type));
    entry["parent"] = frame_name(model, joint.parent_frame);
    entry["child"] = frame_name(model, joint.child_frame);
    entry["anchor"] = length_vector_json(m.anchor, units_);
    entry["axis"] = vector_json(m.axis);
    entry["value"] = json_number(units_.joint_from_si(joint, data.joint_values[m.joint]));
    axes.push_back(std::move(entry));
  }
  out["joint_axes"] = std::move(axes);
  out["units"] = units_.to_json();
  return out;
}

Json ViewerApi::ik_json(std::string_view body) const {
  const Model& model = setup_.model;
  const json request =
      parse_json_object(body, "ik", {"all", "lock", "quaternion", "rpy", "seed", "target"},
                        kApiMaxBodyBytes, kApiMaxDepth);
  const std::string L(units_.length_name());
  const std::string A(units_.angle_name());
  if (!request.contains("target")) {
    throw Error(
        fmt::format("ik: missing key 'target': expected {{\"target\": [x, y, z]}} in {}", L));
  }
  const std::vector<double> target = json_number_array(
      request, "target", {"x [" + L + "]", "y [" + L + "]", "z [" + L + "]"}, "ik");
  std::optional<Eigen::VectorXd> seed;
  if (request.contains("seed") && !request.at("seed").is_null()) {
    seed = q_from_display(
        model, json_number_array(request, "seed", joint_labels(model, units_), "ik"), units_);
  }
  // The orientation, when given: a quaternion [x, y, z, w] or roll, pitch, yaw (angle units).
  const bool has_quaternion = request.contains("quaternion") && !request.at("quaternion").is_null();
  const bool has_rpy = request.contains("rpy") && !request.at("rpy").is_null();
  if (has_quaternion && has_rpy) {
    throw Error("ik: give the orientation as 'quaternion' or as 'rpy', not both");
  }
  std::optional<Eigen::Matrix3d> R_root_tool;
  if (has_quaternion) {
    const std::vector<double> v =
        json_number_array(request, "quaternion", {"qx", "qy", "qz", "qw"}, "ik");
    const Eigen::Quaterniond quaternion(v[3], v[0], v[1], v[2]);
    if (!(quaternion.norm() > 1e-9)) {
      throw Error(fmt::format("ik: 'quaternion' must be a non-zero [qx, qy, qz, qw], got [{}]",
                              fmt::join(v, ", ")));
    }
    R_root_tool = quaternion.normalized().toRotationMatrix();
  } else if (has_rpy) {
    const std::vector<double> v = json_number_array(
        request, "rpy", {"roll [" + A + "]", "pitch [" + A + "]", "yaw [" + A + "]"}, "ik");
    R_root_tool = rotation_from_rpy(Eigen::Vector3d(
        units_.angle_to_si(v[0]), units_.angle_to_si(v[1]), units_.angle_to_si(v[2])));
  }
  if (!setup_.has_ik()) {
    throw NoSolver(fmt::format("ik: no IK solver is available for model '{}' (tool frame '{}')",
                               model.name(), frame_name(model, setup_.tool_frame)));
  }
  const Eigen::Vector3d p(units_.length_to_si(target[0]), units_.length_to_si(target[1]),
                          units_.length_to_si(target[2]));
  bool all = false;
  if (request.contains("all") && !request.at("all").is_null()) {
    if (!request.at("all").is_boolean()) {
      throw Error(
          fmt::format("ik: key 'all': expected true or false, got {}", request.at("all").dump()));
    }
    all = request.at("all").get<bool>();
  }
  // "lock": {"joint": value in display units, ...}: a solver holding those joints, this request.
  std::optional<RobotSetup> locked;
  if (request.contains("lock") && !request.at("lock").is_null()) {
    const json& lock = request.at("lock");
    if (!lock.is_object()) {
      throw Error(fmt::format("ik: key 'lock': expected an object {{\"joint\": value}}, got {}",
                              lock.dump()));
    }
    std::vector<JointLock> locks;
    for (const auto& [name, value] : lock.items()) {
      if (!value.is_number()) {
        throw Error(fmt::format("ik: lock '{}': expected a number, got {}", name, value.dump()));
      }
      locks.push_back(display_lock(model, units_, name, value.get<double>(), "ik: lock"));
    }
    if (!locks.empty()) locked = setup_.with_locks(std::move(locks));
  }
  const RobotSetup& setup = locked ? *locked : setup_;
  IkResult result;
  if (R_root_tool) {
    Eigen::Isometry3d T_root_tool = Eigen::Isometry3d::Identity();
    T_root_tool.linear() = *R_root_tool;
    T_root_tool.translation() = p;
    result = setup.solve_ik_pose(T_root_tool, seed, all);
  } else {
    result = setup.solve_ik(p, seed, all);
  }

  Json out = Json::object();
  out["status"] = std::string(to_string(result.status));
  out["ok"] = result.ok();
  out["summary"] = ik_summary(result, units_);
  out["message"] = message_in_units(result.message, units_);
  out["target"] = length_vector_json(p, units_);
  out["orientation"] = R_root_tool ? "pose" : "position only";
  if (R_root_tool) {
    const Eigen::Quaterniond q = quaternion_from_rotation(*R_root_tool);
    const Eigen::Vector3d rpy = rpy_from_rotation(*R_root_tool);
    out["target_quaternion"] = Json::array(
        {json_number(q.x()), json_number(q.y()), json_number(q.z()), json_number(q.w())});
    out["target_rpy"] = Json::array({json_number(units_.angle_from_si(rpy.x())),
                                     json_number(units_.angle_from_si(rpy.y())),
                                     json_number(units_.angle_from_si(rpy.z()))});
  }
  const auto solution_json = [&](const IkSolution& s) {
    return ik_solution_json(model, s, units_);
  };
  // An unreachable or unconverged target has no solution: what the solver returns then is the
  // closest approach it found, apart from the solutions (it does not reach the target).
  const bool failed =
      result.status == IkStatus::unreachable || result.status == IkStatus::not_converged;
  Json solutions = Json::array();
  if (!failed) {
    for (const IkSolution& s : result.solutions) solutions.push_back(solution_json(s));
  }
  out["preferred"] = result.ok() && !result.solutions.empty() ? Json(0) : Json(nullptr);
  out["solutions"] = std::move(solutions);
  out["closest_approach"] =
      failed && !result.solutions.empty() ? solution_json(result.solutions.front()) : Json(nullptr);
  out["distance_outside"] = json_number(units_.length_from_si(result.distance_outside));
  out["frame"] = frame_name(model, setup_.tool_frame);
  out["relative_to"] = frame_name(model, 0);
  out["solver"] = setup.ik_solver_name();
  out["units"] = units_.to_json();
  return out;
}

Json ViewerApi::workspace_json(const ApiQuery& query) const {
  int samples = kApiDefaultWorkspaceSamples;
  std::uint64_t seed = 1;
  for (const auto& [name, value] : query) {
    const char* begin = value.data();
    const char* end = begin + value.size();
    if (name == "samples") {
      const auto [ptr, ec] = std::from_chars(begin, end, samples);
      if (ec != std::errc() || ptr != end || samples < 1 || samples > kApiMaxWorkspaceSamples) {
        throw Error(fmt::format("workspace: samples must be a whole number from 1 to {}, got '{}'",
                                kApiMaxWorkspaceSamples, value));
      }
    } else if (name == "seed") {
      const auto [ptr, ec] = std::from_chars(begin, end, seed);
      if (ec != std::errc() || ptr != end) {
        throw Error(fmt::format("workspace: seed must be a whole number from 0 to {}, got '{}'",
                                UINT64_MAX, value));
      }
    } else {
      throw Error(
          fmt::format("workspace: unknown query parameter '{}': expected samples, seed", name));
    }
  }
  const Model& model = setup_.model;
  Data data(model);
  Xoshiro256 random(seed);
  const int decimals = units_.length_decimals(3);
  const double scale = std::pow(10.0, decimals);
  auto rounded = [&](double m) { return std::round(units_.length_from_si(m) * scale) / scale; };
  Json points = Json::array();
  for (int k = 0; k < samples; ++k) {
    forward_kinematics(model, data, random_configuration(model, random));
    const Eigen::Vector3d p =
        data.T_root_frame[static_cast<size_t>(setup_.tool_frame)].translation();
    points.push_back(Json::array(
        {json_number(rounded(p.x())), json_number(rounded(p.y())), json_number(rounded(p.z()))}));
  }
  Json out = Json::object();
  out["frame"] = frame_name(model, setup_.tool_frame);
  out["relative_to"] = frame_name(model, 0);
  out["samples"] = samples;
  out["seed"] = seed;
  out["points"] = std::move(points);
  out["units"] = units_.to_json();
  return out;
}

ApiResponse ViewerApi::handle(std::string_view method, std::string_view path, std::string_view body,
                              const ApiQuery& query) const {
  struct Route {
    std::string_view path;
    std::string_view method;
  };
  static constexpr Route routes[] = {{"/api/model", "GET"},      {"/api/fk", "POST"},
                                     {"/api/ik", "POST"},        {"/api/workspace", "GET"},
                                     {"/api/trajectory", "GET"}, {"/api/trajectory", "POST"}};
  std::vector<std::string_view> methods;  // those the path takes
  bool allowed = false;
  for (const Route& r : routes) {
    if (r.path != path) continue;
    methods.push_back(r.method);
    allowed = allowed || method == r.method || (method == "HEAD" && r.method == "GET");
  }
  if (methods.empty()) {
    return api_error(404, fmt::format("no API endpoint {}: expected GET /api/model, POST /api/fk, "
                                      "POST /api/ik, GET /api/workspace or GET|POST "
                                      "/api/trajectory",
                                      path));
  }
  if (!allowed) {
    return api_error(405,
                     fmt::format("{} takes {}, not {}", path, fmt::join(methods, " or "), method));
  }
  if (path == "/api/trajectory") return method == "POST" ? plan_trajectory(body) : trajectory();
  if (path == "/api/model") return model();
  if (path == "/api/fk") return fk(body);
  if (path == "/api/ik") return ik(body);
  return workspace(query);
}

}  // namespace armkin::cli
