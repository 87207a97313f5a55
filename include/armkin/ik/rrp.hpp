#pragma once
// Closed-form inverse kinematics of the RRP arm: every branch, every singular case named.
#include <Eigen/Geometry>
#include <optional>

#include "armkin/ik/result.hpp"
#include "armkin/model.hpp"
#include "armkin/robots/rrp.hpp"

namespace armkin {

struct Data;

/// Where an RRP arm sits inside a general model: the canonical arm of RrpParameters (base axis
/// z through the origin of `T_root_base`, boom along +y at zero) and the map from its shoulder
/// angle to the model's: q_theta2 = theta2_sign * (theta2 - theta2_offset). theta1 and d map 1:1.
struct RrpStructure {
  RrpParameters parameters;  ///< geometry and limits in canonical form
  Eigen::Isometry3d T_root_base = Eigen::Isometry3d::Identity();
  double theta2_offset = 0.0;  ///< rad: elevation of the boom at q = 0
  double theta2_sign = 1.0;    ///< +1 or -1: the model's shoulder axis against canonical +x
};

/// Detects a spherical RRP arm in the chain from the root to `tip_frame`, whatever its names:
/// exactly three moving joints, revolute, revolute, prismatic; the shoulder axis perpendicular to
/// and meeting the base axis; the boom perpendicular to the shoulder axis, through the meeting
/// point, with the tip on it. Returns nothing for any other chain.
std::optional<RrpStructure> detect_rrp(const Model& model, int tip_frame);

/// Closed-form position IK of the RRP arm. Branches, principal first:
///   1. theta1 = atan2(-x, y), theta2 = atan2(z - L1, hypot(x, y)), d = r - L2 (the seed's answer);
///   2. theta1 + pi, theta2 mirrored to pi - theta2, same d;
///   3, 4. the same with the boom reversed (L2 + d = -r), only when d_min < -L2 allows it.
/// Each angle is given in every representation within its limits (at most 4, lowest first; when
/// more fit, 4 from the wrapped angle up; none beyond +-1e6 rad), wrapped to (-pi, pi] otherwise.
/// Singular cases: the target on the base axis (theta1 free: taken from the seed, else 0) and at
/// the shoulder with the boom fully retracted (L2 + d = 0: theta1 and theta2 free).
class RrpIk {
 public:
  /// Distance (m) within which a target counts as on the base axis or on a workspace boundary.
  static constexpr double kTolerance = 1e-12;

  explicit RrpIk(const RrpParameters& parameters);
  explicit RrpIk(const RrpStructure& structure);

  /// Solves for the tool position p_root_tool (m, in the model's root frame). With a seed (model
  /// q: rad, rad, m), free joints take their seed value and valid solutions are ordered by
  /// distance to the seed. Never throws.
  IkResult solve(const Eigen::Vector3d& p_root_tool,
                 const std::optional<Eigen::Vector3d>& seed = std::nullopt) const;
  /// The same solve into `result`, reusing its storage (the solutions vector, each solution's q,
  /// the message's capacity); every field of `result` is overwritten. Once `result` has held as
  /// many solutions as this solve returns (a warm-up solve of this arm), a solved target makes no
  /// heap allocation; the other statuses may allocate for their messages.
  void solve(const Eigen::Vector3d& p_root_tool, IkResult& result,
             const std::optional<Eigen::Vector3d>& seed = std::nullopt) const;

  /// Canonical parameters (equal to the model's for the built-in rrp model).
  const RrpParameters& parameters() const { return p_; }
  const RrpStructure& structure() const { return structure_; }
  /// True when the model is the canonical arm itself (no mount transform, no shoulder offset).
  bool canonical() const { return canonical_; }

 private:
  void solve_canonical(const Eigen::Vector3d& target, const std::optional<Eigen::Vector3d>& seed,
                       IkResult& result) const;

  RrpStructure structure_;
  RrpParameters p_;  ///< canonical, with theta2 limits mapped
  bool canonical_ = true;
};

/// Pose IK of the RRP arm found in `model` (root -> tool_frame): the position T_root_tool in closed
/// form, then each solution's orientation error (FK of `model` into `data`) decides its validity
/// too: valid ones stay first; when none matches within `orientation_tolerance` (rad) the status is
/// unreachable and the message names the closest orientation. `seed` as in RrpIk::solve.
IkResult rrp_pose_ik(const RrpIk& ik, const Model& model, Data& data, int tool_frame,
                     const Eigen::Isometry3d& T_root_tool,
                     const std::optional<Eigen::Vector3d>& seed, double orientation_tolerance);

}  // namespace armkin
