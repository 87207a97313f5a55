#pragma once
// Invariants of every IkResult, shared by the fuzz targets that call an IK solver.
#include <Eigen/Geometry>

#include "armkin/ik/numeric.hpp"
#include "armkin/ik/result.hpp"
#include "armkin/ik/rrp.hpp"

namespace armkin::fuzz {

/// What holds for any IkResult: no NaN anywhere, q of the model's size and finite, a message
/// without "nan", statuses that agree with the solutions (ok() has a valid first solution,
/// outside_limits has no valid one, unreachable says how far, invalid_input has none).
void check_ik_result(const IkResult& result, int dof);

/// check_ik_result, plus for the RRP closed form: invalid_input exactly for a non-finite target,
/// every valid solution within the limits, and a solved target reproduced by FK.
void check_rrp_result(const RrpIk& ik, const IkResult& result, const Eigen::Vector3d& target);

/// check_ik_result, plus for NumericIk: the budgets were kept, a solved result is within the
/// tolerances and the limits, and unreachable is beyond the reach sphere.
void check_numeric_result(const NumericIk& ik, const IkResult& result, const IkTarget& target);

}  // namespace armkin::fuzz
