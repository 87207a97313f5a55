// armkin: the command-line tool. Registers the subcommands, maps errors to exit codes.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "armkin/error.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "motion_commands.hpp"
#include "robot_options.hpp"
#include "suggest.hpp"

#ifndef ARMKIN_VERSION
#define ARMKIN_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  using namespace armkin::cli;
  CLI::App app("armkin: kinematics of robot arms (forward, inverse, tables of the seed homework)",
               "armkin");
  app.set_version_flag("--version", std::string("armkin ") + ARMKIN_VERSION);
  app.require_subcommand(1);
  app.footer("Run `armkin SUBCOMMAND --help` for the options of each.\n" + robot_help_text() +
             "\n" + help_footer());
  app.get_formatter()->column_width(34);

  std::vector<Subcommand> commands = {add_fk_command(app), add_ik_command(app),
                                      add_table_command(app), add_info_command(app)};
  commands.push_back(add_robots_command(app));
  commands.push_back(add_jacobian_command(app));
  commands.push_back(add_serve_command(app));
  commands.push_back(add_render_command(app));
  commands.push_back(add_dynamics_command(app));
  commands.push_back(add_simulate_command(app));
  commands.push_back(add_trajectory_command(app));
  commands.push_back(add_plot_command(app));
  // Options before the subcommand are its own (`armkin --length m fk ...`); unknown commands and
  // options get the nearest name (suggest.hpp).
  const std::vector<std::string> args = subcommand_first({argv + 1, argv + argc}, commands);
  if (const auto message = unknown_command_message(args, commands)) {
    fmt::print(stderr, "armkin: error: {}\n", *message);
    return kExitBadInput;
  }
  try {
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them reversed
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() != 0) {
      if (const auto message = unknown_option_message(args, commands)) {
        fmt::print(stderr, "armkin: error: {}\n", *message);
        return kExitBadInput;
      }
    }
    const int code = app.exit(e);  // prints help, version or the error message
    return code == 0 ? kExitOk : kExitBadInput;
  }
  try {
    for (const Subcommand& command : commands) {
      if (command.app->parsed()) return command.run();
    }
  } catch (const armkin::Error& e) {
    std::fflush(stdout);
    fmt::print(stderr, "armkin: error: {}\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fflush(stdout);
    fmt::print(stderr, "armkin: internal error: {}\n", e.what());
    return kExitBadInput;
  }
  return kExitBadInput;
}
