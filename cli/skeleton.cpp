#include "skeleton.hpp"

namespace armkin::cli {

Skeleton skeleton_at(const Model& model, const Data& data) {
  Skeleton out;
  for (size_t j = 0; j < model.joints().size(); ++j) {
    const Joint& joint = model.joints()[j];
    const Eigen::Isometry3d& T_root_parent =
        data.T_root_frame[static_cast<size_t>(joint.parent_frame)];
    const Eigen::Isometry3d T_root_joint = T_root_parent * joint.origin;
    const Eigen::Vector3d anchor = T_root_joint.translation();
    const int index = static_cast<int>(j);
    if (joint.origin.translation().norm() > kSkeletonMinLinkLength) {
      out.segments.push_back({index, joint.parent_frame, joint.child_frame, false,
                              T_root_parent.translation(), anchor});
    }
    if (joint.type == JointType::prismatic) {
      out.segments.push_back(
          {index, joint.parent_frame, joint.child_frame, true, anchor,
           data.T_root_frame[static_cast<size_t>(joint.child_frame)].translation()});
    }
    if (joint.moves()) out.joints.push_back({index, anchor, T_root_joint.linear() * joint.axis});
  }
  return out;
}

}  // namespace armkin::cli
