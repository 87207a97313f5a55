// armkin render: an SVG figure of one pose (links, joints, frames, labels, scale), for reports.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>

#include "armkin/error.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "output.hpp"
#include "svg.hpp"

namespace armkin::cli {

namespace {

struct RenderOptions {
  UnitOptions units;
  RobotOptions robot;
  std::vector<std::string> q;
  std::string view = "iso";
  std::string output = "-";
  std::string title;
  int width = 900;
  int height = 700;
  bool no_labels = false;
  bool all_frames = false;
};

int run_render(const RenderOptions& o) {
  const Units units = o.units.resolve();
  const RobotSetup setup = make_robot_setup(o.robot, units);
  const Model& model = setup.model;
  SvgOptions svg;
  svg.view = parse_svg_view(o.view);
  svg.width = o.width;
  svg.height = o.height;
  svg.title = o.title;
  svg.labels = !o.no_labels;
  svg.all_frames = o.all_frames;

  Eigen::VectorXd q(model.dof());
  if (o.q.empty()) {
    for (int i = 0; i < model.dof(); ++i) {
      const Joint& joint = dof_joint(model, i);
      q[i] = std::clamp(0.0, joint.lower, joint.upper);
    }
    note(fmt::format("render: no joint values given; drawing the home pose ({})",
                     joints_text(model, q, units)));
  } else {
    q = parse_joint_values(model, o.q, units, "render");
  }
  check_limits_and_warn(model, q, units, "render");
  const std::string document = render_pose_svg(model, q, setup.tool_frame, units, svg);

  if (o.output == "-") {
    fmt::print("{}", document);
    return kExitOk;
  }
  std::error_code ec;
  if (std::filesystem::is_directory(o.output, ec)) {
    throw Error(
        fmt::format("-o: '{}' is a directory, expected a file name such as pose.svg", o.output));
  }
  std::ofstream file(o.output, std::ios::binary);
  if (!file) throw Error(fmt::format("-o: cannot open '{}' for writing", o.output));
  file << document;
  file.close();
  if (!file) throw Error(fmt::format("-o: writing '{}' failed", o.output));
  note(fmt::format("wrote {} ({} view, {} x {} px)", o.output, o.view, o.width, o.height));
  return kExitOk;
}

}  // namespace

Subcommand add_render_command(CLI::App& parent) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* app = parent.add_subcommand(
      "render", "SVG figure of one pose: links, joints, frames, labels and a scale bar");
  app->add_option("q", o->q,
                  "joint values in q order (`armkin info` lists the joints): revolute in --angle "
                  "units, prismatic in --length units. None: the home pose (every joint at 0, "
                  "within its limits)")
      ->type_name("");
  app->add_option("--view", o->view,
                  "iso (default), front (from -y), top (from +z), side (from +x)")
      ->check(CLI::IsMember({"iso", "front", "top", "side"}).description(""))
      ->type_name("iso|front|top|side");
  app->add_option("-o,--output", o->output, "SVG file to write ('-', the default: stdout)")
      ->type_name("FILE");
  app->add_option("--title", o->title, "title of the figure (default: model and view)")
      ->type_name("TEXT");
  app->add_option("--width", o->width, "figure width in px (default 900)")
      ->check(CLI::Range(200, 10000).description(""))
      ->type_name("PX");
  app->add_option("--height", o->height, "figure height in px (default 700)")
      ->check(CLI::Range(150, 10000).description(""))
      ->type_name("PX");
  app->add_flag("--no-labels", o->no_labels, "leave out the frame, joint and tool labels");
  app->add_flag("--all-frames", o->all_frames,
                "draw every frame, also the helper frames of fixed joints (default: the root, "
                "the tool and the links moved by a joint)");
  add_unit_options(*app, o->units);
  add_robot_options(*app, o->robot);
  app->footer(
      "Example: armkin render --view front -o pose.svg 130 10 20\n"
      "The figure is an orthographic view: iso from (1, -1, 1), front from -y (x right, z up),\n"
      "side from +x (y right, z up), top from +z (x right, y up). Frames are drawn with their x\n"
      "(red), y (green) and z (blue) axes; revolute joints as circles with their axis dashed,\n"
      "prismatic joints as sleeves; the tool point in red with its position.\n" +
      help_footer());
  return {app, [o] { return run_render(*o); }};
}

}  // namespace armkin::cli
