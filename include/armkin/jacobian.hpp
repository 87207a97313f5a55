#pragma once
// Geometric Jacobians of a frame, in the root frame or in the frame's own axes.
#include <Eigen/Core>

#include "armkin/data.hpp"
#include "armkin/model.hpp"

namespace armkin {

/// Rows of every armkin Jacobian: [v; w], linear velocity (m/s) of the frame origin then angular
/// velocity (rad/s), as KDL orders them. Columns follow q.
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// Which axes the rows of a Jacobian are expressed in.
enum class JacobianFrame {
  root,   ///< the model's root (base) frame
  local,  ///< the frame's own axes (the "tool frame" Jacobian); same origin velocity
};

/// Geometric Jacobian of `frame`'s origin, after forward_kinematics(model, data, q). J must be
/// 6 x model.dof(); it is overwritten. Mimic joints add to their source's column. Does not
/// allocate.
void frame_jacobian(const Model& model, const Data& data, int frame, JacobianFrame expressed_in,
                    Eigen::Ref<Jacobian> J);

/// Allocating convenience overload of frame_jacobian.
Jacobian frame_jacobian(const Model& model, const Data& data, int frame,
                        JacobianFrame expressed_in = JacobianFrame::root);

}  // namespace armkin
