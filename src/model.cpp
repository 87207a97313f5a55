#include "armkin/model.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "armkin/error.hpp"
#include "armkin/message_text.hpp"
#include "detail/dynamics_plan.hpp"
#include "detail/kinematic_plan.hpp"

namespace armkin {

std::string_view to_string(JointType type) {
  switch (type) {
    case JointType::revolute:
      return "revolute";
    case JointType::continuous:
      return "continuous";
    case JointType::prismatic:
      return "prismatic";
    case JointType::fixed:
      return "fixed";
  }
  return "unknown";
}

namespace {

template <typename Items>
std::optional<int> find_by_name(const Items& items, std::string_view name) {
  for (size_t i = 0; i < items.size(); ++i) {
    if (items[i].name == name) return static_cast<int>(i);
  }
  return std::nullopt;
}

template <typename Items>
std::string names_of(const Items& items) {
  std::vector<std::string_view> names;
  for (const auto& item : items) names.push_back(item.name);
  return printable(fmt::format("{}", fmt::join(names, ", ")));
}

bool is_finite(const Eigen::Isometry3d& t) {
  return t.matrix().allFinite();
}

}  // namespace

std::vector<std::string> Model::dof_names() const {
  std::vector<std::string> names;
  for (int j : dof_joints_) names.push_back(joints_[static_cast<size_t>(j)].name);
  return names;
}

std::optional<int> Model::find_frame(std::string_view name) const {
  return find_by_name(frames_, name);
}
std::optional<int> Model::find_joint(std::string_view name) const {
  return find_by_name(joints_, name);
}

int Model::frame_index(std::string_view name) const {
  if (auto i = find_frame(name)) return *i;
  throw Error(fmt::format("unknown frame '{}' in model '{}': expected one of {}", printable(name),
                          printable(name_), names_of(frames_)));
}

void Model::throw_bad_frame(int frame, std::string_view where) const {
  throw Error(fmt::format("{}: frame index {} is out of range: model '{}' has frames 0 to {}",
                          where, frame, printable(name_), static_cast<int>(frames_.size()) - 1));
}

int Model::joint_index(std::string_view name) const {
  if (auto i = find_joint(name)) return *i;
  throw Error(fmt::format("unknown joint '{}' in model '{}': expected one of {}", printable(name),
                          printable(name_), names_of(joints_)));
}

Eigen::VectorXd Model::lower_limits() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints_[static_cast<size_t>(dof_joints_[i])].lower;
  return v;
}

Eigen::VectorXd Model::upper_limits() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints_[static_cast<size_t>(dof_joints_[i])].upper;
  return v;
}

ModelBuilder::ModelBuilder(std::string model_name, std::string root_frame) {
  if (root_frame.empty()) throw Error("model root frame: expected a non-empty name");
  model_.name_ = std::move(model_name);
  frame_by_name_.emplace(root_frame, 0);
  model_.frames_.push_back(Frame{std::move(root_frame), -1, -1});
  model_.inertias_.emplace_back();
}

ModelBuilder::ModelBuilder(Model model) : model_(std::move(model)) {
  for (size_t i = 0; i < model_.frames_.size(); ++i) {
    frame_by_name_.emplace(model_.frames_[i].name, static_cast<int>(i));
  }
  for (size_t i = 0; i < model_.joints_.size(); ++i) {
    joint_by_name_.emplace(model_.joints_[i].name, static_cast<int>(i));
  }
}

ModelBuilder& ModelBuilder::add_joint(std::string name, JointType type,
                                      std::string_view parent_frame, std::string child_frame,
                                      const Eigen::Isometry3d& origin, const Eigen::Vector3d& axis,
                                      double lower, double upper) {
  // Names are echoed through printable(): a NUL or control character in a name must neither cut
  // what() short nor reach a terminal.
  const std::string where =
      fmt::format("joint '{}' of model '{}'", printable(name), printable(model_.name_));
  if (name.empty()) {
    throw Error(fmt::format("model '{}': joint with an empty name", printable(model_.name_)));
  }
  if (joint_by_name_.count(name) != 0) {
    throw Error(fmt::format("{}: duplicate joint name", where));
  }
  if (child_frame.empty()) throw Error(fmt::format("{}: expected a child frame name", where));
  if (frame_by_name_.count(child_frame) != 0) {
    throw Error(fmt::format("{}: child frame '{}' already exists (a frame has one parent joint)",
                            where, printable(child_frame)));
  }
  const auto parent_it = frame_by_name_.find(std::string(parent_frame));
  const std::optional<int> parent =
      parent_it == frame_by_name_.end() ? std::nullopt : std::optional<int>(parent_it->second);
  if (!parent) {
    throw Error(fmt::format("{}: unknown parent frame '{}', expected one of {}", where,
                            printable(parent_frame), names_of(model_.frames_)));
  }
  if (!is_finite(origin)) throw Error(fmt::format("{}: origin is not finite", where));

  Joint joint;
  joint.name = std::move(name);
  joint.type = type;
  joint.parent_frame = *parent;
  joint.child_frame = static_cast<int>(model_.frames_.size());
  joint.origin = origin;
  if (type != JointType::fixed) {
    const double norm = axis.norm();
    if (!std::isfinite(norm) || norm < 1e-12) {
      throw Error(fmt::format("{}: axis ({}, {}, {}) must be a finite non-zero vector", where,
                              axis.x(), axis.y(), axis.z()));
    }
    joint.axis = axis / norm;
    for (int i = 0; i < 3; ++i) {
      if (std::abs(joint.axis[i]) != 1.0) continue;
      // A coordinate axis to rounding (the others below ~1e-8): exactly that axis, as the fast
      // rotations of FK and dynamics use it (else they and joint.axis differed by the rest).
      joint.axis_index = i;
      const double sign = joint.axis[i];
      joint.axis = Eigen::Vector3d::Zero();
      joint.axis[i] = sign;
    }
  }
  joint.origin_is_translation = origin.linear() == Eigen::Matrix3d::Identity();
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (type == JointType::continuous) {
    lower = -inf;
    upper = inf;
  } else if (type == JointType::fixed) {
    lower = upper = 0.0;
  } else if (std::isnan(lower) || std::isnan(upper) || lower > upper) {
    throw Error(
        fmt::format("{}: limits [{}, {}] must satisfy lower <= upper", where, lower, upper));
  }
  joint.lower = lower;
  joint.upper = upper;
  frame_by_name_.emplace(child_frame, static_cast<int>(model_.frames_.size()));
  joint_by_name_.emplace(joint.name, static_cast<int>(model_.joints_.size()));
  model_.frames_.push_back(
      Frame{std::move(child_frame), static_cast<int>(model_.joints_.size()), joint.parent_frame});
  model_.joints_.push_back(std::move(joint));
  model_.inertias_.emplace_back();
  return *this;
}

ModelBuilder& ModelBuilder::set_mimic(std::string_view follower, std::string_view source,
                                      double multiplier, double offset) {
  const auto index_of = [&](std::string_view name) {
    const auto it = joint_by_name_.find(std::string(name));
    return it != joint_by_name_.end() ? it->second : model_.joint_index(name);  // throws
  };
  const int f = index_of(follower);
  const int s = index_of(source);
  auto& joint = model_.joints_[static_cast<size_t>(f)];
  if (!joint.moves() || !model_.joints_[static_cast<size_t>(s)].moves() || f == s) {
    throw Error(fmt::format("mimic of joint '{}': expected two distinct moving joints, got '{}'",
                            printable(follower), printable(source)));
  }
  if (!std::isfinite(multiplier) || !std::isfinite(offset)) {
    throw Error(fmt::format("mimic of joint '{}': multiplier and offset must be finite",
                            printable(follower)));
  }
  joint.mimic = Mimic{s, multiplier, offset};
  return *this;
}

ModelBuilder& ModelBuilder::add_parameter(std::string name, double value, std::string unit) {
  model_.parameters_.push_back(Parameter{std::move(name), value, std::move(unit)});
  return *this;
}

ModelBuilder& ModelBuilder::add_inertia(std::string_view frame, const Inertia& inertia) {
  const int f = model_.frame_index(frame);
  inertia.validate(
      fmt::format("inertia of link '{}' of model '{}'", printable(frame), printable(model_.name_)));
  auto& slot = model_.inertias_[static_cast<size_t>(f)];
  slot = slot ? combined(*slot, inertia) : inertia;
  slot->validate(fmt::format("inertia of link '{}' of model '{}' with what it carries",
                             printable(frame), printable(model_.name_)));
  return *this;
}

Model ModelBuilder::build() && {
  auto& joints = model_.joints_;
  // The sum of every origin's length and every prismatic stroke bounds each coordinate of each
  // frame for in-limit joints: bounded by kModelMaxReach_m, FK and squared distances are finite.
  double reach_m = 0.0;
  for (const auto& joint : joints) {
    // An unlimited (+-inf) prismatic joint is the caller's to keep finite; it adds nothing.
    const double stroke_bound = std::max(std::abs(joint.lower), std::abs(joint.upper));
    const double stroke =
        joint.type == JointType::prismatic && std::isfinite(stroke_bound) ? stroke_bound : 0.0;
    reach_m += joint.origin.translation().stableNorm() + stroke;
    if (!(reach_m <= kModelMaxReach_m)) {
      throw Error(fmt::format(
          "joint '{}' of model '{}': the chain's size reaches {} m at this joint (origin length "
          "{} m{}): at most {} m, so that every frame's coordinates stay finite",
          printable(joint.name), printable(model_.name_), message_number(reach_m),
          message_number(joint.origin.translation().stableNorm()),
          joint.type == JointType::prismatic ? fmt::format(", stroke {} m", message_number(stroke))
                                             : std::string(),
          message_number(kModelMaxReach_m)));
    }
  }
  // Resolve mimic chains to an independent source joint, composing the affine maps.
  for (auto& joint : joints) {
    if (!joint.mimic) continue;
    Mimic resolved = *joint.mimic;
    for (size_t steps = 0; joints[static_cast<size_t>(resolved.source_joint)].mimic; ++steps) {
      if (steps > joints.size()) {
        throw Error(fmt::format("mimic of joint '{}': the mimic chain forms a cycle",
                                printable(joint.name)));
      }
      const Mimic& next = *joints[static_cast<size_t>(resolved.source_joint)].mimic;
      resolved.offset += resolved.multiplier * next.offset;
      resolved.multiplier *= next.multiplier;
      resolved.source_joint = next.source_joint;
    }
    joint.mimic = resolved;
  }
  model_.dof_joints_.clear();
  for (size_t j = 0; j < joints.size(); ++j) {
    if (joints[j].moves() && !joints[j].mimic) {
      joints[j].q_index = static_cast<int>(model_.dof_joints_.size());
      model_.dof_joints_.push_back(static_cast<int>(j));
    }
  }
  model_.plan_ = std::make_shared<const detail::KinematicPlan>(detail::make_kinematic_plan(model_));
  static std::atomic<std::uint64_t> last_id{0};
  model_.id_ = ++last_id;
  model_.dynamics_plan_ =
      std::make_shared<const detail::DynamicsPlan>(detail::make_dynamics_plan(model_));
  return std::move(model_);
}

namespace {
const detail::KinematicPlan kEmptyPlan;  // a default-constructed Model has no joints
const detail::DynamicsPlan kEmptyDynamicsPlan;
}  // namespace

const detail::KinematicPlan& Model::plan() const {
  return plan_ ? *plan_ : kEmptyPlan;
}

const detail::DynamicsPlan& Model::dynamics_plan() const {
  return dynamics_plan_ ? *dynamics_plan_ : kEmptyDynamicsPlan;
}

bool Model::has_inertias() const {
  for (const auto& inertia : inertias_) {
    if (inertia) return true;
  }
  return false;
}

}  // namespace armkin
