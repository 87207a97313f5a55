#pragma once
// The IK that Cartesian paths call: one function, so that the solver behind it can change
// (today BatchIk's picker; the IK front door IkSolver when it lands).
#include <Eigen/Core>

#include "armkin/batch.hpp"
#include "armkin/ik/numeric.hpp"
#include "armkin/ik/result.hpp"
#include "armkin/model.hpp"

namespace armkin::detail {

/// IK of single targets for the chain root -> tool, seeded, on the caller's thread.
class CartesianIk {
 public:
  /// No random restarts: a restart could land on another branch.
  CartesianIk(const Model& model, int tool_frame)
      : ik_(model, tool_frame, [] {
          NumericIkOptions o;
          o.max_restarts = 0;
          o.max_iterations = 200;
          o.max_attempt_iterations = 200;
          return o;
        }()) {}

  /// The solution of `target` nearest the seed's branch (rad, m), as the IK front door gives it.
  IkResult solve(const IkTarget& target, const Eigen::VectorXd& seed) {
    return ik_.solve_one(target, &seed);
  }

 private:
  BatchIk ik_;
};

}  // namespace armkin::detail
