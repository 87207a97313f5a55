#include "units.hpp"

#include <numbers>

#include "armkin/error.hpp"

namespace armkin::cli {

namespace {
constexpr double kDegPerRad = 180.0 / std::numbers::pi;
}  // namespace

std::string_view Units::length_name() const {
  return length == LengthUnit::mm ? "mm" : "m";
}

std::string_view Units::angle_name() const {
  return angle == AngleUnit::deg ? "deg" : "rad";
}

double Units::length_to_si(double value) const {
  return length == LengthUnit::mm ? value * 1e-3 : value;
}

double Units::length_from_si(double metres) const {
  return length == LengthUnit::mm ? metres * 1e3 : metres;
}

double Units::angle_to_si(double value) const {
  return angle == AngleUnit::deg ? value / kDegPerRad : value;
}

double Units::angle_from_si(double radians) const {
  return angle == AngleUnit::deg ? radians * kDegPerRad : radians;
}

double Units::joint_to_si(const Joint& joint, double value) const {
  return joint.type == JointType::prismatic ? length_to_si(value) : angle_to_si(value);
}

double Units::joint_from_si(const Joint& joint, double si) const {
  return joint.type == JointType::prismatic ? length_from_si(si) : angle_from_si(si);
}

std::string_view Units::joint_unit(const Joint& joint) const {
  return joint.type == JointType::prismatic ? length_name() : angle_name();
}

double Units::parameter_to_si(const Parameter& parameter, double value) const {
  if (parameter.unit == "m") return length_to_si(value);
  if (parameter.unit == "rad") return angle_to_si(value);
  return value;
}

double Units::parameter_from_si(const Parameter& parameter, double si) const {
  if (parameter.unit == "m") return length_from_si(si);
  if (parameter.unit == "rad") return angle_from_si(si);
  return si;
}

std::string_view Units::parameter_unit(const Parameter& parameter) const {
  if (parameter.unit == "m") return length_name();
  if (parameter.unit == "rad") return angle_name();
  return parameter.unit;
}

int Units::length_decimals(int mm_decimals) const {
  return length == LengthUnit::mm ? mm_decimals : mm_decimals + 3;
}

int Units::angle_decimals(int deg_decimals) const {
  return angle == AngleUnit::deg ? deg_decimals : deg_decimals + 2;
}

int Units::joint_decimals(const Joint& joint, int mm_deg_decimals) const {
  return joint.type == JointType::prismatic ? length_decimals(mm_deg_decimals)
                                            : angle_decimals(mm_deg_decimals);
}

nlohmann::ordered_json Units::to_json() const {
  return {{"length", std::string(length_name())}, {"angle", std::string(angle_name())}};
}

Units UnitOptions::resolve() const {
  Units units;
  if (length == "mm") {
    units.length = LengthUnit::mm;
  } else if (length == "m") {
    units.length = LengthUnit::m;
  } else {
    throw Error("--length: expected mm or m, got '" + length + "'");
  }
  if (angle == "deg") {
    units.angle = AngleUnit::deg;
  } else if (angle == "rad") {
    units.angle = AngleUnit::rad;
  } else {
    throw Error("--angle: expected deg or rad, got '" + angle + "'");
  }
  return units;
}

void add_unit_options(CLI::App& app, UnitOptions& options) {
  app.add_option("--length", options.length,
                 "length unit of every input and output: mm (default) or m")
      ->check(CLI::IsMember({"mm", "m"}).description(""))
      ->type_name("mm|m")
      ->group("Units");
  app.add_option("--angle", options.angle,
                 "angle unit of every input and output: deg (default) or rad")
      ->check(CLI::IsMember({"deg", "rad"}).description(""))
      ->type_name("deg|rad")
      ->group("Units");
}

}  // namespace armkin::cli
