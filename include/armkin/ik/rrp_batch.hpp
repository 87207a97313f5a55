#pragma once
// Batch kinematics of the RRP arm over structure-of-arrays inputs: no allocation per point.
#include <cstddef>
#include <span>

#include "armkin/ik/rrp.hpp"

namespace armkin {

/// Structure-of-arrays view of n points or configurations: three columns of equal length.
struct Columns3 {
  std::span<const double> a, b, c;
  std::size_t size() const { return a.size(); }
};
struct MutableColumns3 {
  std::span<double> a, b, c;
  std::size_t size() const { return a.size(); }
};

/// Tool positions (x, y, z in m, root frame) of n configurations (theta1 rad, theta2 rad, d m).
/// Throws Error when the columns differ in length.
void rrp_fk_batch(const RrpParameters& parameters, Columns3 q, MutableColumns3 p_root_tool);

/// Preferred IK solution of each of n targets (x, y, z in m) into q (theta1, theta2, d) and its
/// status; the same answer as RrpIk::solve(target).solutions.front(), and 0 where there is no
/// solution (status unreachable or invalid_input). Throws Error when the spans differ in length.
void rrp_ik_batch(const RrpIk& ik, Columns3 p_root_tool, MutableColumns3 q,
                  std::span<IkStatus> status);

}  // namespace armkin
