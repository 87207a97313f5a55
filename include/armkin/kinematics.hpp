#pragma once
// Forward kinematics: the pose of every frame for a configuration, and transforms between frames.
#include <Eigen/Geometry>
#include <string>
#include <string_view>
#include <vector>

#include "armkin/data.hpp"
#include "armkin/model.hpp"

namespace armkin {

/// Throws Error unless q has model.dof() finite entries; `where` prefixes the message.
void check_configuration(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                         std::string_view where = "configuration");

/// Fills data.T_root_frame and data.joint_values for q (rad, m). Throws Error on a wrong size or a
/// non-finite value. Does not allocate.
void forward_kinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q);

/// Pose of frame `to` expressed in frame `from` (T_from_to), after forward_kinematics.
Eigen::Isometry3d relative_pose(const Data& data, int from, int to);

/// One configuration value outside its joint's limits.
struct LimitViolation {
  int dof = -1;        ///< index into q
  double value = 0.0;  ///< rad or m
  double lower = 0.0;
  double upper = 0.0;
};

/// The entries of q outside their limits by more than `tolerance` (rad or m).
std::vector<LimitViolation> limit_violations(const Model& model,
                                             const Eigen::Ref<const Eigen::VectorXd>& q,
                                             double tolerance = 1e-12);

/// True when every entry of q is within its limits, up to `tolerance`.
bool within_limits(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                   double tolerance = 1e-12);

}  // namespace armkin
