#include "armkin/jacobian.hpp"

#include <fmt/format.h>

#include "armkin/error.hpp"

namespace armkin {

void frame_jacobian(const Model& model, const Data& data, int frame, JacobianFrame expressed_in,
                    Eigen::Ref<Jacobian> J) {
  if (frame < 0 || frame >= static_cast<int>(model.frames().size())) {
    throw Error(fmt::format("frame_jacobian: frame index {} outside [0, {})", frame,
                            model.frames().size()));
  }
  if (J.cols() != model.dof()) {
    throw Error(fmt::format("frame_jacobian: expected a 6 x {} matrix, got 6 x {}", model.dof(),
                            J.cols()));
  }
  J.setZero();
  const auto& joints = model.joints();
  const Eigen::Vector3d p_root_frame = data.T_root_frame[static_cast<size_t>(frame)].translation();
  // Walk from the frame up to the root; only the joints on that path move the frame.
  for (int f = frame; model.frames()[static_cast<size_t>(f)].parent_joint >= 0;
       f = model.frames()[static_cast<size_t>(f)].parent_frame) {
    const Joint& joint = joints[static_cast<size_t>(model.frames()[static_cast<size_t>(f)].parent_joint)];
    if (!joint.moves()) continue;
    int column = joint.q_index;
    double gain = 1.0;
    if (joint.mimic) {
      column = joints[static_cast<size_t>(joint.mimic->source_joint)].q_index;
      gain = joint.mimic->multiplier;
    }
    // The child frame's origin lies on the joint axis, and the axis is fixed in both frames.
    const Eigen::Isometry3d& T_root_child = data.T_root_frame[static_cast<size_t>(f)];
    const Eigen::Vector3d axis_root = T_root_child.linear() * joint.axis;
    if (joint.type == JointType::prismatic) {
      J.col(column).head<3>() += gain * axis_root;
    } else {
      J.col(column).head<3>() += gain * axis_root.cross(p_root_frame - T_root_child.translation());
      J.col(column).tail<3>() += gain * axis_root;
    }
  }
  if (expressed_in == JacobianFrame::local) {
    const Eigen::Matrix3d R_frame_root =
        data.T_root_frame[static_cast<size_t>(frame)].linear().transpose();
    for (int c = 0; c < J.cols(); ++c) {
      J.col(c).head<3>() = R_frame_root * J.col(c).head<3>();
      J.col(c).tail<3>() = R_frame_root * J.col(c).tail<3>();
    }
  }
}

Jacobian frame_jacobian(const Model& model, const Data& data, int frame,
                        JacobianFrame expressed_in) {
  Jacobian J(6, model.dof());
  frame_jacobian(model, data, frame, expressed_in, J);
  return J;
}

}  // namespace armkin
