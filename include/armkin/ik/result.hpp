#pragma once
// What every inverse-kinematics solver returns: a status and every solution it found.
#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

namespace armkin {

enum class IkStatus {
  solved,          ///< at least one solution within the joint limits
  singular,        ///< solved, but some joint is free at this target (see the message)
  unreachable,     ///< the target lies outside the workspace (see distance_outside)
  outside_limits,  ///< the target is reachable only with joints outside their limits
  not_converged,   ///< a numerical solver ran out of budget
  invalid_input,   ///< the target is not finite
};

/// "solved", "singular", "unreachable", "outside_limits", "not_converged" or "invalid_input".
std::string_view to_string(IkStatus status);

/// One joint configuration that reaches (or best approaches) the target.
struct IkSolution {
  Eigen::VectorXd q;               ///< rad or m, in Model q order
  bool valid = false;              ///< every joint within its limits
  double position_error = 0.0;     ///< |p_fk(q) - p_target|, m
  double orientation_error = 0.0;  ///< rad; 0 for position-only targets
  int limit_joint = -1;            ///< q index of the joint farthest outside its limits; -1: none
  double limit_excess = 0.0;       ///< how far that joint lies outside its limits, rad or m
  bool singular = false;           ///< a free joint took the seed's value (closed forms)
};

struct [[nodiscard]] IkResult {
  IkStatus status = IkStatus::invalid_input;
  /// Valid solutions first; the first one is the preferred solution.
  std::vector<IkSolution> solutions;
  std::string message;            ///< a sentence for the user; empty when plainly solved
  double distance_outside = 0.0;  ///< m beyond the workspace boundary when unreachable
  int iterations = 0;             ///< numerical solvers only
  int restarts = 0;               ///< numerical solvers only

  /// True for solved and singular: solutions.front() is valid.
  bool ok() const { return status == IkStatus::solved || status == IkStatus::singular; }
};

}  // namespace armkin
