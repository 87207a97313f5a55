#include "robot_options.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>

#include "armkin/data.hpp"
#include "armkin/error.hpp"
#include "armkin/io/csv.hpp"
#include "armkin/io/dh.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/pose.hpp"
#include "armkin/robots/registry.hpp"
#include "output.hpp"
#include "suggest.hpp"

namespace armkin::cli {

namespace {

const BuiltinRobot& find_builtin(const std::string& name) {
  std::vector<std::string> names;
  for (const BuiltinRobot& robot : builtin_robots()) {
    if (robot.name == name) return robot;
    names.push_back(robot.name);
  }
  throw Error(
      fmt::format("--robot: unknown robot '{}': expected one of {}", name, fmt::join(names, ", ")));
}

const Parameter& find_parameter(const BuiltinRobot& robot, std::string_view name) {
  std::vector<std::string> names;
  for (const Parameter& p : robot.defaults) {
    if (p.name == name) return p;
    names.push_back(p.name);
  }
  if (names.empty()) {
    throw Error(
        fmt::format("--param {}: robot '{}' has no parameters (its dimensions are "
                    "fixed); for other dimensions, describe the arm in a DH table "
                    "(--dh FILE) or a URDF file (--urdf FILE)",
                    name, robot.name));
  }
  throw Error(fmt::format("--param: robot '{}' has no parameter '{}': expected one of {}",
                          robot.name, name, fmt::join(names, ", ")));
}

}  // namespace

void add_robot_options(CLI::App& app, RobotOptions& options) {
  auto* robot = app.add_option("--robot", options.robot,
                               "built-in robot model (default rrp; `armkin robots` lists them)")
                    ->type_name("NAME")
                    ->group("Model");
  app.add_option("--param", options.params,
                 "override a model parameter, e.g. --param L1=400 (lengths in --length units, "
                 "angles in --angle units); repeatable")
      ->type_name("NAME=VALUE")
      ->expected(1)
      ->allow_extra_args(false)  // one NAME=VALUE per --param: joint values may follow
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->group("Model");
  auto* urdf = app.add_option("--urdf", options.urdf, "load the robot from a URDF file")
                   ->type_name("FILE")
                   ->group("Model");
  auto* dh =
      app.add_option("--dh", options.dh, "load the robot from a DH table file (docs/models.md)")
          ->type_name("FILE")
          ->group("Model");
  app.add_option("--base", options.base, "URDF chain base link (default: the root link)")
      ->type_name("LINK")
      ->group("Model");
  app.add_option("--tip", options.tip,
                 "chain tip link, the tool frame (default: the single deepest leaf)")
      ->type_name("LINK")
      ->group("Model");
  app.add_option("--solver", options.solver,
                 "IK solver: auto (a closed form when the chain has one, else numerical), analytic "
                 "(the closed form, or an error saying why there is none) or numeric")
      ->type_name("auto|analytic|numeric")
      ->group("Model");
  urdf->excludes(robot)->excludes(dh);
  dh->excludes(robot);
}

void add_lock_option(CLI::App& app, RobotOptions& options) {
  app.add_option("--lock", options.locks,
                 "hold a joint at a value during IK, e.g. --lock iiwa_joint_3=30 (VALUE in "
                 "--angle or --length units); a 7-DoF arm with one joint locked may get a closed "
                 "form (docs/ik.md); repeatable")
      ->type_name("JOINT=VALUE")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->group("Model");
}

bool RobotSetup::has_ik() const {
  return ik && ik->method() != IkMethod::none;
}

std::string RobotSetup::ik_solver_name() const {
  return ik ? ik->description() : "none";
}

namespace {

IkSolver& ik_solver(const RobotSetup& setup, const std::optional<Eigen::VectorXd>& seed) {
  if (seed && seed->size() != setup.model.dof()) {
    throw Error(fmt::format("--seed: expected {} joint values ({}), got {}", setup.model.dof(),
                            fmt::join(setup.model.dof_names(), ", "), seed->size()));
  }
  if (!setup.has_ik()) {
    throw Error(fmt::format(
        "no IK solver for model '{}' (tool frame '{}'): the chain has no "
        "moving joint",
        setup.model.name(), setup.model.frames()[static_cast<size_t>(setup.tool_frame)].name));
  }
  return *setup.ik;
}

}  // namespace

IkResult RobotSetup::solve_ik(const Eigen::Vector3d& p_root_tool,
                              const std::optional<Eigen::VectorXd>& seed, bool all) const {
  IkSolver& solver = ik_solver(*this, seed);
  const IkTarget target = IkTarget::position(p_root_tool);
  return all ? solver.solve_all(target, seed) : solver.solve(target, seed);
}

IkResult RobotSetup::solve_ik_pose(const Eigen::Isometry3d& T_root_tool,
                                   const std::optional<Eigen::VectorXd>& seed, bool all) const {
  IkSolver& solver = ik_solver(*this, seed);
  const IkTarget target = IkTarget::pose(T_root_tool);
  return all ? solver.solve_all(target, seed) : solver.solve(target, seed);
}

namespace {

/// The model named by the options, with the notes of its loader.
Model load_model(const RobotOptions& options, const Units& units,
                 std::vector<ParameterOverride>& overrides, std::string& description) {
  if (!options.urdf.empty() || !options.dh.empty()) {
    if (!options.params.empty()) {
      throw Error("--param: parameters belong to built-in robots; edit the file instead");
    }
  }
  if (!options.urdf.empty()) {
    std::vector<std::string> notes;
    Model model = load_urdf_file(options.urdf, ChainSelection{options.base, options.tip}, &notes);
    int urdfdom_warnings = 0;
    for (const std::string& n : notes) {
      note(fmt::format("{}: {}", options.urdf, n));
      if (n.starts_with("urdfdom: ")) ++urdfdom_warnings;
    }
    if (urdfdom_warnings > 1) {
      note(fmt::format("{}: {} distinct urdfdom warnings above, each shown once", options.urdf,
                       urdfdom_warnings));
    }
    description = fmt::format("URDF file '{}', chain {} -> {}", options.urdf,
                              model.frames().front().name, model.frames().back().name);
    return model;
  }
  if (!options.base.empty()) throw Error("--base: only a URDF model (--urdf FILE) has a base link");
  Model model = [&] {
    if (!options.dh.empty()) {
      description = fmt::format("DH table '{}'", options.dh);
      return load_dh_file(options.dh);
    }
    const BuiltinRobot& robot = find_builtin(options.robot.empty() ? "rrp" : options.robot);
    std::map<std::string, double> overrides_si;
    for (const std::string& item : options.params) {
      const size_t eq = item.find('=');
      if (eq == std::string::npos || eq == 0) {
        throw Error(fmt::format("--param: expected NAME=VALUE, got '{}'", item));
      }
      const std::string name = item.substr(0, eq);
      const Parameter& parameter = find_parameter(robot, name);
      const std::string text = item.substr(eq + 1);
      const std::optional<double> value = parse_csv_number(text);
      if (!value) throw Error(fmt::format("--param {}: {}", name, describe_bad_number(text)));
      overrides_si[name] = units.parameter_to_si(parameter, *value);
    }
    for (const auto& [name, si] : overrides_si) {
      const Parameter& parameter = find_parameter(robot, name);
      if (si != parameter.value) {
        Parameter changed = parameter;
        changed.value = si;
        overrides.push_back({changed, parameter.value});
      }
    }
    description = fmt::format("built-in robot '{}': {}", robot.name, robot.description);
    return robot.build(overrides_si);
  }();
  return model;
}

}  // namespace

JointLock display_lock(const Model& model, const Units& units, const std::string& name,
                       double value, std::string_view where) {
  try {
    JointLock lock = lock_joint(model, name, value);
    lock.value = units.joint_to_si(model.joints()[static_cast<size_t>(lock.joint)], value);
    return lock;
  } catch (const Error& e) {
    const std::optional<std::string> near =
        model.find_joint(name) ? std::nullopt : nearest_name(name, model.dof_names());
    throw Error(fmt::format("{}: {}{}", where, e.what(),
                            near ? fmt::format(" (did you mean '{}'?)", *near) : ""));
  }
}

RobotSetup RobotSetup::with_locks(std::vector<JointLock> locks) const {
  RobotSetup out = *this;
  IkSolverOptions options = ik ? ik->options() : IkSolverOptions{};
  options.locks = std::move(locks);
  out.ik = std::make_shared<IkSolver>(model, tool_frame, options);
  return out;
}

RobotSetup make_robot_setup(const RobotOptions& options, const Units& units) {
  std::vector<ParameterOverride> overrides;
  std::string description;
  Model model = load_model(options, units, overrides, description);
  int tool_frame = model.tool_frame();
  if (!options.tip.empty() && options.urdf.empty()) {
    tool_frame = model.find_frame(options.tip).value_or(-1);
    if (tool_frame < 0) (void)model.frame_index(options.tip);  // throws, listing the frames
  }
  IkSolverOptions ik_options;
  ik_options.choice = parse_ik_solver_choice(options.solver, "--solver");
  for (const std::string& item : options.locks) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw Error(fmt::format("--lock: expected JOINT=VALUE, got '{}'", item));
    }
    const std::string text = item.substr(eq + 1);
    const std::optional<double> value = parse_csv_number(text);
    if (!value) throw Error(fmt::format("--lock {}: {}", item, describe_bad_number(text)));
    ik_options.locks.push_back(
        display_lock(model, units, item.substr(0, eq), *value, "--lock " + item));
  }
  // A chain without a moving joint gets method none: FK still works, IK says why it cannot.
  std::shared_ptr<IkSolver> ik;
  try {
    ik = std::make_shared<IkSolver>(model, tool_frame, ik_options);
  } catch (const Error& e) {
    if (options.locks.empty()) throw;
    throw Error(fmt::format("--lock {}: {}", fmt::join(options.locks, " --lock "), e.what()));
  }
  return RobotSetup{std::move(model), std::move(description), tool_frame, std::move(overrides),
                    std::move(ik)};
}

std::string robot_help_text() {
  size_t width = 0;
  for (const BuiltinRobot& robot : builtin_robots()) width = std::max(width, robot.name.size());
  std::string text = "Built-in robots (--robot NAME; --param NAME=VALUE sets their parameters):\n";
  for (const BuiltinRobot& robot : builtin_robots()) {
    text += fmt::format("  {:<{}}  {}\n", robot.name, width, robot.description);
    if (robot.defaults.empty()) continue;
    std::vector<std::string> names;
    for (const Parameter& p : robot.defaults) names.push_back(p.name);
    text += fmt::format("  {:<{}}  parameters: {}\n", "", width, fmt::join(names, ", "));
  }
  return text;
}

}  // namespace armkin::cli
