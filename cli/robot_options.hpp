#pragma once
// Model selection for every subcommand: which robot, its parameters, its tool frame and its IK
// solver. This is the one place to extend with new model sources (URDF, DH files) and solvers.
#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "armkin/ik/numeric.hpp"
#include "armkin/ik/result.hpp"
#include "armkin/ik/solver.hpp"
#include "armkin/model.hpp"
#include "units.hpp"

namespace armkin::cli {

/// The raw model-selection options, as parsed.
struct RobotOptions {
  std::string robot;                ///< built-in robot name (robots/registry.hpp); default rrp
  std::vector<std::string> params;  ///< "NAME=VALUE", VALUE in display units
  std::string urdf;                 ///< URDF file, instead of a built-in robot
  std::string dh;                   ///< DH table file, instead of a built-in robot
  std::string base;                 ///< URDF chain base link (default: the root link)
  std::string tip;                  ///< chain tip link / tool frame (default: the deepest leaf)
  std::string solver = "auto";      ///< IK solver: auto, analytic or numeric
  std::vector<std::string> locks;   ///< "JOINT=VALUE" joints held during IK, VALUE in display units
};

/// Adds --robot, --param (repeatable), --urdf, --dh, --base, --tip and --solver to a subcommand.
void add_robot_options(CLI::App& app, RobotOptions& options);

/// Adds --lock JOINT=VALUE (repeatable) to a subcommand that solves IK (or describes its solver).
void add_lock_option(CLI::App& app, RobotOptions& options);

/// One overridden parameter, for headers that say what differs from the defaults.
struct ParameterOverride {
  Parameter parameter;  ///< name, unit and the new SI value
  double default_si = 0.0;
};

/// The selected robot: model, tool frame and (when one applies) an inverse-kinematics solver.
struct RobotSetup {
  Model model;
  std::string description;                   ///< one line about where the model came from
  int tool_frame = 0;                        ///< index into model.frames(); IK targets this frame
  std::vector<ParameterOverride> overrides;  ///< --param values that changed a default
  /// The IK of the root -> tool chain (the library's front door: it picks the solver). Shared so
  /// that a RobotSetup can be copied; not thread-safe.
  std::shared_ptr<IkSolver> ik;

  /// True when some IK solver serves the tool frame.
  bool has_ik() const;
  /// A few words naming the IK solver ("closed form (spherical RRP arm)"), or "none".
  std::string ik_solver_name() const;
  /// Position IK of the tool frame for p_root_tool (m, root frame), seed in model q units
  /// (rad, m); `all`: every solution (IkSolver::solve_all). Throws Error when no solver is
  /// available or the seed has the wrong size.
  IkResult solve_ik(const Eigen::Vector3d& p_root_tool,
                    const std::optional<Eigen::VectorXd>& seed = std::nullopt,
                    bool all = false) const;
  /// The same robot with its IK holding `locks` (instead of the setup's own): Throws Error for a
  /// bad lock (lock_joints).
  RobotSetup with_locks(std::vector<JointLock> locks) const;
  /// Full pose IK of the tool frame for T_root_tool, as solve_ik.
  IkResult solve_ik_pose(const Eigen::Isometry3d& T_root_tool,
                         const std::optional<Eigen::VectorXd>& seed = std::nullopt,
                         bool all = false) const;
};

/// The lock of joint `name` at `value` in display units; Error prefixed by `where`, suggesting
/// the nearest joint name for a misspelt one.
JointLock display_lock(const Model& model, const Units& units, const std::string& name,
                       double value, std::string_view where);

/// Builds the robot from the options; parameter and --lock values are read in `units`. Throws
/// Error for an unknown robot or parameter, a malformed --param or a bad --lock.
RobotSetup make_robot_setup(const RobotOptions& options, const Units& units);

/// Text for --help listing the built-in robots and their parameters (SI defaults shown in mm/deg).
std::string robot_help_text();

}  // namespace armkin::cli
