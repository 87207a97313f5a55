#include "armkin/robots/registry.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "armkin/error.hpp"
#include "armkin/io/dh.hpp"
#include "armkin/robots/dh_arms.hpp"
#include "armkin/robots/planar.hpp"
#include "armkin/robots/rrp.hpp"
#include "armkin/robots/scara.hpp"

namespace armkin {

namespace {

Model build_rrp(const std::map<std::string, double>& overrides) {
  RrpParameters p;
  for (const auto& [name, value] : overrides) p.set(name, value);
  return make_rrp_model(p);
}

// The published tables have no settable parameters.
Model build_fixed_table(std::string_view robot, const std::map<std::string, double>& overrides,
                        DhTable (*table)()) {
  if (!overrides.empty()) {
    throw Error(
        fmt::format("robot '{}' has no parameters, got '{}'", robot, overrides.begin()->first));
  }
  return make_dh_model(table());
}

Model build_scara(const std::map<std::string, double>& overrides) {
  ScaraParameters p;
  for (const auto& [name, value] : overrides) p.set(name, value);
  return make_dh_model(scara_dh_table(p));
}

// A planar arm with link lengths L1..Ln, defaults `lengths`.
Model build_planar(const std::string& robot, std::vector<double> lengths,
                   const std::map<std::string, double>& overrides) {
  for (const auto& [name, value] : overrides) {
    bool known = false;
    for (size_t i = 0; i < lengths.size(); ++i) {
      if (name == fmt::format("L{}", i + 1)) {
        lengths[i] = value;
        known = true;
      }
    }
    if (!known) {
      throw Error(fmt::format("unknown {} parameter '{}': expected L1 .. L{}", robot, name,
                              lengths.size()));
    }
  }
  return make_dh_model(planar_dh_table(robot, lengths));
}

// Default link lengths, m (functions: the registry may be built during static initialisation).
std::vector<double> planar2r_lengths() {
  return {0.5, 0.4};
}
std::vector<double> planar3r_lengths() {
  return {0.5, 0.4, 0.2};
}

std::vector<BuiltinRobot> make_registry() {
  std::vector<BuiltinRobot> robots;
  robots.push_back({"rrp",
                    "spherical RRP arm of the seed homework (base yaw, shoulder pitch, prismatic "
                    "boom)",
                    make_rrp_model().parameters(), &build_rrp});
  robots.push_back({"puma560",
                    "PUMA 560, standard DH of Corke & Armstrong-Helouvry 1994 (6R)",
                    {},
                    [](const std::map<std::string, double>& o) {
                      (void)build_fixed_table("puma560", o, &puma560_dh_table);  // checks o
                      return make_puma560_model();
                    }});
  robots.push_back({"stanford_arm",
                    "Stanford (Scheinman) arm, standard DH, prismatic joint 3 (RRPRRR)",
                    {},
                    [](const std::map<std::string, double>& o) {
                      return build_fixed_table("stanford_arm", o, &stanford_arm_dh_table);
                    }});
  robots.push_back({"ur5",
                    "Universal Robots UR5 (CB3), UR's standard DH (6R)",
                    {},
                    [](const std::map<std::string, double>& o) {
                      return build_fixed_table("ur5", o, &ur5_dh_table);
                    }});
  robots.push_back({"ur5e",
                    "Universal Robots UR5e, UR's standard DH (6R)",
                    {},
                    [](const std::map<std::string, double>& o) {
                      return build_fixed_table("ur5e", o, &ur5e_dh_table);
                    }});
  robots.push_back({"scara", "SCARA (RRPR): two horizontal links, vertical quill, tool roll",
                    scara_dh_table().parameters, &build_scara});
  robots.push_back({"planar2r", "planar 2R arm in the xy plane (link lengths L1, L2)",
                    planar_dh_table("planar2r", planar2r_lengths()).parameters,
                    [](const std::map<std::string, double>& o) {
                      return build_planar("planar2r", planar2r_lengths(), o);
                    }});
  robots.push_back({"planar3r", "planar 3R arm in the xy plane (link lengths L1, L2, L3)",
                    planar_dh_table("planar3r", planar3r_lengths()).parameters,
                    [](const std::map<std::string, double>& o) {
                      return build_planar("planar3r", planar3r_lengths(), o);
                    }});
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
