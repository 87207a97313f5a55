#pragma once
// DynamicsPlan: a model's moving joints as rigid bodies for the dynamics algorithms, built once
// with the model. Fixed joints are folded away: each frame belongs rigidly to the body of its
// nearest moving ancestor joint (or to the root), and its inertia is merged into that body's.
// Each body's axes are its joint's child link axes turned so that the joint axis is +z (a
// signed permutation for a coordinate axis): every joint then moves along or about z, and the
// algorithms pick components instead of multiplying by an axis. Internal to armkin.
#include <Eigen/Geometry>
#include <vector>

namespace armkin {
class Model;
}

namespace armkin::detail {

/// One moving joint and the rigid body it carries (its child frame and every frame fixed to it),
/// in body axes (z = the joint axis).
struct DynamicsBody {
  Eigen::Matrix3d R_parent_joint = Eigen::Matrix3d::Identity();  ///< parent body -> body, q = 0
  Eigen::Vector3d p_parent_joint = Eigen::Vector3d::Zero();      ///< m, in the parent body
  bool prismatic = false;  ///< moves along z (else turns about z)
  int parent = -1;         ///< parent body, -1 for the root
  int q_index = -1;        ///< entry of q that drives the joint (its source's for a mimic)
  double gain = 1.0;       ///< joint value = gain * q[q_index] + offset (1 and 0 unless mimic)
  double offset = 0.0;
  int joint = -1;  ///< index into Model::joints()
  // Merged inertia about the body origin, body axes: mass (kg), first moment h = m c (kg m),
  // rotational inertia about the origin (kg m^2).
  double mass = 0.0;
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I_origin = Eigen::Matrix3d::Zero();
  // The same for the vector code (vec3_lanes.hpp): 4 doubles a vector (the 4th zero), matrices
  // by columns. R = R0 Rot_z(angle) has the columns (c a0 + s a1, c a1 - s a0, a2) (a_k R0's) and
  // the rows c P_i + s Q_i + Z_i, P_i = (R0_i0, R0_i1, 0), Q_i = (R0_i1, -R0_i0, 0),
  // Z_i = (0, 0, R0_i2): rows_cos, rows_sin and rows_fixed hold P, Q and Z as their columns.
  alignas(32) double R0_lanes[12] = {};
  alignas(32) double rows_cos[12] = {};
  alignas(32) double rows_sin[12] = {};
  alignas(32) double rows_fixed[12] = {};
  alignas(32) double I_lanes[12] = {};
  // I_origin = sum_k lambda_k u_k u_k^T (eigen decomposition): U_lanes holds u_k as columns.
  alignas(32) double U_lanes[12] = {};
  double lambda[3] = {};
  alignas(32) double h_lanes[4] = {};
  alignas(32) double p0_lanes[4] = {};
};

struct DynamicsPlan {
  std::vector<DynamicsBody> bodies;  ///< topological order (parent before child)
  std::vector<int> frame_body;       ///< per frame: the body it is fixed to, -1 for the root
  std::vector<Eigen::Isometry3d> T_body_frame;  ///< per frame: its pose in that body's axes
  double base_mass = 0.0;  ///< kg fixed to the root (moves with no joint: no torque)
};

/// The plan of `model`'s bodies.
DynamicsPlan make_dynamics_plan(const Model& model);

}  // namespace armkin::detail
