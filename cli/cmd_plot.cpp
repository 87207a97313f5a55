// armkin plot: SVG plots of a trajectory CSV (as armkin trajectory writes it): joint positions,
// speeds and accelerations over time, with the joint and speed limits dashed.
#include <fmt/format.h>

#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "armkin/error.hpp"
#include "armkin/io/csv.hpp"
#include "armkin/io/urdf_limits.hpp"
#include "armkin/motion/limits.hpp"
#include "common.hpp"
#include "motion_commands.hpp"
#include "output.hpp"
#include "plot_svg.hpp"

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
  const std::vector<std::string> names = model.dof_names();
  std::vector<std::string> columns = {"t"};
  for (const char* suffix : {"", "_vel", "_acc"}) {
    for (const std::string& name : names) columns.push_back(name + suffix);
  }
  CsvInput input = open_csv_input(o.input);
  NumericCsvReader reader(*input.stream, columns,
                          {"x", "y", "z", "qx", "qy", "qz", "qw", "status"});
  std::vector<double> t;
  std::vector<std::vector<double>> values(columns.size() - 1);
  NumericRow row;
  int skipped = 0;
  while (read_csv_row(reader, row, input)) {
    if (!row.ok()) {  // a stop row of a Cartesian trajectory has empty cells
      ++skipped;
      continue;
    }
    t.push_back(row.values[0]);
    for (size_t c = 1; c < columns.size(); ++c) values[c - 1].push_back(row.values[c]);
  }
  if (!reader.has_header()) {
    throw Error(
        fmt::format("plot: {}: expected a header naming the columns ({}, ...), as armkin "
                    "trajectory writes it",
                    input.name, fmt::join(columns, ",")));
  }
  if (t.empty()) throw Error(fmt::format("plot: {}: no samples", input.name));
  if (skipped > 0)
    note(fmt::format("plot: {}: {} row(s) without values left out", input.name, skipped));

  const JointMotionLimits limits = default_motion_limits(
      model, o.common.robot.urdf.empty() ? Eigen::VectorXd()
                                         : urdf_velocity_limits_file(o.common.robot.urdf, model));
  const std::string A(units.angle_name()), L(units.length_name());
  std::vector<PlotPanel> panels = {
      {"joint positions", A + " | " + L, {}},
      {"joint speeds (dashed: speed limits)", A + "/s | " + L + "/s", {}},
      {"joint accelerations", A + "/s^2 | " + L + "/s^2", {}}};
  const size_t dof = names.size();
  for (size_t i = 0; i < dof; ++i) {
    const Joint& joint = dof_joint(model, static_cast<int>(i));
    const std::string label = fmt::format("{} ({})", names[i], units.joint_unit(joint));
    const double v = units.joint_from_si(joint, limits.velocity[static_cast<Eigen::Index>(i)]);
    panels[0].series.push_back({label, values[i], units.joint_from_si(joint, joint.lower),
                                units.joint_from_si(joint, joint.upper)});
    panels[1].series.push_back({label, values[dof + i], -v, v});
    panels[2].series.push_back({label, values[2 * dof + i], 0.0, 0.0});
  }
  const std::string svg =
      plot_svg(o.title.empty() ? fmt::format("{}: trajectory of {} samples", model.name(), t.size())
                               : o.title,
               t, panels);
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
