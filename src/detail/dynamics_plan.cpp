#include "dynamics_plan.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "armkin/error.hpp"
#include "armkin/model.hpp"

namespace armkin::detail {

namespace {

/// A rotation whose third column is the unit `axis` (link axes -> body axes, z along the joint):
/// a signed permutation, exact, for a coordinate axis.
Eigen::Matrix3d z_along(const Eigen::Vector3d& axis, int axis_index) {
  Eigen::Matrix3d A;
  if (axis_index >= 0) {
    const int k = axis_index;
    const double sign = axis[k] < 0 ? -1.0 : 1.0;
    A.setZero();
    A((k + 1) % 3, 0) = 1.0;
    A((k + 2) % 3, 1) = sign;
    A(k, 2) = sign;
    return A;
  }
  Eigen::Index least = 0;  // the coordinate axis least aligned with `axis`
  axis.cwiseAbs().minCoeff(&least);
  const Eigen::Vector3d x = axis.cross(Eigen::Vector3d::Unit(least)).normalized();
  A.col(0) = x;
  A.col(1) = axis.cross(x);
  A.col(2) = axis;
  return A;
}

/// The 4-padded copies of the body's placement and inertia (DynamicsBody's *_lanes).
void fill_lanes(DynamicsBody& body) {
  const Eigen::Matrix3d& R0 = body.R_parent_joint;
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < 3; ++i) {
      body.R0_lanes[4 * k + i] = R0(i, k);
      body.I_lanes[4 * k + i] = body.I_origin(i, k);
    }
    body.rows_cos[4 * k + 0] = R0(k, 0);
    body.rows_cos[4 * k + 1] = R0(k, 1);
    body.rows_sin[4 * k + 0] = R0(k, 1);
    body.rows_sin[4 * k + 1] = -R0(k, 0);
    body.rows_fixed[4 * k + 2] = R0(k, 2);
    body.h_lanes[k] = body.h[k];
    body.p0_lanes[k] = body.p_parent_joint[k];
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(body.I_origin);
  for (int k = 0; k < 3; ++k) {
    body.lambda[k] = eigen.eigenvalues()[k];
    for (int i = 0; i < 3; ++i) body.U_lanes[4 * k + i] = eigen.eigenvectors()(i, k);
  }
}

}  // namespace

DynamicsPlan make_dynamics_plan(const Model& model) {
  DynamicsPlan plan;
  const auto& joints = model.joints();
  const size_t n_frames = model.frames().size();
  plan.frame_body.assign(n_frames, -1);
  // Until the end, T_body_frame is in the link axes of the body's joint child; turn[b] is body
  // b's rotation from body axes (z along the joint) to those link axes.
  plan.T_body_frame.assign(n_frames, Eigen::Isometry3d::Identity());
  std::vector<Eigen::Matrix3d> turn;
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
    body.parent = plan.frame_body[parent];
    // Parent body axes -> this body's: the parent's turn undone, the joint origin, this turn.
    const Eigen::Matrix3d A = z_along(joint.axis, joint.axis_index);
    const Eigen::Matrix3d A_parent =
        body.parent < 0 ? Eigen::Matrix3d::Identity() : turn[static_cast<size_t>(body.parent)];
    body.R_parent_joint = A_parent.transpose() * T_body_joint.linear() * A;
    body.p_parent_joint = A_parent.transpose() * T_body_joint.translation();
    body.prismatic = joint.type == JointType::prismatic;
    body.joint = static_cast<int>(j);
    body.q_index = joint.q_index;
    if (joint.mimic) {
      body.q_index = joints[static_cast<size_t>(joint.mimic->source_joint)].q_index;
      body.gain = joint.mimic->multiplier;
      body.offset = joint.mimic->offset;
    }
    plan.frame_body[child] = static_cast<int>(plan.bodies.size());
    plan.bodies.push_back(body);
    turn.push_back(A);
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
  for (size_t f = 0; f < n_frames; ++f) {
    const int b = plan.frame_body[f];
    if (b >= 0) plan.T_body_frame[f].prerotate(turn[static_cast<size_t>(b)].transpose());
  }
  for (size_t b = 0; b < plan.bodies.size(); ++b) {
    const Eigen::Matrix3d& A = turn[b];
    plan.bodies[b].mass = merged[b].mass;
    plan.bodies[b].h = A.transpose() * (merged[b].mass * merged[b].com);
    plan.bodies[b].I_origin = A.transpose() * merged[b].I_origin() * A;
    if (!std::isfinite(plan.bodies[b].mass) || !plan.bodies[b].h.allFinite() ||
        !plan.bodies[b].I_origin.allFinite()) {
      throw Error(fmt::format(
          "model '{}': the inertia carried by joint '{}' is not finite (links "
          "too heavy or too far from it): expected finite inertias",
          model.name(), model.joints()[static_cast<size_t>(plan.bodies[b].joint)].name));
    }
    fill_lanes(plan.bodies[b]);
  }
  return plan;
}

}  // namespace armkin::detail
