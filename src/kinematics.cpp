#include "armkin/kinematics.hpp"

#include <fmt/format.h>

#include <cmath>

#include "armkin/error.hpp"

namespace armkin {

void check_configuration(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                         const std::string& where) {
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

void forward_kinematics(const Model& model, Data& data,
                        const Eigen::Ref<const Eigen::VectorXd>& q) {
  check_configuration(model, q);
  const auto& joints = model.joints();
  for (size_t j = 0; j < joints.size(); ++j) {
    const Joint& joint = joints[j];
    double value = 0.0;
    if (joint.q_index >= 0) {
      value = q[joint.q_index];
    } else if (joint.mimic) {
      const Joint& source = joints[static_cast<size_t>(joint.mimic->source_joint)];
      value = joint.mimic->multiplier * q[source.q_index] + joint.mimic->offset;
    }
    data.joint_values[static_cast<Eigen::Index>(j)] = value;

    Eigen::Isometry3d& T = data.T_root_frame[static_cast<size_t>(joint.child_frame)];
    T = data.T_root_frame[static_cast<size_t>(joint.parent_frame)] * joint.origin;
    switch (joint.type) {
      case JointType::revolute:
      case JointType::continuous:
        T.linear() = T.linear() * Eigen::AngleAxisd(value, joint.axis).toRotationMatrix();
        break;
      case JointType::prismatic:
        T.translation() += T.linear() * (joint.axis * value);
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
