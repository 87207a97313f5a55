#pragma once
// One IK solution for the user, the same in `armkin ik` and the viewer's /api/ik: its joint
// values, errors, and its status (valid; singular; or which joint lies outside its limits, by how
// much), in display units.
#include <string>

#include "armkin/ik/result.hpp"
#include "output.hpp"

namespace armkin::cli {

/// "valid", "valid, singular (a free joint took the seed's value)" or
/// "outside limits: elbow_joint by 12.3400 deg".
std::string ik_solution_status(const Model& model, const IkSolution& s, const Units& units);

/// {joints, q, valid, singular, position_error, orientation_error[, outside_limits: {joint, by}]}.
Json ik_solution_json(const Model& model, const IkSolution& s, const Units& units);

}  // namespace armkin::cli
