#pragma once
// A trajectory log as `armkin trajectory` writes it (CSV: t, the joints, <joint>_vel, <joint>_acc,
// x,y,z,qx,qy,qz,qw of the tool, status), read into samples: the one reader of `armkin plot`,
// `armkin serve --trajectory` and the viewer's trajectory player, which also fills it from a plan.
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "armkin/model.hpp"

namespace armkin::cli {

/// The samples of a trajectory, in the display units of the file (or of the request).
struct TrajectoryLog {
  std::string name;                     ///< where it came from: the file path, "<stdin>", "request"
  std::vector<std::string> joints;      ///< the model's degree-of-freedom names, in q order
  std::vector<double> t;                ///< sample times, s, non-decreasing
  std::vector<std::vector<double>> q;   ///< q[joint][sample], joint units
  std::vector<std::vector<double>> qd;  ///< qd[joint][sample], joint units/s
  std::vector<std::vector<double>> qdd;  ///< qdd[joint][sample], joint units/s^2
  int rows_without_values = 0;  ///< rows with empty cells (a Cartesian trajectory's stop), left out

  /// Number of samples.
  std::size_t size() const { return t.size(); }
  /// An empty log for the degrees of freedom of `model`, named `source`.
  static TrajectoryLog empty_for(const Model& model, std::string source);
  /// Appends one sample (display units).
  void add(double time, const double* q_dof, const double* qd_dof, const double* qdd_dof);
};

/// Reads the trajectory CSV at `path` ('-': stdin) whose columns are those of `model` (the tool
/// pose and status columns are allowed and skipped: the pose follows from q); a log of armkin
/// simulate (qd_<joint>, qdd_<joint>, tau_<joint>) reads as well. A row with
/// empty cells (the stop row of a Cartesian trajectory) is left out, and counted, when it is the
/// last. Throws Error naming the file and the line for a missing header, an unknown, missing or
/// duplicate column, a bad number, a time before the previous sample's, a row with empty cells
/// that is not the last, more than `max_samples` samples, or none.
TrajectoryLog read_trajectory_log(
    const std::string& path, const Model& model,
    std::size_t max_samples = std::numeric_limits<std::size_t>::max());

}  // namespace armkin::cli
