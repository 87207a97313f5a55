#pragma once
// Display units of the armkin command: mm or m for lengths, deg or rad for angles. The library
// works in SI (m, rad); values are converted here, at the command-line boundary only.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "armkin/model.hpp"

namespace armkin::cli {

enum class LengthUnit { mm, m };
enum class AngleUnit { deg, rad };

/// The units the user reads and writes; conversions to and from SI.
struct Units {
  LengthUnit length = LengthUnit::mm;
  AngleUnit angle = AngleUnit::deg;

  /// "mm" or "m".
  std::string_view length_name() const;
  /// "deg" or "rad".
  std::string_view angle_name() const;

  /// A length in display units to metres.
  double length_to_si(double value) const;
  /// A length in metres to display units.
  double length_from_si(double metres) const;
  /// An angle in display units to radians.
  double angle_to_si(double value) const;
  /// An angle in radians to display units.
  double angle_from_si(double radians) const;

  /// A joint value in display units (angle for revolute and continuous, length for prismatic) to
  /// SI.
  double joint_to_si(const Joint& joint, double value) const;
  /// A joint value in SI to display units.
  double joint_from_si(const Joint& joint, double si) const;
  /// The display unit of a joint's value.
  std::string_view joint_unit(const Joint& joint) const;

  /// A parameter value in display units to SI, by Parameter::unit ("m", "rad" or "").
  double parameter_to_si(const Parameter& parameter, double value) const;
  /// A parameter's SI value in display units.
  double parameter_from_si(const Parameter& parameter, double si) const;
  /// The display unit of a parameter ("" when it has none).
  std::string_view parameter_unit(const Parameter& parameter) const;

  /// Decimals for text output of a length, given the decimals wanted in mm (m gets 3 more).
  int length_decimals(int mm_decimals) const;
  /// Decimals for text output of an angle, given the decimals wanted in deg (rad gets 2 more).
  int angle_decimals(int deg_decimals) const;
  /// Decimals of a joint value, given those wanted in mm and deg.
  int joint_decimals(const Joint& joint, int mm_deg_decimals) const;

  /// {"length": "mm", "angle": "deg"}.
  nlohmann::ordered_json to_json() const;
};

/// Where add_unit_options stores the raw choices; resolve() turns them into Units.
struct UnitOptions {
  std::string length = "mm";
  std::string angle = "deg";
  Units resolve() const;
};

/// Adds --length mm|m and --angle deg|rad to a subcommand.
void add_unit_options(CLI::App& app, UnitOptions& options);

}  // namespace armkin::cli
