#pragma once
// Closed-form inverse kinematics of the RRP arm: every branch, every singular case named.
#include <Eigen/Core>
#include <optional>

#include "armkin/ik/result.hpp"
#include "armkin/robots/rrp.hpp"

namespace armkin {

/// Closed-form position IK of the RRP arm. Branches, principal first:
///   1. theta1 = atan2(-x, y), theta2 = atan2(z - L1, hypot(x, y)), d = r - L2 (the seed's answer);
///   2. theta1 + pi, theta2 mirrored to pi - theta2, same d;
///   3, 4. the same with the boom reversed (L2 + d = -r), only when d_min < -L2 allows it.
/// Each angle is given in every representation within its limits (wrapped to (-pi, pi] otherwise).
/// Singular cases: the target on the base axis (theta1 free: taken from the seed, else 0) and at
/// the shoulder with the boom fully retracted (L2 + d = 0: theta1 and theta2 free).
class RrpIk {
 public:
  /// Distance (m) within which a target counts as on the base axis or on a workspace boundary.
  static constexpr double kTolerance = 1e-12;

  explicit RrpIk(const RrpParameters& parameters);

  /// Solves for the tool position p_base_tool (m). With a seed (rad, rad, m), free joints take
  /// their seed value and valid solutions are ordered by distance to the seed. Never throws.
  IkResult solve(const Eigen::Vector3d& p_base_tool,
                 const std::optional<Eigen::Vector3d>& seed = std::nullopt) const;

  const RrpParameters& parameters() const { return p_; }

 private:
  RrpParameters p_;
};

}  // namespace armkin
