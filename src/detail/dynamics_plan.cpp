#include "dynamics_plan.hpp"

#include <fmt/format.h>

#include <cmath>

#include "armkin/error.hpp"
#include "armkin/model.hpp"

namespace armkin::detail {

DynamicsPlan make_dynamics_plan(const Model& model) {
  DynamicsPlan plan;
  const auto& joints = model.joints();
  const size_t n_frames = model.frames().size();
  plan.frame_body.assign(n_frames, -1);
  plan.T_body_frame.assign(n_frames, Eigen::Isometry3d::Identity());
  for (size_t j = 0; j < joints.size(); ++j) {
    const Joint& joint = joints[j];
    const auto parent = static_cast<size_t>(joint.parent_frame);
    const auto child = static_cast<size_t>(joint.child_frame);
    const Eigen::Isometry3d T_body_joint = plan.T_body_frame[parent] * joint.origin;
    if (!joint.moves()) {
      plan.frame_body[child] = plan.frame_body[parent];
      plan.T_body_frame[child] = T_body_joint;
      continue;
    }
    DynamicsBody body;
    body.R_parent_joint = T_body_joint.linear();
    body.p_parent_joint = T_body_joint.translation();
    body.axis = joint.axis;
    body.prismatic = joint.type == JointType::prismatic;
    body.axis_index = joint.axis_index;
    if (joint.axis_index >= 0) body.axis_sign = joint.axis[joint.axis_index] < 0 ? -1.0 : 1.0;
    body.parent = plan.frame_body[parent];
    body.joint = static_cast<int>(j);
    body.q_index = joint.q_index;
    if (joint.mimic) {
      body.q_index = joints[static_cast<size_t>(joint.mimic->source_joint)].q_index;
      body.gain = joint.mimic->multiplier;
      body.offset = joint.mimic->offset;
    }
    plan.frame_body[child] = static_cast<int>(plan.bodies.size());
    plan.bodies.push_back(body);
  }
  // Merge every frame's inertia into its body, about the body origin.
  std::vector<Inertia> merged(plan.bodies.size());
  for (size_t f = 0; f < n_frames; ++f) {
    const auto& inertia = model.inertia(static_cast<int>(f));
    if (!inertia) continue;
    const int b = plan.frame_body[f];
    if (b < 0) {
      plan.base_mass += inertia->mass;
      continue;
    }
    auto& m = merged[static_cast<size_t>(b)];
    m = combined(m, inertia->expressed_in(plan.T_body_frame[f]));
  }
  for (size_t b = 0; b < plan.bodies.size(); ++b) {
    plan.bodies[b].mass = merged[b].mass;
    plan.bodies[b].h = merged[b].mass * merged[b].com;
    plan.bodies[b].I_origin = merged[b].I_origin();
    if (!std::isfinite(plan.bodies[b].mass) || !plan.bodies[b].h.allFinite() ||
        !plan.bodies[b].I_origin.allFinite()) {
      throw Error(fmt::format(
          "model '{}': the inertia carried by joint '{}' is not finite (links "
          "too heavy or too far from it): expected finite inertias",
          model.name(), model.joints()[static_cast<size_t>(plan.bodies[b].joint)].name));
    }
  }
  return plan;
}

}  // namespace armkin::detail
