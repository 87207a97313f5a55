#pragma once
// What `armkin dynamics` and `armkin simulate` share: --payload and --gravity, and the joint
// columns of their CSV files.
#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <string>
#include <vector>

#include "armkin/model.hpp"
#include "units.hpp"

namespace armkin::cli {

/// The raw --payload and --gravity values.
struct DynamicsOptions {
  std::vector<double> payload;  ///< MASS [CX CY CZ]: kg, centre in the tool frame (--length)
  std::vector<double> gravity;  ///< GX GY GZ, m/s^2 in the root frame
};

/// Adds --payload and --gravity to a subcommand.
void add_dynamics_options(CLI::App& app, DynamicsOptions& options);

/// Adds --wrench (the values into `wrench`: FX FY FZ TX TY TZ) to a subcommand.
void add_wrench_option(CLI::App& app, std::vector<double>& wrench);

/// The --wrench values as [f; n] (N, N m, root axes; zero without the option); throws Error
/// when one is not finite.
Eigen::Matrix<double, 6, 1> wrench_of(const std::vector<double>& wrench);

/// The model with the --payload at its tool (unchanged without one). Throws Error when the
/// model has no inertia at all (dynamics need <inertial>) or the payload is bad.
Model dynamics_model(const Model& model, const DynamicsOptions& options, const Units& units);

/// The --gravity vector (default (0, 0, -9.81)); throws Error when it is not finite.
Eigen::Vector3d gravity_of(const DynamicsOptions& options);

/// Column names `prefix` + joint name for every degree of freedom ("tau_shoulder_pan_joint").
std::vector<std::string> joint_columns(const Model& model, const std::string& prefix);

/// Display text of the unit of a joint's torque: "N m" (revolute) or "N" (prismatic).
std::string torque_unit(const Joint& joint);

}  // namespace armkin::cli
