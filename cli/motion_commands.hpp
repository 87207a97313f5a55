#pragma once
// The motion subcommands (registered by main like those of commands.hpp).
#include "commands.hpp"

namespace armkin::cli {

/// `armkin trajectory`: a motion over time as CSV samples (cmd_trajectory.cpp).
Subcommand add_trajectory_command(CLI::App& parent);
/// `armkin plot`: SVG plots of a trajectory CSV (cmd_plot.cpp).
Subcommand add_plot_command(CLI::App& parent);

}  // namespace armkin::cli
