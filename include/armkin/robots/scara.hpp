#pragma once
// A SCARA arm (RRPR) from a standard DH table: two horizontal links, a vertical quill, a roll.
#include <numbers>
#include <string_view>

#include "armkin/io/dh.hpp"
#include "armkin/model.hpp"

namespace armkin {

/// SCARA geometry and limits, SI (m, rad). Defaults follow the Robo Club DTU SimpleSCARA of
/// data/robots/scara_dtu.urdf (0.94 m column, two 0.5 m links, 0.716 m stroke).
/// FK: x = a1 cos q1 + a2 cos(q1 + q2), y = a1 sin q1 + a2 sin(q1 + q2), z = h - q3; the tool
/// z axis points down and the tool turns by q1 + q2 - q4 about the base z axis.
struct ScaraParameters {
  double h = 0.94;                         ///< height of the first link above the base, m
  double a1 = 0.5;                         ///< first link length, m
  double a2 = 0.5;                         ///< second link length, m
  double q1_limit = std::numbers::pi;      ///< |q1| limit, rad
  double q2_limit = std::numbers::pi / 2;  ///< |q2| limit, rad
  double d_min = 0.0;                      ///< quill stroke limits (q3, downwards), m
  double d_max = 0.716;
  double q4_limit = std::numbers::pi;  ///< |q4| limit, rad

  /// Sets a parameter by name (h, a1, a2, q1_limit, q2_limit, d_min, d_max, q4_limit), SI;
  /// throws Error for an unknown name.
  void set(std::string_view name, double value);
  /// Throws Error unless every value is finite, the lengths and limits >= 0 and d_min <= d_max.
  void validate() const;
};

/// The SCARA's standard DH table (joint1, joint2, joint3 prismatic, joint4), with its parameters
/// listed.
DhTable scara_dh_table(const ScaraParameters& parameters = {});

}  // namespace armkin
