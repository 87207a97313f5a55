// armkin robots: the built-in models, with their parameters and defaults.
#include <fmt/format.h>

#include <memory>

#include "armkin/robots/registry.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "output.hpp"

namespace armkin::cli {

namespace {

struct RobotsOptions {
  UnitOptions units;
  bool json = false;
};

int run_robots(const RobotsOptions& o) {
  const Units units = o.units.resolve();
  if (o.json) {
    Json robots = Json::array();
    for (const BuiltinRobot& robot : builtin_robots()) {
      Json parameters = Json::array();
      for (const Parameter& p : robot.defaults) {
        parameters.push_back({{"name", p.name},
                              {"default", json_number(units.parameter_from_si(p, p.value))},
                              {"unit", std::string(units.parameter_unit(p))}});
      }
      const Model model = robot.build({});
      robots.push_back({{"name", robot.name},
                        {"description", robot.description},
                        {"dof", model.dof()},
                        {"joints", model.dof_names()},
                        {"parameters", std::move(parameters)}});
    }
    print_line(Json{{"robots", std::move(robots)}, {"units", units.to_json()}}.dump(2));
    return kExitOk;
  }
  TextTable table;
  table.align_left(2);
  table.add_row({"name", "dof", "description"});
  for (const BuiltinRobot& robot : builtin_robots()) {
    std::string parameters;
    for (const Parameter& p : robot.defaults) {
      if (!parameters.empty()) parameters += ", ";
      const std::string_view unit = units.parameter_unit(p);
      parameters += fmt::format("{}={:g}{}{}", p.name, units.parameter_from_si(p, p.value),
                                unit.empty() ? "" : " ", unit);
    }
    table.add_row({robot.name, fmt::format("{}", robot.build({}).dof()), robot.description});
    if (!parameters.empty()) table.add_row({"", "", "  parameters: " + parameters});
  }
  fmt::print("{}", table.render());
  return kExitOk;
}

}  // namespace

Subcommand add_robots_command(CLI::App& parent) {
  auto o = std::make_shared<RobotsOptions>();
  CLI::App* app = parent.add_subcommand("robots", "List the built-in robot models");
  add_unit_options(*app, o->units);
  app->add_flag("--json", o->json, "machine-readable output");
  app->footer("Use one with --robot NAME (and --param NAME=VALUE) on any subcommand.\n" +
              help_footer());
  return {app, [o] { return run_robots(*o); }};
}

}  // namespace armkin::cli
