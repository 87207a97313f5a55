#pragma once
// Rigid-body dynamics of a Model with inertias: inverse dynamics (recursive Newton-Euler),
// gravity and Coriolis terms, the joint-space mass matrix (composite rigid body algorithm),
// forward dynamics and the energies. SI units throughout; none of these allocates.
//
// Bodies: one per moving joint, carrying its child link and every link fixed to it (fixed joints
// merged); links fixed to the root carry no torque. A mimic joint is an ideal, massless
// transmission: its value is gain * q[source] + offset, and its joint force adds gain times
// itself to the source's torque (docs/dynamics.md).
#include <Eigen/Core>

#include "armkin/dynamics/data.hpp"
#include "armkin/model.hpp"

namespace armkin {

/// Joint torques tau (N m; N for prismatic joints) that give accelerations qdd at (q, qd), with
/// data.gravity_root and data.wrench_tool_root acting. Fills and returns data.tau. Throws Error
/// on a wrong size or a non-finite value.
const Eigen::VectorXd& inverse_dynamics(const Model& model, DynamicsData& data,
                                        const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& qd,
                                        const Eigen::Ref<const Eigen::VectorXd>& qdd);

/// Torques that hold the arm still at q against gravity (and the tool wrench): g(q). Fills and
/// returns data.tau.
const Eigen::VectorXd& gravity_torques(const Model& model, DynamicsData& data,
                                       const Eigen::Ref<const Eigen::VectorXd>& q);

/// Coriolis and centrifugal torques C(q, qd) qd (no gravity, no wrench). Fills and returns
/// data.tau.
const Eigen::VectorXd& coriolis_torques(const Model& model, DynamicsData& data,
                                        const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& qd);

/// Joint-space mass matrix M(q), symmetric (positive definite when every joint moves some mass).
/// Fills and returns data.M.
const Eigen::MatrixXd& mass_matrix(const Model& model, DynamicsData& data,
                                   const Eigen::Ref<const Eigen::VectorXd>& q);

/// Accelerations qdd = M^-1 (tau - C qd - g) under torques tau at (q, qd), with gravity and the
/// tool wrench: L D L^T of the mass matrix. Fills and returns data.qdd (data.M, data.L too).
/// Throws Error when M is not positive definite (a joint that moves no mass).
const Eigen::VectorXd& forward_dynamics(const Model& model, DynamicsData& data,
                                        const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& qd,
                                        const Eigen::Ref<const Eigen::VectorXd>& tau);

/// Kinetic energy 0.5 qd^T M(q) qd, J (fills data.M).
double kinetic_energy(const Model& model, DynamicsData& data,
                      const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& qd);

/// Potential energy of the moving bodies in data.gravity_root, J, zero at the root origin.
double potential_energy(const Model& model, DynamicsData& data,
                        const Eigen::Ref<const Eigen::VectorXd>& q);

/// Total mass of the moving bodies (kg): what the joints carry.
double moving_mass(const Model& model);

/// Total mass of every link (kg), those fixed to the root included.
double total_mass(const Model& model);

}  // namespace armkin
