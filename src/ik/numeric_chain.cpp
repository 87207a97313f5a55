#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "armkin/error.hpp"
#include "armkin/ik/serial_chain.hpp"

namespace armkin {

namespace {

/// 0, 1, 2 and the sign when `axis` is exactly a signed unit axis; -1 otherwise.
std::pair<int, double> unit_axis(const Eigen::Vector3d& axis) {
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    if (axis[j] == 0.0 && axis[k] == 0.0 && std::abs(axis[i]) == 1.0) return {i, axis[i]};
  }
  return {-1, 1.0};
}

/// Intersects [lo, hi] with the values of x for which gain * x + offset lies in [f_lo, f_hi].
void intersect_mimic(double gain, double offset, double f_lo, double f_hi, double& lo, double& hi) {
  if (gain == 0.0) return;
  double a = (f_lo - offset) / gain, b = (f_hi - offset) / gain;
  if (gain < 0.0) std::swap(a, b);
  // An empty intersection leaves the source's limits: no valid configuration exists, and the
  // solver still reports its best approach with valid = false.
  if (std::max(lo, a) <= std::min(hi, b)) {
    lo = std::max(lo, a);
    hi = std::min(hi, b);
  }
}

}  // namespace

SerialChain::SerialChain(const Model& model, int tip_frame) : tip_frame_(tip_frame) {
  const auto& frames = model.frames();
  const auto& joints = model.joints();
  if (tip_frame < 0 || tip_frame >= static_cast<int>(frames.size())) {
    throw Error(fmt::format("IK chain of model '{}': tip frame index {} outside [0, {})",
                            model.name(), tip_frame, frames.size()));
  }
  std::vector<int> path;  // joint indices, tip first
  for (int f = tip_frame; frames[static_cast<size_t>(f)].parent_joint >= 0;
       f = frames[static_cast<size_t>(f)].parent_frame) {
    path.push_back(frames[static_cast<size_t>(f)].parent_joint);
  }
  std::reverse(path.begin(), path.end());

  auto dof_of = [&](const Joint& joint) {
    return joint.mimic ? joints[static_cast<size_t>(joint.mimic->source_joint)].q_index
                       : joint.q_index;
  };
  for (int j : path) {
    if (joints[static_cast<size_t>(j)].moves())
      dofs_.push_back(dof_of(joints[static_cast<size_t>(j)]));
  }
  std::sort(dofs_.begin(), dofs_.end());
  dofs_.erase(std::unique(dofs_.begin(), dofs_.end()), dofs_.end());
  if (dofs_.empty()) {
    throw Error(fmt::format(
        "IK chain of model '{}': no moving joint between the root '{}' and "
        "the tip '{}'",
        model.name(), frames.front().name, frames[static_cast<size_t>(tip_frame)].name));
  }
  if (variables() > kMaxVariables) {
    throw Error(fmt::format(
        "IK chain of model '{}': {} moving joints between the root '{}' and the tip '{}': the "
        "numerical solver takes at most {} (FK, Jacobians and dynamics have no such limit)",
        model.name(), variables(), frames.front().name, frames[static_cast<size_t>(tip_frame)].name,
        kMaxVariables));
  }
  const int n = variables();
  lower_.resize(n);
  upper_.resize(n);
  for (int v = 0; v < n; ++v) {
    const Joint& joint =
        joints[static_cast<size_t>(model.dof_joint(dofs_[static_cast<size_t>(v)]))];
    lower_[v] = joint.lower;
    upper_[v] = joint.upper;
  }

  // Flatten: fixed joints fold into the placement of the next moving joint or of the tip.
  Eigen::Isometry3d T_acc = Eigen::Isometry3d::Identity();
  for (int j : path) {
    const Joint& joint = joints[static_cast<size_t>(j)];
    T_acc = T_acc * joint.origin;
    if (!joint.moves()) continue;
    Link link;
    link.R_prev_joint = T_acc.linear();
    link.p_prev_joint = T_acc.translation();
    link.rotation_is_identity = T_acc.linear() == Eigen::Matrix3d::Identity();
    link.axis = joint.axis;
    std::tie(link.axis_index, link.axis_sign) = unit_axis(joint.axis);
    link.prismatic = joint.type == JointType::prismatic;
    const int dof = dof_of(joint);
    link.variable =
        static_cast<int>(std::lower_bound(dofs_.begin(), dofs_.end(), dof) - dofs_.begin());
    if (joint.mimic) {
      link.gain = joint.mimic->multiplier;
      link.offset = joint.mimic->offset;
      intersect_mimic(link.gain, link.offset, joint.lower, joint.upper, lower_[link.variable],
                      upper_[link.variable]);
    }
    link.joint = j;
    links_.push_back(link);
    T_acc = Eigen::Isometry3d::Identity();
  }
  T_last_tip_ = T_acc;

  wraps_.assign(static_cast<size_t>(n), 1);
  for (int v = 0; v < n; ++v) {
    if (std::isfinite(lower_[v]) || std::isfinite(upper_[v])) wraps_[static_cast<size_t>(v)] = 0;
  }
  reach_centre_ = links_.front().p_prev_joint;
  reach_radius_ = T_last_tip_.translation().norm();
  for (size_t k = 0; k < links_.size(); ++k) {
    const Link& link = links_[k];
    if (k > 0) reach_radius_ += link.p_prev_joint.norm();
    if (link.prismatic) {
      const double a = link.gain * lower_[link.variable] + link.offset;
      const double b = link.gain * upper_[link.variable] + link.offset;
      reach_radius_ += std::max(std::abs(a), std::abs(b));
      wraps_[static_cast<size_t>(link.variable)] = 0;
    } else if (link.gain != std::round(link.gain)) {
      wraps_[static_cast<size_t>(link.variable)] = 0;
    }
  }
  if (std::isnan(reach_radius_)) reach_radius_ = std::numeric_limits<double>::infinity();
}

Eigen::Isometry3d SerialChain::tip_pose(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  if (x.size() != variables()) {
    throw Error(fmt::format("SerialChain::tip_pose: expected {} chain variables, got {}",
                            variables(), x.size()));
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (const Link& link : links_) {
    Eigen::Isometry3d T_prev_joint = Eigen::Isometry3d::Identity();
    T_prev_joint.linear() = link.R_prev_joint;
    T_prev_joint.translation() = link.p_prev_joint;
    T = T * T_prev_joint;
    const double value = link.gain * x[link.variable] + link.offset;
    if (link.prismatic) {
      T.translation() += T.linear() * (link.axis * value);
    } else {
      T.linear() = T.linear() * Eigen::AngleAxisd(value, link.axis).toRotationMatrix();
    }
  }
  return T * T_last_tip_;
}

}  // namespace armkin
