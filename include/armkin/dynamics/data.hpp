#pragma once
// DynamicsData: the per-thread workspace of the dynamics algorithms on one Model, with the
// settings they share (gravity, the external wrench at the tool) and their results.
#include <Eigen/Core>
#include <vector>

#include "armkin/model.hpp"

namespace armkin {

/// Workspace of the dynamics algorithms (armkin/dynamics/algorithms.hpp) for one model. Build one
/// per thread; the algorithms fill it in place and allocate nothing.
struct DynamicsData {
  explicit DynamicsData(const Model& model);

  /// Gravity acceleration in the root frame, m/s^2.
  Eigen::Vector3d gravity_root{0.0, 0.0, -9.81};
  /// Wrench the environment applies to the tool frame (Model::tool_frame()): force (N) and
  /// moment about the tool origin (N m), both in root axes: [f; n]. Zero by default.
  Eigen::Matrix<double, 6, 1> wrench_tool_root = Eigen::Matrix<double, 6, 1>::Zero();

  Eigen::VectorXd tau;    ///< joint torques (N m) and forces (N), one per degree of freedom
  Eigen::MatrixXd M;      ///< joint-space mass matrix, dof x dof (kg m^2, kg m, kg)
  Eigen::VectorXd qdd;    ///< forward dynamics' joint accelerations (rad/s^2, m/s^2)
  Eigen::MatrixXd L;      ///< forward dynamics: M = L D L^T, L unit lower, D on the diagonal
  Eigen::VectorXd zeros;  ///< dof zeros, for the terms that leave qd or qdd out

  /// One body (moving joint) in recursive Newton-Euler, in body axes (the joint's child link
  /// axes turned so that the joint axis is z): placement in the parent body, spatial velocity,
  /// acceleration and the force the body needs (angular part, linear part). One struct per body,
  /// so that a body's state is one block of memory; each 3-vector is padded with a zero to 4
  /// doubles (one vector register), each matrix is 4 x 3 (its last row zero).
  struct BodyState {
    Eigen::Matrix<double, 4, 3> R_parent_body;   ///< body axes in the parent body's
    Eigen::Matrix<double, 4, 3> Rt_parent_body;  ///< its transpose (the same, padded)
    Eigen::Vector4d p_parent_body;               ///< body origin in the parent body, m
    Eigen::Vector4d w, v, dw, dv;                ///< rad/s, m/s, rad/s^2, m/s^2
    Eigen::Vector4d n, f;                        ///< N m about the body origin, N
  };
  /// One body in the mass matrix, in root axes about the root origin: its pose, the joint's unit
  /// motion (angular 1/s and linear m/s per unit rate) and its composite inertia (rotational
  /// kg m^2, first moment kg m, mass kg); padded like BodyState.
  struct CompositeState {
    Eigen::Matrix<double, 4, 3> R_root_body, Ic_rot;
    Eigen::Vector4d p_root_body, S_w_root, S_v_root, Ic_h;
    double Ic_mass = 0.0;
  };
  std::vector<BodyState> bodies;           ///< per body, in the plan's order
  std::vector<CompositeState> composites;  ///< per body, in the plan's order
  const void* model_id = nullptr;          ///< the plan it was built for (a cheap identity check)
};

}  // namespace armkin
