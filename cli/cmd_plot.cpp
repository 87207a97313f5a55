// armkin plot: SVG plots of a trajectory CSV (as armkin trajectory writes it): joint positions,
// speeds and accelerations over time, with the joint and speed limits dashed.
#include <fmt/format.h>

#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "armkin/error.hpp"
#include "armkin/motion/limits.hpp"
#include "common.hpp"
#include "joint_plan.hpp"
#include "motion_commands.hpp"
#include "output.hpp"
#include "plot_svg.hpp"
#include "trajectory_log.hpp"

namespace armkin::cli {

namespace {

struct PlotOptions {
  CommonOptions common;
  std::string input;
  std::string output = "-";
  std::string title;
};

int run_plot(const PlotOptions& o) {
  const Units units = o.common.units.resolve();
  const RobotSetup setup = make_robot_setup(o.common.robot, units);
  const Model& model = setup.model;
  const TrajectoryLog log = [&] {
    try {
      return read_trajectory_log(o.input, model);
    } catch (const Error& e) {
      throw Error(fmt::format("plot: {}", e.what()));
    }
  }();
  if (log.rows_without_values > 0) {
    note(fmt::format("plot: {}: {} row(s) without values left out", log.name,
                     log.rows_without_values));
  }

  const JointMotionLimits limits =
      default_motion_limits(model, model_speed_limits(o.common.robot, model));
  const std::string A(units.angle_name()), L(units.length_name());
  std::vector<PlotPanel> panels = {
      {"joint positions", A + " | " + L, {}},
      {"joint speeds (dashed: speed limits)", A + "/s | " + L + "/s", {}},
      {"joint accelerations", A + "/s^2 | " + L + "/s^2", {}}};
  const size_t dof = log.joints.size();
  for (size_t i = 0; i < dof; ++i) {
    const Joint& joint = dof_joint(model, static_cast<int>(i));
    const std::string label = fmt::format("{} ({})", log.joints[i], units.joint_unit(joint));
    const double v = units.joint_from_si(joint, limits.velocity[static_cast<Eigen::Index>(i)]);
    panels[0].series.push_back({label, log.q[i], units.joint_from_si(joint, joint.lower),
                                units.joint_from_si(joint, joint.upper)});
    panels[1].series.push_back({label, log.qd[i], -v, v});
    panels[2].series.push_back({label, log.qdd[i], 0.0, 0.0});
  }
  const std::string svg = plot_svg(
      o.title.empty() ? fmt::format("{}: trajectory of {} samples", model.name(), log.size())
                      : o.title,
      log.t, panels);
  if (o.output == "-") {
    std::fwrite(svg.data(), 1, svg.size(), stdout);
    return kExitOk;
  }
  std::ofstream file(o.output);
  file << svg;
  if (!file) throw Error(fmt::format("plot: cannot write '{}'", o.output));
  return kExitOk;
}

}  // namespace

Subcommand add_plot_command(CLI::App& parent) {
  auto o = std::make_shared<PlotOptions>();
  CLI::App* app = parent.add_subcommand(
      "plot", "SVG plots of a trajectory CSV: joint positions, speeds and accelerations over time");
  app->add_option("csv", o->input, "trajectory CSV as armkin trajectory writes it ('-': stdin)")
      ->required()
      ->type_name("FILE");
  app->add_option("-o,--output", o->output, "SVG file to write ('-', the default: stdout)")
      ->type_name("FILE");
  app->add_option("--title", o->title, "title of the figure (default: model and sample count)");
  add_common_options(*app, o->common);
  app->footer(
      "Give the model and units the trajectory was made with: the columns are the model's\n"
      "joints, read in --length/--angle units. Joint limits and the speed limits the trajectory\n"
      "command uses by default are drawn dashed.\n"
      "Example: armkin trajectory --to 0,0,0 --to 90,30,100 > traj.csv && armkin plot traj.csv "
      "-o joints.svg\n" +
      help_footer());
  return {app, [o] { return run_plot(*o); }};
}

}  // namespace armkin::cli
