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
  Eigen::MatrixXd L;      ///< forward dynamics: the Cholesky factor of M (lower)
  Eigen::VectorXd zeros;  ///< dof zeros, for the terms that leave qd or qdd out

  // Per body (moving joint), in body axes: placement in the parent body, spatial velocity,
  // acceleration and force (angular part, linear part), composite inertia (mass, first moment,
  // rotational inertia about the body origin; the mass matrix keeps them about the root origin in
  // root axes), rotation in the root frame.
  std::vector<Eigen::Matrix3d> R_parent_body, R_root_body, Ic_rot;
  std::vector<Eigen::Vector3d> p_parent_body, w, v, dw, dv, n, f, Ic_h;
  std::vector<double> Ic_mass;
  // Per body, in root axes (the mass matrix works there): the body origin (m) and the joint's
  // unit motion about the root origin, angular (1/s per unit rate) and linear (m/s per unit).
  std::vector<Eigen::Vector3d> p_root_body, S_w_root, S_v_root;
  const void* model_id = nullptr;  ///< the plan it was built for (a cheap identity check)
};

}  // namespace armkin
