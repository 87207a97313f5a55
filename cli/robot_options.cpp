#include "robot_options.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>

#include "armkin/error.hpp"
#include "armkin/io/csv.hpp"
#include "armkin/robots/registry.hpp"

namespace armkin::cli {

namespace {

const BuiltinRobot& find_builtin(const std::string& name) {
  std::vector<std::string> names;
  for (const BuiltinRobot& robot : builtin_robots()) {
    if (robot.name == name) return robot;
    names.push_back(robot.name);
  }
  throw Error(fmt::format("--robot: unknown robot '{}': expected one of {}", name,
                          fmt::join(names, ", ")));
}

const Parameter& find_parameter(const BuiltinRobot& robot, std::string_view name) {
  std::vector<std::string> names;
  for (const Parameter& p : robot.defaults) {
    if (p.name == name) return p;
    names.push_back(p.name);
  }
  throw Error(fmt::format("--param: robot '{}' has no parameter '{}': expected one of {}",
                          robot.name, name, fmt::join(names, ", ")));
}

}  // namespace

void add_robot_options(CLI::App& app, RobotOptions& options) {
  app.add_option("--robot", options.robot,
                 "built-in robot model (default rrp); `armkin info --robot NAME` describes one")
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
}

bool RobotSetup::has_ik() const { return rrp_ik.has_value(); }

std::string RobotSetup::ik_solver_name() const {
  if (rrp_ik) return "closed form (spherical RRP arm)";
  return "none";
}

IkResult RobotSetup::solve_ik(const Eigen::Vector3d& p_root_tool,
                              const std::optional<Eigen::VectorXd>& seed) const {
  if (seed && seed->size() != model.dof()) {
    throw Error(fmt::format("--seed: expected {} joint values ({}), got {}", model.dof(),
                            fmt::join(model.dof_names(), ", "), seed->size()));
  }
  if (rrp_ik) {
    std::optional<Eigen::Vector3d> seed3;
    if (seed) seed3 = Eigen::Vector3d((*seed)[0], (*seed)[1], (*seed)[2]);
    return rrp_ik->solve(p_root_tool, seed3);
  }
  // A numerical solver for general chains belongs here, when the library has one.
  throw Error(fmt::format("no IK solver is available yet for model '{}' (tool frame '{}'): only "
                          "spherical RRP arms have a closed-form solver so far",
                          model.name(), model.frames()[static_cast<size_t>(tool_frame)].name));
}

RobotSetup make_robot_setup(const RobotOptions& options, const Units& units) {
  const BuiltinRobot& robot = find_builtin(options.robot);
  std::map<std::string, double> overrides_si;
  std::vector<ParameterOverride> overrides;
  for (const std::string& item : options.params) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw Error(fmt::format("--param: expected NAME=VALUE, got '{}'", item));
    }
    const std::string name = item.substr(0, eq);
    const Parameter& parameter = find_parameter(robot, name);
    const std::string text = item.substr(eq + 1);
    const std::optional<double> value = parse_csv_number(text);
    if (!value) {
      throw Error(fmt::format("--param {}: {}", name, describe_bad_number(text)));
    }
    const double si = units.parameter_to_si(parameter, *value);
    overrides_si[name] = si;
  }
  for (const auto& [name, si] : overrides_si) {
    const Parameter& parameter = find_parameter(robot, name);
    if (si != parameter.value) {
      Parameter changed = parameter;
      changed.value = si;
      overrides.push_back({changed, parameter.value});
    }
  }

  RobotSetup setup{robot.build(overrides_si), {}, 0, std::nullopt, std::move(overrides)};
  setup.description = fmt::format("built-in robot '{}': {}", robot.name, robot.description);
  setup.tool_frame = setup.model.tool_frame();
  if (auto structure = detect_rrp(setup.model, setup.tool_frame)) setup.rrp_ik.emplace(*structure);
  return setup;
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
