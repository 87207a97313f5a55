#include "armkin/robots/registry.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "armkin/error.hpp"
#include "armkin/robots/rrp.hpp"

namespace armkin {

namespace {

Model build_rrp(const std::map<std::string, double>& overrides) {
  RrpParameters p;
  for (const auto& [name, value] : overrides) p.set(name, value);
  return make_rrp_model(p);
}

std::vector<BuiltinRobot> make_registry() {
  std::vector<BuiltinRobot> robots;
  robots.push_back({"rrp",
                    "spherical RRP arm of the seed homework (base yaw, shoulder pitch, prismatic "
                    "boom)",
                    make_rrp_model().parameters(), &build_rrp});
  return robots;
}

}  // namespace

const std::vector<BuiltinRobot>& builtin_robots() {
  static const std::vector<BuiltinRobot> robots = make_registry();
  return robots;
}

Model make_builtin_robot(std::string_view name, const std::map<std::string, double>& overrides) {
  std::vector<std::string_view> names;
  for (const auto& robot : builtin_robots()) {
    if (robot.name == name) return robot.build(overrides);
    names.push_back(robot.name);
  }
  throw Error(fmt::format("unknown robot '{}': expected one of {}", name, fmt::join(names, ", ")));
}

}  // namespace armkin
