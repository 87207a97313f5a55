#include "armkin/ik/joint_lock.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "armkin/error.hpp"
#include "armkin/message_text.hpp"

namespace armkin {

namespace {

/// The joints that can be locked: those that make up q.
std::string lockable_names(const Model& model) {
  return printable(fmt::format("{}", fmt::join(model.dof_names(), ", ")));
}

std::string_view unit_of(const Joint& joint) {
  return joint.type == JointType::prismatic ? "m" : "rad";
}

/// T_parent_child of a joint held at `value` (rad or m).
Eigen::Isometry3d held_origin(const Joint& joint, double value) {
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  if (joint.type == JointType::prismatic) {
    motion.translation() = value * joint.axis;
  } else {
    motion.linear() = Eigen::AngleAxisd(value, joint.axis).toRotationMatrix();
  }
  return joint.origin * motion;
}

}  // namespace

JointLock lock_joint(const Model& model, std::string_view name, double value) {
  const std::optional<int> j = model.find_joint(name);
  if (!j) {
    throw Error(fmt::format("lock: unknown joint '{}' in model '{}': expected one of {}",
                            printable(name), printable(model.name()), lockable_names(model)));
  }
  return JointLock{*j, value};
}

LockedModel lock_joints(const Model& model, std::span<const JointLock> locks) {
  const auto& joints = model.joints();
  const int n_joints = static_cast<int>(joints.size());
  // Value of every held joint (locked, or a mimic of a locked one); NaN: still moves.
  std::vector<double> held(joints.size(), std::nan(""));
  for (const JointLock& lock : locks) {
    if (lock.joint < 0 || lock.joint >= n_joints) {
      throw Error(
          fmt::format("lock: joint index {} is out of range (model '{}' has joints 0 to {})",
                      lock.joint, printable(model.name()), n_joints - 1));
    }
    const Joint& joint = joints[static_cast<size_t>(lock.joint)];
    const std::string name = printable(joint.name);
    if (!joint.moves()) {
      throw Error(fmt::format("lock {}: the joint is fixed; expected a moving joint: {}", name,
                              lockable_names(model)));
    }
    if (joint.mimic) {
      throw Error(fmt::format(
          "lock {}: the joint mimics '{}'; lock that joint instead (its mimics follow it)", name,
          printable(joints[static_cast<size_t>(joint.mimic->source_joint)].name)));
    }
    if (!std::isfinite(lock.value)) {
      throw Error(fmt::format("lock {}: expected a finite value ({}), got {}", name, unit_of(joint),
                              message_number(lock.value)));
    }
    if (!std::isnan(held[static_cast<size_t>(lock.joint)])) {
      throw Error(fmt::format("lock {}: the joint is locked twice", name));
    }
    if (lock.value < joint.lower || lock.value > joint.upper) {
      throw Error(fmt::format("lock {}: value {} {} lies outside its limits [{}, {}] {}", name,
                              message_number(lock.value), unit_of(joint),
                              message_number(joint.lower), message_number(joint.upper),
                              unit_of(joint)));
    }
    held[static_cast<size_t>(lock.joint)] = lock.value;
  }
  // Mimic sources are independent joints (ModelBuilder resolves chains): a follower of a locked
  // joint is held at its mimic value.
  for (size_t j = 0; j < joints.size(); ++j) {
    const auto& mimic = joints[j].mimic;
    if (!mimic) continue;
    const double source = held[static_cast<size_t>(mimic->source_joint)];
    if (!std::isnan(source)) held[j] = mimic->multiplier * source + mimic->offset;
  }

  ModelBuilder builder(model.name(), model.frames().front().name);
  for (size_t j = 0; j < joints.size(); ++j) {
    const Joint& joint = joints[j];
    const std::string& parent = model.frames()[static_cast<size_t>(joint.parent_frame)].name;
    const std::string& child = model.frames()[static_cast<size_t>(joint.child_frame)].name;
    if (std::isnan(held[j])) {
      builder.add_joint(joint.name, joint.type, parent, child, joint.origin, joint.axis,
                        joint.lower, joint.upper);
    } else {
      builder.add_joint(joint.name, JointType::fixed, parent, child, held_origin(joint, held[j]));
    }
  }
  for (size_t j = 0; j < joints.size(); ++j) {
    const auto& mimic = joints[j].mimic;
    if (!mimic || !std::isnan(held[j])) continue;
    builder.set_mimic(joints[j].name, joints[static_cast<size_t>(mimic->source_joint)].name,
                      mimic->multiplier, mimic->offset);
  }
  for (const Parameter& p : model.parameters()) builder.add_parameter(p.name, p.value, p.unit);
  for (size_t f = 0; f < model.frames().size(); ++f) {
    if (const auto& inertia = model.inertia(static_cast<int>(f))) {
      builder.add_inertia(model.frames()[f].name, *inertia);
    }
  }

  LockedModel out{std::move(builder).build(), {}, Eigen::VectorXd::Zero(model.dof())};
  if (out.model.dof() == 0) {
    throw Error(
        fmt::format("lock: locking {} of the {} joints of model '{}' leaves no moving "
                    "joint; expected at least one to solve for",
                    locks.size(), model.dof(), printable(model.name())));
  }
  for (int i = 0; i < out.model.dof(); ++i) {
    out.full_dof.push_back(joints[static_cast<size_t>(out.model.dof_joint(i))].q_index);
  }
  for (const JointLock& lock : locks) {
    out.full_q[joints[static_cast<size_t>(lock.joint)].q_index] = lock.value;
  }
  return out;
}

void expand_locked_q(const LockedModel& locked, const Eigen::VectorXd& reduced_q,
                     Eigen::VectorXd& full_q) {
  full_q = locked.full_q;
  for (size_t i = 0; i < locked.full_dof.size(); ++i) {
    full_q[locked.full_dof[i]] = reduced_q[static_cast<Eigen::Index>(i)];
  }
}

void reduce_locked_q(const LockedModel& locked, const Eigen::VectorXd& full_q,
                     Eigen::VectorXd& reduced_q) {
  reduced_q.resize(static_cast<Eigen::Index>(locked.full_dof.size()));
  for (size_t i = 0; i < locked.full_dof.size(); ++i) {
    reduced_q[static_cast<Eigen::Index>(i)] = full_q[locked.full_dof[i]];
  }
}

}  // namespace armkin
