#pragma once
// KinematicPlan: a model's joints flattened for forward_kinematics and frame_jacobian, built
// once with the model. Internal to armkin.
#include <cstdint>
#include <vector>

namespace armkin {
class Model;
}

namespace armkin::detail {

/// How a joint moves its child frame, chosen when the plan is built. The coordinate axis of a
/// turn is part of its kind, so that forward_kinematics knows at compile time which two columns
/// of the pose the turn mixes (a runtime column index would send the pose through memory).
enum class StepKind : std::uint8_t {
  turn_translated_x,  ///< revolute about +-x, translation-only origin
  turn_translated_y,
  turn_translated_z,
  turn_placed_x,  ///< revolute about +-x, rotated origin
  turn_placed_y,
  turn_placed_z,
  turn_general,  ///< revolute about any other unit axis
  slide,         ///< prismatic
  fixed,
};

/// One joint of the model, in model order.
struct alignas(32) JointStep {
  double origin[16];       ///< T_parent_joint at zero motion, column-major 4 x 4
  double axis[3];          ///< unit axis in the joint frame
  double axis_sign = 1.0;  ///< +1 or -1: the direction of a coordinate axis
  double gain = 1.0;       ///< mimic joints: value = gain * q[q_index] + offset
  double offset = 0.0;
  int q_index = -1;  ///< entry of q that drives the joint (its source's for a mimic); -1
  int parent_frame = -1;
  int child_frame = -1;
  StepKind kind = StepKind::fixed;
  bool mimic = false;
  std::int8_t axis_index = -1;  ///< 0, 1, 2 for a coordinate axis
};

struct KinematicPlan {
  std::vector<JointStep> steps;
};

/// The plan of `model`'s joints.
KinematicPlan make_kinematic_plan(const Model& model);

}  // namespace armkin::detail
