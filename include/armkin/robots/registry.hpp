#pragma once
// The built-in robot models, by name, with their settable parameters.
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "armkin/model.hpp"

namespace armkin {

/// One built-in robot: its name, a one-line description, its parameters (SI defaults) and how to
/// build it from parameter overrides.
struct BuiltinRobot {
  std::string name;
  std::string description;
  std::vector<Parameter> defaults;
  Model (*build)(const std::map<std::string, double>& overrides);  ///< SI values by name
};

/// Every built-in robot, in a stable order ("rrp" first).
const std::vector<BuiltinRobot>& builtin_robots();

/// Builds the built-in robot `name` with parameter overrides (SI); throws Error naming the known
/// robots or parameters when one is unknown.
Model make_builtin_robot(std::string_view name,
                         const std::map<std::string, double>& overrides = {});

}  // namespace armkin
