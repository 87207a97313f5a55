#include "kinematic_plan.hpp"

#include <algorithm>

#include "armkin/model.hpp"

namespace armkin::detail {

KinematicPlan make_kinematic_plan(const Model& model) {
  KinematicPlan plan;
  const auto& joints = model.joints();
  plan.steps.resize(joints.size());
  for (size_t j = 0; j < joints.size(); ++j) {
    const Joint& joint = joints[j];
    JointStep& step = plan.steps[j];
    std::copy_n(joint.origin.matrix().data(), 16, step.origin);
    std::copy_n(joint.axis.data(), 3, step.axis);
    step.parent_frame = joint.parent_frame;
    step.child_frame = joint.child_frame;
    step.q_index = joint.q_index;
    if (joint.mimic) {
      step.mimic = true;
      step.q_index = joints[static_cast<size_t>(joint.mimic->source_joint)].q_index;
      step.gain = joint.mimic->multiplier;
      step.offset = joint.mimic->offset;
    }
    step.axis_index = static_cast<std::int8_t>(joint.axis_index);
    if (joint.axis_index >= 0) {
      step.axis_sign = joint.axis[joint.axis_index] < 0.0 ? -1.0 : 1.0;
    }
    switch (joint.type) {
      case JointType::revolute:
      case JointType::continuous:
        if (joint.axis_index < 0) {
          step.kind = StepKind::turn_general;
        } else {
          const auto first =
              joint.origin_is_translation ? StepKind::turn_translated_x : StepKind::turn_placed_x;
          step.kind = static_cast<StepKind>(static_cast<int>(first) + joint.axis_index);
        }
        break;
      case JointType::prismatic:
        step.kind = StepKind::slide;
        break;
      case JointType::fixed:
        step.kind = StepKind::fixed;
        step.q_index = -1;
        break;
    }
  }
  return plan;
}

}  // namespace armkin::detail
