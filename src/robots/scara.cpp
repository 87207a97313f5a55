#include "armkin/robots/scara.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "armkin/error.hpp"

namespace armkin {

namespace {

struct Field {
  std::string_view name;
  double ScaraParameters::*member;
  std::string_view unit;
};

constexpr Field kFields[] = {
    {"h", &ScaraParameters::h, "m"},
    {"a1", &ScaraParameters::a1, "m"},
    {"a2", &ScaraParameters::a2, "m"},
    {"q1_limit", &ScaraParameters::q1_limit, "rad"},
    {"q2_limit", &ScaraParameters::q2_limit, "rad"},
    {"d_min", &ScaraParameters::d_min, "m"},
    {"d_max", &ScaraParameters::d_max, "m"},
    {"q4_limit", &ScaraParameters::q4_limit, "rad"},
};

}  // namespace

void ScaraParameters::set(std::string_view name, double value) {
  for (const Field& field : kFields) {
    if (field.name == name) {
      this->*field.member = value;
      return;
    }
  }
  throw Error(
      fmt::format("unknown scara parameter '{}': expected one of h, a1, a2, q1_limit, "
                  "q2_limit, d_min, d_max, q4_limit",
                  name));
}

void ScaraParameters::validate() const {
  for (const Field& field : kFields) {
    const double value = this->*field.member;
    if (!std::isfinite(value)) {
      throw Error(
          fmt::format("scara parameter {}: expected a finite number, got {}", field.name, value));
    }
    if (field.name != "d_min" && field.name != "d_max" && value < 0.0) {
      throw Error(
          fmt::format("scara parameter {}: expected a value >= 0, got {}", field.name, value));
    }
  }
  if (d_min > d_max) {
    throw Error(fmt::format("scara parameters: stroke [{}, {}] m must satisfy d_min <= d_max",
                            d_min, d_max));
  }
}

DhTable scara_dh_table(const ScaraParameters& p) {
  p.validate();
  DhTable t;
  t.name = "scara";
  t.convention = DhConvention::standard;
  DhRow q1{"", JointType::revolute, p.a1, 0.0, p.h, 0.0, -p.q1_limit, p.q1_limit};
  DhRow q2{"", JointType::revolute, p.a2, std::numbers::pi, 0.0, 0.0, -p.q2_limit, p.q2_limit};
  DhRow q3{"", JointType::prismatic, 0.0, 0.0, 0.0, 0.0, p.d_min, p.d_max};
  DhRow q4{"", JointType::revolute, 0.0, 0.0, 0.0, 0.0, -p.q4_limit, p.q4_limit};
  t.rows = {q1, q2, q3, q4};
  for (const Field& field : kFields) {
    t.parameters.push_back({std::string(field.name), p.*field.member, std::string(field.unit)});
  }
  return t;
}

}  // namespace armkin
