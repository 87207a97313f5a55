#pragma once
// The drawn skeleton of a robot at one pose: the straight pieces (links) between frames and the
// joint marks, in the root frame. `armkin render` and the viewer page (through POST /api/fk)
// both draw exactly this, so that every model looks the same in both.
#include <Eigen/Core>
#include <vector>

#include "armkin/data.hpp"
#include "armkin/model.hpp"

namespace armkin::cli {

/// One straight piece of the robot, m, root frame.
struct SkeletonSegment {
  int joint = -1;         ///< index into Model::joints() of the joint this piece leads to
  int parent_frame = -1;  ///< the frame it starts from (the joint's parent)
  int child_frame = -1;   ///< the frame it leads to (the joint's child)
  bool rod = false;       ///< the moving part of a prismatic joint (anchor -> child), else a link
  Eigen::Vector3d from = Eigen::Vector3d::Zero();
  Eigen::Vector3d to = Eigen::Vector3d::Zero();
};

/// Where a moving joint sits (its anchor, fixed on the parent link) and its axis, root frame.
struct SkeletonJoint {
  int joint = -1;                                    ///< index into Model::joints()
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();   ///< unit vector
};

/// The skeleton of a model at the pose held in `data` (after forward_kinematics).
struct Skeleton {
  /// For every joint whose origin is offset from its parent frame, whatever its type (fixed
  /// included): a link from the parent frame's origin to the joint's anchor; for every prismatic
  /// joint also a rod from the anchor to the child frame's origin (of length 0 at q = 0). The
  /// list depends on the model only, not on q, so a drawing can be built once and moved.
  std::vector<SkeletonSegment> segments;
  /// Every moving joint, in joint order.
  std::vector<SkeletonJoint> joints;
};

/// Joint origins closer than this to their parent frame's origin get no link, m.
inline constexpr double kSkeletonMinLinkLength = 1e-9;

/// The skeleton of `model` at the pose of `data` (filled by forward_kinematics).
Skeleton skeleton_at(const Model& model, const Data& data);

}  // namespace armkin::cli
