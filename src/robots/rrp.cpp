#include "armkin/robots/rrp.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "armkin/error.hpp"

namespace armkin {

namespace {

struct Field {
  std::string_view name;
  double RrpParameters::*member;
  std::string_view unit;
};

constexpr Field kFields[] = {
    {"L1", &RrpParameters::L1, "m"},
    {"L2", &RrpParameters::L2, "m"},
    {"theta1_min", &RrpParameters::theta1_lower, "rad"},
    {"theta1_max", &RrpParameters::theta1_upper, "rad"},
    {"theta2_min", &RrpParameters::theta2_lower, "rad"},
    {"theta2_max", &RrpParameters::theta2_upper, "rad"},
    {"d_min", &RrpParameters::d_lower, "m"},
    {"d_max", &RrpParameters::d_upper, "m"},
    {"m_column", &RrpParameters::m_column, "kg"},
    {"m_tube", &RrpParameters::m_tube, "kg"},
    {"m_boom", &RrpParameters::m_boom, "kg"},
};

constexpr double kLinkRadius = 0.025;  // m, of the cylinders that model the links

// A solid cylinder of `mass` kg and length `length` m along axis `axis` of its frame, centred at
// `centre`.
Inertia cylinder(double mass, double length, int axis, const Eigen::Vector3d& centre) {
  Inertia inertia;
  inertia.mass = mass;
  inertia.com = centre;
  const double across = mass * (3 * kLinkRadius * kLinkRadius + length * length) / 12.0;
  inertia.I_com = Eigen::Vector3d::Constant(across).asDiagonal();
  inertia.I_com(axis, axis) = mass * kLinkRadius * kLinkRadius / 2.0;
  return inertia;
}

void check_range(std::string_view joint, double lower, double upper) {
  if (!(lower <= upper)) {
    throw Error(fmt::format("rrp parameters: {} limits [{}, {}] must satisfy min <= max", joint,
                            lower, upper));
  }
}

}  // namespace

void RrpParameters::validate() const {
  for (const Field& field : kFields) {
    if (!std::isfinite(this->*field.member)) {
      throw Error(fmt::format("rrp parameter {}: expected a finite number, got {}", field.name,
                              this->*field.member));
    }
  }
  check_range("theta1", theta1_lower, theta1_upper);
  check_range("theta2", theta2_lower, theta2_upper);
  check_range("d", d_lower, d_upper);
  for (const double mass : {m_column, m_tube, m_boom}) {
    if (mass < 0.0) {
      throw Error(fmt::format("rrp parameters: link mass {} kg: expected a mass >= 0", mass));
    }
  }
  // |L1| + the longest boom bounds every coordinate of the tool: it must not overflow.
  const double size = std::abs(L1) + std::max(std::abs(L2 + d_lower), std::abs(L2 + d_upper));
  if (!std::isfinite(size)) {
    throw Error(
        fmt::format("rrp parameters: the arm's size overflows (L1 = {} m, L2 + d_min = {} "
                    "m, L2 + d_max = {} m): expected lengths with a finite sum",
                    L1, L2 + d_lower, L2 + d_upper));
  }
  if (L2 + d_upper <= 0.0) {
    throw Error(
        fmt::format("rrp parameters: the boom never reaches out (L2 + d_max = {} m, "
                    "expected > 0)",
                    L2 + d_upper));
  }
}

void RrpParameters::set(std::string_view name, double value) {
  for (const Field& field : kFields) {
    if (field.name == name) {
      this->*field.member = value;
      return;
    }
  }
  throw Error(
      fmt::format("unknown rrp parameter '{}': expected one of L1, L2, theta1_min, "
                  "theta1_max, theta2_min, theta2_max, d_min, d_max, m_column, m_tube, m_boom",
                  name));
}

Model make_rrp_model(const RrpParameters& p) {
  p.validate();
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d shoulder_origin = identity;
  shoulder_origin.translation() = Eigen::Vector3d(0.0, 0.0, p.L1);
  Eigen::Isometry3d boom_origin = identity;
  boom_origin.translation() = Eigen::Vector3d(0.0, p.L2, 0.0);

  ModelBuilder builder("rrp", "base");
  builder
      .add_joint("theta1", JointType::revolute, "base", "turret", identity,
                 Eigen::Vector3d::UnitZ(), p.theta1_lower, p.theta1_upper)
      .add_joint("theta2", JointType::revolute, "turret", "shoulder", shoulder_origin,
                 Eigen::Vector3d::UnitX(), p.theta2_lower, p.theta2_upper)
      .add_joint("d", JointType::prismatic, "shoulder", "tool", boom_origin,
                 Eigen::Vector3d::UnitY(), p.d_lower, p.d_upper);
  // The column turns about z from the base to the shoulder; the tube lies along the shoulder's y
  // axis from 0 to L2; the inner boom ends at the tool, so it lies from -L2 to 0 in the tool frame.
  builder.add_inertia("turret", cylinder(p.m_column, p.L1, 2, {0, 0, p.L1 / 2}))
      .add_inertia("shoulder", cylinder(p.m_tube, p.L2, 1, {0, p.L2 / 2, 0}))
      .add_inertia("tool", cylinder(p.m_boom, p.L2, 1, {0, -p.L2 / 2, 0}));
  for (const Field& field : kFields) {
    builder.add_parameter(std::string(field.name), p.*field.member, std::string(field.unit));
  }
  return std::move(builder).build();
}

Eigen::Vector3d rrp_tool_position(const RrpParameters& p, const Eigen::Vector3d& q) {
  const double reach = p.L2 + q[2];
  const double horizontal = reach * std::cos(q[1]);
  // cos(t1 + 90deg) = -sin t1, sin(t1 + 90deg) = cos t1.
  return {-horizontal * std::sin(q[0]), horizontal * std::cos(q[0]), p.L1 + reach * std::sin(q[1])};
}

}  // namespace armkin
