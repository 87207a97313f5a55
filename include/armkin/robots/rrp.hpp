#pragma once
// The seed's spherical RRP arm: revolute base about z, revolute shoulder at height L1, prismatic
// boom.
#include <Eigen/Core>
#include <numbers>

#include "armkin/model.hpp"

namespace armkin {

/// Geometry and joint limits of the RRP arm, SI units (m, rad).
/// Frames: base (on the ground, z up), turret (turns with theta1), shoulder (at height L1, tilts
/// with theta2 about its x axis), tool (the boom tip, L2 + d from the shoulder along the shoulder's
/// y axis). At q = 0 the boom points along +y of the base.
struct RrpParameters {
  double L1 = 0.310;                        ///< shoulder height above the base, m
  double L2 = 0.300;                        ///< shoulder to tool at d = 0, m
  double theta1_lower = -std::numbers::pi;  ///< base joint limits, rad
  double theta1_upper = std::numbers::pi;
  double theta2_lower = -std::numbers::pi / 2;  ///< shoulder joint limits, rad
  double theta2_upper = std::numbers::pi / 2;
  double d_lower = 0.0;  ///< boom extension limits, m
  double d_upper = 0.300;
  // Masses for the dynamics (kg), each link a solid cylinder of radius 25 mm (docs/dynamics.md):
  // the column from the base to the shoulder, the outer boom tube (shoulder, length L2) and the
  // sliding inner boom (length L2, its end at the tool).
  double m_column = 4.0;  ///< turns with theta1, axis z from 0 to L1
  double m_tube = 2.0;    ///< tilts with theta2, along the boom from the shoulder to L2
  double m_boom = 1.0;    ///< slides with d, along the boom, ending at the tool

  /// Throws Error unless every value is finite, |L1| + |L2 + d| stays finite, L2 + d_upper > 0,
  /// each lower <= upper and every mass >= 0.
  void validate() const;
  /// Sets a parameter by its name (L1, L2, theta1_min, theta1_max, theta2_min, theta2_max, d_min,
  /// d_max, m_column, m_tube, m_boom) to an SI value; throws Error for an unknown name.
  void set(std::string_view name, double value);
};

/// The RRP arm as a general Model (joints theta1, theta2, d), with its parameters listed.
Model make_rrp_model(const RrpParameters& parameters = {});

/// Closed-form tool position in the base frame (m) for q = (theta1 rad, theta2 rad, d m).
Eigen::Vector3d rrp_tool_position(const RrpParameters& parameters, const Eigen::Vector3d& q);

}  // namespace armkin
