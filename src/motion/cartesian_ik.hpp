#pragma once
// The IK that Cartesian paths call: the IK front door (IkSolver) with no random restarts, so
// that a sample stays on the branch of its seed.
#include <Eigen/Core>

#include "armkin/ik/numeric.hpp"
#include "armkin/ik/result.hpp"
#include "armkin/ik/solver.hpp"
#include "armkin/model.hpp"

namespace armkin::detail {

/// IK of single targets for the chain root -> tool, seeded, on the caller's thread.
class CartesianIk {
 public:
  /// No random restarts: a restart could land on another branch.
  CartesianIk(const Model& model, int tool_frame)
      : ik_(model, tool_frame, [] {
          IkSolverOptions o;
          o.numeric.max_restarts = 0;
          o.numeric.max_iterations = 200;
          o.numeric.max_attempt_iterations = 200;
          return o;
        }()) {}

  /// The solution of `target` on the seed's branch (rad, m) first: a closed form follows the
  /// seed's branch, the numerical solver starts from it. Valid until the next call.
  const IkResult& solve(const IkTarget& target, const Eigen::VectorXd& seed) {
    return ik_.solve_tracking(target, seed);
  }

 private:
  IkSolver ik_;
};

}  // namespace armkin::detail
