#include "armkin/jacobian.hpp"

#include <fmt/format.h>

#include "armkin/error.hpp"
#include "detail/kinematic_plan.hpp"

namespace armkin {

void frame_jacobian(const Model& model, const Data& data, int frame, JacobianFrame expressed_in,
                    Eigen::Ref<Jacobian> J) {
  data.check_model(model, "frame_jacobian");
  model.check_frame(frame, "frame_jacobian");
  if (J.cols() != model.dof()) {
    throw Error(
        fmt::format("frame_jacobian: expected a 6 x {} matrix, got 6 x {}", model.dof(), J.cols()));
  }
  J.setZero();
  const std::vector<detail::JointStep>& steps = model.plan().steps;
  const double* p_root_frame = data.T_root_frame[static_cast<size_t>(frame)].matrix().data() + 12;
  const double px = p_root_frame[0], py = p_root_frame[1], pz = p_root_frame[2];
  double* J0 = J.data();
  const Eigen::Index stride = J.outerStride();
  // Walk from the frame up to the root; only the joints on that path move the frame. The joint
  // of frame f > 0 is joint f - 1, and its child frame's origin lies on its axis.
  for (int f = frame; f > 0;) {
    const detail::JointStep& step = steps[static_cast<size_t>(f - 1)];
    const int child = f;
    f = step.parent_frame;
    if (step.kind == detail::StepKind::fixed) continue;
    const double* T = data.T_root_frame[static_cast<size_t>(child)].matrix().data();
    double wx, wy, wz;  // the axis in root axes
    if (step.axis_index >= 0) {
      const double* column = T + 4 * step.axis_index;
      wx = step.axis_sign * column[0];
      wy = step.axis_sign * column[1];
      wz = step.axis_sign * column[2];
    } else {
      const double ax = step.axis[0], ay = step.axis[1], az = step.axis[2];
      wx = T[0] * ax + T[4] * ay + T[8] * az;
      wy = T[1] * ax + T[5] * ay + T[9] * az;
      wz = T[2] * ax + T[6] * ay + T[10] * az;
    }
    const double g = step.gain;
    double* column = J0 + stride * step.q_index;
    if (step.kind == detail::StepKind::slide) {
      column[0] += g * wx;
      column[1] += g * wy;
      column[2] += g * wz;
      continue;
    }
    const double rx = px - T[12], ry = py - T[13], rz = pz - T[14];
    const double vx = wy * rz - wz * ry, vy = wz * rx - wx * rz, vz = wx * ry - wy * rx;
    column[0] += g * vx;
    column[1] += g * vy;
    column[2] += g * vz;
    column[3] += g * wx;
    column[4] += g * wy;
    column[5] += g * wz;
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
