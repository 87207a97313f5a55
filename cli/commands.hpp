#pragma once
// The subcommands of armkin. Each add_*_command registers its options on `parent` and returns the
// function that runs it once parsing chose it; the function returns the exit code.
#include <CLI/CLI.hpp>
#include <functional>

namespace armkin::cli {

/// A registered subcommand and how to run it.
struct Subcommand {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

/// `armkin fk`: forward kinematics (cmd_fk.cpp).
Subcommand add_fk_command(CLI::App& parent);
/// `armkin ik`: inverse kinematics of the tool position (cmd_ik.cpp).
Subcommand add_ik_command(CLI::App& parent);
/// `armkin table`: the seed homework's two tables, recomputed (cmd_table.cpp).
Subcommand add_table_command(CLI::App& parent);
/// `armkin info`: what the model is made of (cmd_info.cpp).
Subcommand add_info_command(CLI::App& parent);
/// `armkin robots`: the built-in models (cmd_robots.cpp).
Subcommand add_robots_command(CLI::App& parent);
/// `armkin jacobian`: Jacobian and singularity measures of a frame (cmd_jacobian.cpp).
Subcommand add_jacobian_command(CLI::App& parent);
/// `armkin serve`: the web viewer and its JSON API (cmd_serve.cpp).
Subcommand add_serve_command(CLI::App& parent);
/// `armkin render`: an SVG figure of one pose (cmd_render.cpp).
Subcommand add_render_command(CLI::App& parent);
/// `armkin dynamics`: joint torques by inverse dynamics (cmd_dynamics.cpp).
Subcommand add_dynamics_command(CLI::App& parent);
/// `armkin simulate`: forward dynamics in time, a CSV log (cmd_simulate.cpp).
Subcommand add_simulate_command(CLI::App& parent);

}  // namespace armkin::cli
