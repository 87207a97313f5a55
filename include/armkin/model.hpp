#pragma once
// Model: the immutable description of a robot as a tree of frames joined by joints.
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "armkin/dynamics/inertia.hpp"

namespace armkin {

enum class JointType { revolute, continuous, prismatic, fixed };

/// "revolute", "continuous", "prismatic" or "fixed".
std::string_view to_string(JointType type);

/// A joint that follows another: q_this = multiplier * q_source + offset (SI units).
struct Mimic {
  int source_joint = -1;  ///< index into Model::joints()
  double multiplier = 1.0;
  double offset = 0.0;
};

/// One joint. Its child frame is placed at T_parent_child = origin * motion(q), where motion is a
/// rotation of q rad about `axis` (revolute, continuous) or a translation of q m along it
/// (prismatic).
struct Joint {
  std::string name;
  JointType type = JointType::fixed;
  int parent_frame = -1;  ///< index into Model::frames()
  int child_frame = -1;   ///< always joint index + 1 (topological order)
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< T_parent_joint at q = 0, metres
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();           ///< unit vector in the joint frame
  double lower = 0.0;  ///< rad or m; -inf for continuous joints
  double upper = 0.0;  ///< rad or m; +inf for continuous joints
  std::optional<Mimic> mimic;
  int q_index = -1;     ///< index into the configuration q; -1 for fixed and mimic joints
  int axis_index = -1;  ///< 0, 1 or 2 when axis is exactly +-x, +-y or +-z, else -1
  bool origin_is_translation = false;  ///< origin has an identity rotation (a fast path in FK)

  bool moves() const { return type != JointType::fixed; }
};

/// One frame (a URDF link). Frame 0 is the root; every other frame is the child of one joint.
struct Frame {
  std::string name;
  int parent_joint = -1;  ///< -1 for the root
  int parent_frame = -1;  ///< -1 for the root
};

/// A named model parameter with its SI value, e.g. {"L1", 0.31}.
struct Parameter {
  std::string name;
  double value = 0.0;
  std::string unit;  ///< "m", "rad" or "" (for the CLI to convert)
};

/// Immutable robot description: frames and joints in topological order (parent before child).
/// Build it with ModelBuilder. Configuration vectors q hold one value per degree of freedom
/// (non-fixed, non-mimic joints) in joint order, in rad (revolute, continuous) and m (prismatic).
namespace detail {
struct KinematicPlan;
struct DynamicsPlan;
}  // namespace detail

class Model {
 public:
  const std::string& name() const { return name_; }
  const std::vector<Frame>& frames() const { return frames_; }
  const std::vector<Joint>& joints() const { return joints_; }
  const std::vector<Parameter>& parameters() const { return parameters_; }
  /// Number of degrees of freedom: the size of q.
  int dof() const { return static_cast<int>(dof_joints_.size()); }
  /// Index into joints() of the joint that drives q[i].
  int dof_joint(int i) const { return dof_joints_[static_cast<size_t>(i)]; }
  /// Names of the joints that make up q, in q order.
  std::vector<std::string> dof_names() const;
  /// The default tool frame: the last frame (deepest in topological order).
  int tool_frame() const { return static_cast<int>(frames_.size()) - 1; }

  /// Index of a frame by name; throws Error listing the known frames.
  int frame_index(std::string_view name) const;
  /// Throws Error unless 0 <= frame < frames().size(); `where` starts the message.
  void check_frame(int frame, std::string_view where) const {
    if (frame < 0 || frame >= static_cast<int>(frames_.size())) [[unlikely]] {
      throw_bad_frame(frame, where);
    }
  }
  /// Index of a joint by name; throws Error listing the known joints.
  int joint_index(std::string_view name) const;
  std::optional<int> find_frame(std::string_view name) const;
  std::optional<int> find_joint(std::string_view name) const;

  /// Lower and upper limits of q (rad or m; +-inf for continuous joints).
  Eigen::VectorXd lower_limits() const;
  Eigen::VectorXd upper_limits() const;

  /// Internal: the joints flattened for the kinematics algorithms (built with the model).
  const detail::KinematicPlan& plan() const;
  /// Identity of the model: unique to each ModelBuilder::build(), shared by copies; 0 for a
  /// default-constructed Model. Data compares it (Data::check_model).
  std::uint64_t id() const { return id_; }

  /// Inertia carried by a frame (link), in that frame; empty when the link has none. URDF
  /// loading adds to a chain link the links rigidly fixed to it off the chain (docs/dynamics.md).
  const std::optional<Inertia>& inertia(int frame) const {
    return inertias_[static_cast<size_t>(frame)];
  }
  /// True when at least one frame carries an inertia.
  bool has_inertias() const;
  /// Internal: the moving bodies with their merged inertias, for the dynamics algorithms.
  const detail::DynamicsPlan& dynamics_plan() const;

 private:
  friend class ModelBuilder;
  [[noreturn]] void throw_bad_frame(int frame, std::string_view where) const;
  std::uint64_t id_ = 0;
  std::shared_ptr<const detail::KinematicPlan> plan_;
  std::shared_ptr<const detail::DynamicsPlan> dynamics_plan_;
  std::vector<std::optional<Inertia>> inertias_;  ///< one per frame
  std::string name_;
  std::vector<Frame> frames_;
  std::vector<Joint> joints_;
  std::vector<Parameter> parameters_;
  std::vector<int> dof_joints_;
};

/// Largest size of a model (m): the sum of its joints' origin lengths and prismatic strokes.
/// Beyond it, squared distances could overflow; ModelBuilder::build refuses such a model.
inline constexpr double kModelMaxReach_m = 1e150;

/// Builds a Model joint by joint; every joint adds its child frame. Throws Error on bad input.
class ModelBuilder {
 public:
  ModelBuilder(std::string model_name, std::string root_frame);
  /// Starts from an existing model, e.g. to add a payload to its tool (add_inertia).
  explicit ModelBuilder(Model model);

  /// Adds a moving or fixed joint from an existing frame to a new frame. Limits in rad or m;
  /// they are ignored for fixed joints and replaced by +-inf for continuous ones.
  ModelBuilder& add_joint(std::string name, JointType type, std::string_view parent_frame,
                          std::string child_frame, const Eigen::Isometry3d& origin,
                          const Eigen::Vector3d& axis = Eigen::Vector3d::UnitZ(),
                          double lower = 0.0, double upper = 0.0);
  /// Makes joint `follower` mimic joint `source` (both added already).
  ModelBuilder& set_mimic(std::string_view follower, std::string_view source, double multiplier,
                          double offset);
  ModelBuilder& add_parameter(std::string name, double value, std::string unit);
  /// Adds a rigid body to frame `frame` (given in that frame), combined with what it carries
  /// already. Throws Error for an unknown frame or a bad inertia (Inertia::validate).
  ModelBuilder& add_inertia(std::string_view frame, const Inertia& inertia);

  /// Checks mimic chains and the model's size (at most kModelMaxReach_m, else Error naming the
  /// joint where it is exceeded) and assigns configuration indices.
  Model build() &&;

 private:
  Model model_;
  std::unordered_map<std::string, int> frame_by_name_;  ///< the frames added so far
  std::unordered_map<std::string, int> joint_by_name_;  ///< the joints added so far
};

}  // namespace armkin
