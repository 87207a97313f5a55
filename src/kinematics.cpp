#include "armkin/kinematics.hpp"

#include <fmt/format.h>

#include <cmath>

#include "armkin/error.hpp"
#include "detail/axis_rotation.hpp"
#include "detail/sincos.hpp"

namespace armkin {

void check_configuration(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                         std::string_view where) {
  if (q.size() != model.dof()) {
    throw Error(fmt::format("{}: expected {} joint values for model '{}', got {}", where,
                            model.dof(), model.name(), q.size()));
  }
  for (int i = 0; i < model.dof(); ++i) {
    if (!std::isfinite(q[i])) {
      throw Error(fmt::format("{}: joint '{}' value {} is not a finite number", where,
                              model.joints()[static_cast<size_t>(model.dof_joint(i))].name, q[i]));
    }
  }
}

namespace {

/// R <- R * Rot(axis, angle) for a unit axis, given sin and cos of the angle.
void rotate_about(Eigen::Matrix3d& R, const Joint& joint, double s, double c) {
  if (joint.axis_index >= 0) {
    // Rotation about a coordinate axis mixes only the two other columns.
    const int a = (joint.axis_index + 1) % 3;
    const int b = (joint.axis_index + 2) % 3;
    if (joint.axis[joint.axis_index] < 0.0) s = -s;
    const Eigen::Vector3d col_a = R.col(a);
    R.col(a) = c * col_a + s * R.col(b);
    R.col(b) = c * R.col(b) - s * col_a;
    return;
  }
  R = R * detail::axis_rotation(joint.axis, s, c);
}

}  // namespace

void forward_kinematics(const Model& model, Data& data,
                        const Eigen::Ref<const Eigen::VectorXd>& q) {
  check_configuration(model, q);
  const auto& joints = model.joints();
  const int n = static_cast<int>(joints.size());
  double* values = data.joint_values.data();
  for (int j = 0; j < n; ++j) {
    const Joint& joint = joints[static_cast<size_t>(j)];
    double value = 0.0;
    if (joint.q_index >= 0) {
      value = q[joint.q_index];
    } else if (joint.mimic) {
      const Joint& source = joints[static_cast<size_t>(joint.mimic->source_joint)];
      value = joint.mimic->multiplier * q[source.q_index] + joint.mimic->offset;
    }
    values[j] = value;
  }
  detail::sincos_batch(values, data.joint_sin.data(), data.joint_cos.data(), n);

  for (int j = 0; j < n; ++j) {
    const Joint& joint = joints[static_cast<size_t>(j)];
    const Eigen::Isometry3d& T_parent = data.T_root_frame[static_cast<size_t>(joint.parent_frame)];
    Eigen::Isometry3d& T = data.T_root_frame[static_cast<size_t>(joint.child_frame)];
    if (joint.origin_is_translation) {
      T.translation() = T_parent.translation() + T_parent.linear() * joint.origin.translation();
      T.linear() = T_parent.linear();
    } else {
      T = T_parent * joint.origin;
    }
    switch (joint.type) {
      case JointType::revolute:
      case JointType::continuous: {
        Eigen::Matrix3d R = T.linear();
        rotate_about(R, joint, data.joint_sin[j], data.joint_cos[j]);
        T.linear() = R;
        break;
      }
      case JointType::prismatic:
        T.translation() += T.linear() * (joint.axis * values[j]);
        break;
      case JointType::fixed:
        break;
    }
  }
}

Eigen::Isometry3d relative_pose(const Data& data, int from, int to) {
  const auto& T_root_from = data.T_root_frame.at(static_cast<size_t>(from));
  const auto& T_root_to = data.T_root_frame.at(static_cast<size_t>(to));
  return T_root_from.inverse(Eigen::Isometry) * T_root_to;
}

std::vector<LimitViolation> limit_violations(const Model& model,
                                             const Eigen::Ref<const Eigen::VectorXd>& q,
                                             double tolerance) {
  check_configuration(model, q);
  std::vector<LimitViolation> out;
  for (int i = 0; i < model.dof(); ++i) {
    const Joint& joint = model.joints()[static_cast<size_t>(model.dof_joint(i))];
    if (q[i] < joint.lower - tolerance || q[i] > joint.upper + tolerance) {
      out.push_back(LimitViolation{i, q[i], joint.lower, joint.upper});
    }
  }
  return out;
}

bool within_limits(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                   double tolerance) {
  return limit_violations(model, q, tolerance).empty();
}

}  // namespace armkin
