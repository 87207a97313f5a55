// armkin jacobian: the geometric Jacobian of a frame, and how close the arm is to a singularity.
#include <fmt/format.h>

#include <cmath>
#include <memory>

#include "armkin/error.hpp"
#include "armkin/jacobian.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/manipulability.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "output.hpp"

namespace armkin::cli {

namespace {

struct JacobianOptions {
  CommonOptions common;
  std::vector<std::string> q;
  std::string frame;
  bool local = false;
};

constexpr const char* kRowNames[6] = {"vx", "vy", "vz", "wx", "wy", "wz"};

/// Entry (r, c) of J in display units: linear rows in length units, angular rows in rad; per rad
/// for revolute columns and per length unit for prismatic ones.
double display_entry(const Model& model, const Jacobian& J, int r, int c, const Units& units) {
  double value = J(r, c);
  if (r < 3) value = units.length_from_si(value);
  if (dof_joint(model, c).type == JointType::prismatic) value /= units.length_from_si(1.0);
  return value;
}

int run_jacobian(const JacobianOptions& o) {
  const Units units = o.common.units.resolve();
  const RobotSetup setup = make_robot_setup(o.common.robot, units);
  const Model& model = setup.model;
  const int frame = o.frame.empty() ? setup.tool_frame : frame_option(model, o.frame, "--frame");
  require_movable_joints(model, "jacobian");
  if (static_cast<int>(o.q.size()) != model.dof()) {
    throw Error(fmt::format("jacobian: expected {} joint values ({}), got {}", model.dof(),
                            joint_list_text(model, units), o.q.size()));
  }
  const Eigen::VectorXd q = parse_joint_values(model, o.q, units, "jacobian");
  const bool within = check_limits_and_warn(model, q, units, "");
  Data data(model);
  forward_kinematics(model, data, q);
  const Jacobian J =
      frame_jacobian(model, data, frame, o.local ? JacobianFrame::local : JacobianFrame::root);
  const Manipulability m = manipulability(J);
  const std::string frame_name = model.frames()[static_cast<size_t>(frame)].name;
  const std::string axes = o.local ? frame_name : model.frames().front().name;

  if (o.common.json) {
    Json rows = Json::array();
    for (int r = 0; r < 6; ++r) {
      Json row = Json::array();
      for (int c = 0; c < model.dof(); ++c)
        row.push_back(json_number(display_entry(model, J, r, c, units)));
      rows.push_back(std::move(row));
    }
    Json sv = Json::array();
    for (Eigen::Index i = 0; i < m.singular_values.size(); ++i)
      sv.push_back(json_number(m.singular_values[i]));
    Json out = {
        {"frame", frame_name},
        {"expressed_in", axes},
        {"rows", {"vx", "vy", "vz", "wx", "wy", "wz"}},
        {"columns", model.dof_names()},
        {"jacobian", std::move(rows)},
        {"joints", joints_json(model, q, units)},
        {"within_limits", within},
        {"singular_values_si", std::move(sv)},
        {"manipulability_si", json_number(m.yoshikawa)},
        {"condition", std::isfinite(m.condition) ? json_number(m.condition) : Json(nullptr)},
        {"rank", m.rank},
        {"singular", m.singular},
        {"position_singular", m.position_singular},
        {"units", units.to_json()}};
    print_line(out.dump(2));
    return kExitOk;
  }
  print_line(fmt::format("Jacobian of frame '{}' (rows [v; w] in the axes of frame '{}', model {})",
                         frame_name, axes, model.name()));
  print_line(fmt::format("joints: {}", joints_text(model, q, units)));
  TextTable table;
  std::vector<std::string> header = {""};
  for (const std::string& name : model.dof_names()) header.push_back(name);
  table.add_row(std::move(header));
  for (int r = 0; r < 6; ++r) {
    std::vector<std::string> row = {kRowNames[r]};
    for (int c = 0; c < model.dof(); ++c)
      row.push_back(fixed(display_entry(model, J, r, c, units), 6));
    table.add_row(std::move(row));
  }
  fmt::print("{}", table.render());
  print_line(
      fmt::format("units: v rows in {0} per rad (revolute) or {0} per {0} (prismatic); "
                  "w rows in rad per rad or rad per {0}",
                  units.length_name()));
  std::string sv;
  for (Eigen::Index i = 0; i < m.singular_values.size(); ++i)
    sv += " " + scientific(m.singular_values[i], 4);
  print_line(fmt::format("singular values (SI):{}", sv));
  print_line(fmt::format("manipulability (Yoshikawa, SI): {}   condition number: {}   rank: {}",
                         scientific(m.yoshikawa, 4),
                         std::isfinite(m.condition) ? scientific(m.condition, 4) : "inf", m.rank));
  print_line(m.singular ? "singular: yes (some tool motion is lost here)" : "singular: no");
  return kExitOk;
}

}  // namespace

Subcommand add_jacobian_command(CLI::App& parent) {
  auto o = std::make_shared<JacobianOptions>();
  CLI::App* app = parent.add_subcommand(
      "jacobian", "Geometric Jacobian of a frame, singular values, manipulability");
  app->add_option("q", o->q,
                  "joint values in q order (revolute in --angle, prismatic in "
                  "--length units)")
      ->type_name("Q...");
  app->add_option("--frame", o->frame, "frame whose origin the Jacobian describes (default: tool)")
      ->type_name("FRAME");
  app->add_flag("--local", o->local,
                "express the rows in the frame's own axes instead of the root frame's");
  add_common_options(*app, o->common);
  app->footer(
      "Rows [vx vy vz wx wy wz]: linear velocity of the frame origin, then angular velocity;\n"
      "columns follow q. The frame is singular when its smallest singular value is below 1e-6\n"
      "times the largest (docs/models.md).\n" +
      help_footer());
  return {app, [o] { return run_jacobian(*o); }};
}

}  // namespace armkin::cli
