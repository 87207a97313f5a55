#pragma once
// The seed's spherical RRP arm: revolute base about z, revolute shoulder at height L1, prismatic boom.
#include <Eigen/Core>
#include <numbers>

#include "armkin/model.hpp"

namespace armkin {

/// Geometry and joint limits of the RRP arm, SI units (m, rad).
/// Frames: base (on the ground, z up), turret (turns with theta1), shoulder (at height L1, tilts
/// with theta2 about its x axis), tool (the boom tip, L2 + d from the shoulder along the shoulder's
/// y axis). At q = 0 the boom points along +y of the base.
struct RrpParameters {
  double L1 = 0.310;                           ///< shoulder height above the base, m
  double L2 = 0.300;                           ///< shoulder to tool at d = 0, m
  double theta1_lower = -std::numbers::pi;     ///< base joint limits, rad
  double theta1_upper = std::numbers::pi;
  double theta2_lower = -std::numbers::pi / 2;  ///< shoulder joint limits, rad
  double theta2_upper = std::numbers::pi / 2;
  double d_lower = 0.0;                        ///< boom extension limits, m
  double d_upper = 0.300;

  /// Throws Error unless every value is finite, |L1| + |L2 + d| stays finite, L2 + d_upper > 0
  /// and each lower <= upper.
  void validate() const;
  /// Sets a parameter by its name (L1, L2, theta1_min, theta1_max, theta2_min, theta2_max, d_min,
  /// d_max) to an SI value; throws Error for an unknown name.
  void set(std::string_view name, double value);
};

/// The RRP arm as a general Model (joints theta1, theta2, d), with its parameters listed.
Model make_rrp_model(const RrpParameters& parameters = {});

/// Closed-form tool position in the base frame (m) for q = (theta1 rad, theta2 rad, d m).
Eigen::Vector3d rrp_tool_position(const RrpParameters& parameters, const Eigen::Vector3d& q);

}  // namespace armkin
