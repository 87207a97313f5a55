#pragma once
// Planar arms of revolute joints about parallel z axes (2R, 3R, ... nR) from a standard DH table.
#include <numbers>
#include <string>
#include <vector>

#include "armkin/io/dh.hpp"

namespace armkin {

/// A planar nR arm with link lengths `lengths` (m, each > 0) and joint limits +-`limit` rad.
/// Joints joint1..jointn (q1..qn) turn about z; the tool lies at the end of the last link, in the z
/// = 0 plane: x = sum L_i cos(q1 + ... + q_i), y = sum L_i sin(q1 + ... + q_i). Parameters L1..Ln.
DhTable planar_dh_table(const std::string& name, const std::vector<double>& lengths,
                        double limit = std::numbers::pi);

}  // namespace armkin
