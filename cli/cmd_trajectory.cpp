// armkin trajectory: a motion through joint-space waypoints, or of the tool along lines and arcs
// (--cartesian, --via, --blend), sampled at a rate and written as CSV (time, joints, speeds,
// accelerations, pose).
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "armkin/data.hpp"
#include "armkin/error.hpp"
#include "armkin/io/csv.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/motion/cartesian_path.hpp"
#include "armkin/motion/joint_trajectory.hpp"
#include "armkin/pose.hpp"
#include "common.hpp"
#include "joint_plan.hpp"
#include "motion_commands.hpp"
#include "output.hpp"
#include "trajectory_input.hpp"

namespace armkin::cli {

namespace {

struct TrajectoryOptions {
  CommonOptions common;
  std::string start;
  std::vector<std::string> to;
  std::string csv;
  double rate = 100.0;
  std::string profile = "jerk";
  double duration = 0.0;
  std::string vel, acc, jerk;
  bool cartesian = false;
  double speed = 0.0, accel = 0.0, angular_speed = 0.0, angular_accel = 0.0;  // 0: default
  std::vector<std::string> via;  ///< --via X,Y,Z: the next --to is an arc through it
  double blend = 0.0;            ///< --blend R, length units
  std::vector<int> via_of_to;    ///< per --to, the index of its --via; -1: a line
};

/// The numbers of a limit option ("V" for every joint or "V1,V2,...", display units); none for
/// empty text.
std::vector<double> limit_values(const Model& model, const std::string& text,
                                 const std::string& option) {
  std::vector<double> values;
  if (text.empty()) return values;
  const std::vector<std::string> cells = split_commas(text);
  for (size_t i = 0; i < cells.size(); ++i) {
    values.push_back(parse_number_argument(
        cells[i], static_cast<int>(cells.size()) == model.dof()
                      ? fmt::format("trajectory: {} of joint '{}'", option,
                                    dof_joint(model, static_cast<int>(i)).name)
                      : fmt::format("trajectory: {}", option)));
  }
  return values;
}

/// The plan options of the command line.
JointPlanOptions plan_options(const TrajectoryOptions& o, const Model& model) {
  JointPlanOptions plan;
  plan.profile = o.profile;
  plan.duration = o.duration;
  plan.vel = limit_values(model, o.vel, "--vel");
  plan.acc = limit_values(model, o.acc, "--acc");
  plan.jerk = limit_values(model, o.jerk, "--jerk");
  return plan;
}

/// The motion limits of the options: the URDF's speed limits when the model comes from one, then
/// --vel, --acc and --jerk.
JointMotionLimits motion_limits(const TrajectoryOptions& o, const Model& model,
                                const Units& units) {
  return joint_plan_limits(model, units, model_speed_limits(o.common.robot, model),
                           plan_options(o, model));
}

/// Writes the CSV header: t, joints, <joint>_vel, <joint>_acc, x..qw, status.
void print_header(const Model& model) {
  std::string line = "t";
  for (const auto& name : model.dof_names()) line += "," + name;
  for (const auto& name : model.dof_names()) line += "," + name + "_vel";
  for (const auto& name : model.dof_names()) line += "," + name + "_acc";
  print_line(line + ",x,y,z,qx,qy,qz,qw,status");
}

/// Writes one sample (SI in, display units out) with the tool pose from FK.
void print_sample(const Model& model, Data& data, int tool, const Units& units, double t,
                  const Eigen::Ref<const Eigen::VectorXd>& q,
                  const Eigen::Ref<const Eigen::VectorXd>& qd,
                  const Eigen::Ref<const Eigen::VectorXd>& qdd, std::string_view status) {
  std::string line = csv_number(t);
  const auto append = [&](const Eigen::Ref<const Eigen::VectorXd>& v) {
    for (int i = 0; i < model.dof(); ++i) {
      line += ',';
      line += csv_number(units.joint_from_si(dof_joint(model, i), v[i]));
    }
  };
  append(q);
  append(qd);
  append(qdd);
  forward_kinematics(model, data, q);
  const Eigen::Isometry3d T = relative_pose(data, 0, tool);
  const Eigen::Quaterniond r = quaternion_from_rotation(T.linear());
  fmt::format_to(std::back_inserter(line), ",{},{},{},{},{},{},{},{}",
                 csv_number(units.length_from_si(T.translation().x())),
                 csv_number(units.length_from_si(T.translation().y())),
                 csv_number(units.length_from_si(T.translation().z())), csv_number(r.x()),
                 csv_number(r.y()), csv_number(r.z()), csv_number(r.w()), status);
  print_line(line);
}

/// Rows of numbers: each --to value, or each row of --csv under `columns` (the first `required`
/// of them needed).
std::vector<std::vector<double>> read_rows(const TrajectoryOptions& o,
                                           const std::vector<std::string>& columns,
                                           size_t required) {
  std::vector<std::vector<double>> rows;
  for (const std::string& text : o.to) rows.push_back(to_row(text, columns, required));
  if (!o.csv.empty()) {
    CsvInput input = open_csv_input(o.csv);
    for (NumericRow& row : csv_rows(*input.stream, input.name, columns, required, {})) {
      rows.push_back(std::move(row.values));
    }
  }
  return rows;
}

int run_joint(const TrajectoryOptions& o, const RobotSetup& setup, const Units& units) {
  const Model& model = setup.model;
  std::vector<Eigen::VectorXd> waypoints;
  if (!o.start.empty()) {
    waypoints.push_back(
        parse_joint_values(model, split_commas(o.start), units, "trajectory: --start"));
  }
  const std::vector<std::string> names = model.dof_names();
  for (const std::vector<double>& row : read_rows(o, names, names.size())) {
    Eigen::VectorXd q(model.dof());
    for (int i = 0; i < model.dof(); ++i) q[i] = units.joint_to_si(dof_joint(model, i), row[i]);
    waypoints.push_back(q);
  }
  if (waypoints.empty()) {
    throw Error(
        fmt::format("trajectory: no waypoints: expected --to {} (repeatable) or --csv "
                    "FILE",
                    joint_list_text(model, units)));
  }
  const JointTrajectory traj = plan_joint_trajectory(
      model, units, waypoints, motion_limits(o, model, units), plan_options(o, model));
  Data data(model);
  Eigen::VectorXd q(model.dof()), qd(model.dof()), qdd(model.dof());
  print_header(model);
  for (double t : traj.sample_times(o.rate)) {
    traj.evaluate(t, q, qd, qdd);
    print_sample(model, data, setup.tool_frame, units, t, q, qd, qdd, "ok");
  }
  return kExitOk;
}

int run_cartesian(const TrajectoryOptions& o, const RobotSetup& setup, const Units& units) {
  const Model& model = setup.model;
  if (o.start.empty()) {
    throw Error(
        fmt::format("trajectory --cartesian: expected --start {} (the configuration the "
                    "tool starts from)",
                    joint_list_text(model, units)));
  }
  const Eigen::VectorXd q_start =
      parse_joint_values(model, split_commas(o.start), units, "trajectory: --start");
  if (!(o.blend >= 0.0) || !std::isfinite(o.blend)) {
    throw Error(fmt::format("trajectory: --blend {}: expected a length >= 0 ({})", o.blend,
                            units.length_name()));
  }
  bool position_only = false;
  const std::vector<CartesianWaypoint> poses =
      cartesian_waypoints(o.to, o.via, o.via_of_to, o.csv, units, position_only);
  if (poses.empty()) {
    throw Error(
        "trajectory --cartesian: no poses: expected --to X,Y,Z[,QX,QY,QZ,QW] "
        "(repeatable) or --csv FILE with columns x,y,z[,qx,qy,qz,qw]");
  }
  if (!within_limits(model, q_start)) {
    check_limits_and_warn(model, q_start, units, "trajectory: --start");
    throw Error("trajectory: --start is outside the joint limits");
  }
  const JointMotionLimits limits = motion_limits(o, model, units);
  CartesianOptions options;
  options.rate_hz = o.rate;
  options.position_only = position_only;
  options.blend_radius_m = units.length_to_si(o.blend);
  if (o.speed > 0.0) options.max_speed = units.length_to_si(o.speed);
  if (o.accel > 0.0) options.max_acceleration = units.length_to_si(o.accel);
  if (o.angular_speed > 0.0) options.max_angular_speed = units.angle_to_si(o.angular_speed);
  if (o.angular_accel > 0.0) options.max_angular_acceleration = units.angle_to_si(o.angular_accel);
  const CartesianTrajectory traj =
      plan_cartesian_path(model, setup.tool_frame, q_start, poses, limits, options);
  Data data(model);
  print_header(model);
  for (int k = 0; k < traj.size(); ++k) {
    print_sample(model, data, setup.tool_frame, units, traj.t[k], traj.q.col(k), traj.qd.col(k),
                 traj.qdd.col(k), "ok");
  }
  if (traj.status == CartesianStatus::ok) return kExitOk;
  // The stop: its time, empty cells, the reason as the status.
  print_line(fmt::format("{}{},{}", csv_number(traj.stop_time),
                         std::string(3 * model.dof() + 7, ','), to_string(traj.status)));
  note(fmt::format("trajectory: {}", traj.message));
  return kExitNoSolution;
}

int run_trajectory(const TrajectoryOptions& o) {
  const Units units = o.common.units.resolve();
  const RobotSetup setup = make_robot_setup(o.common.robot, units);
  if (o.to.empty() && o.csv.empty()) {
    throw Error("trajectory: no waypoints: expected --to VALUES (repeatable) or --csv FILE");
  }
  if (!o.cartesian && (!o.via.empty() || o.blend != 0.0)) {
    throw Error("trajectory: --via and --blend shape the tool's path: expected --cartesian");
  }
  return o.cartesian ? run_cartesian(o, setup, units) : run_joint(o, setup, units);
}

}  // namespace

Subcommand add_trajectory_command(CLI::App& parent) {
  auto o = std::make_shared<TrajectoryOptions>();
  CLI::App* app = parent.add_subcommand(
      "trajectory",
      "A motion over time through joint waypoints, or of the tool along lines and arcs "
      "(--cartesian), as CSV samples");
  app->add_option("--start", o->start,
                  "joint values V1,V2,... to start from (default: the first waypoint); "
                  "required with --cartesian")
      ->type_name("Q");
  CLI::Option* to =
      app->add_option(
             "--to", o->to,
             "a waypoint (repeatable): joint values V1,V2,... in q order, or with "
             "--cartesian a tool pose X,Y,Z[,QX,QY,QZ,QW] (a line to it; an arc after --via)")
          ->type_name("VALUES");
  app->add_option("--csv", o->csv,
                  "waypoints, one per row, from FILE ('-': stdin): joint values under a header "
                  "of joint names (as fk --csv reads them), or x,y,z[,qx,qy,qz,qw] with "
                  "--cartesian (optional via_x,via_y,via_z: an arc where filled)")
      ->type_name("FILE");
  app->add_option("--rate", o->rate, "samples per second (default 100)")->type_name("HZ");
  app->add_option("--profile", o->profile,
                  "joint-space timing: jerk (time-optimal S-curve, default), trapezoid "
                  "(time-optimal, unlimited jerk) or quintic")
      ->type_name("NAME");
  app->add_option("--duration", o->duration,
                  "quintic: total time, s (default: the shortest within the limits)")
      ->type_name("S");
  app->add_option("--vel", o->vel,
                  "joint speed limits, angle|length units/s: one value or one per joint "
                  "(default: the URDF's <limit velocity>, else 1 rad/s or 0.5 m/s)")
      ->type_name("V");
  app->add_option("--acc", o->acc,
                  "joint acceleration limits, units/s^2 (default: 5 x the speed limit)")
      ->type_name("A");
  app->add_option("--jerk", o->jerk, "joint jerk limits, units/s^3 (default: 50 x the speed limit)")
      ->type_name("J");
  app->add_flag("--cartesian", o->cartesian,
                "move the tool along lines (or arcs: --via) between poses (IK at every sample)");
  app->add_option("--speed", o->speed, "--cartesian: tool speed, length units/s (default 0.25 m/s)")
      ->type_name("V");
  app->add_option("--accel", o->accel,
                  "--cartesian: tool acceleration, length units/s^2 (default 1 m/s^2)")
      ->type_name("A");
  app->add_option("--angular-speed", o->angular_speed,
                  "--cartesian: tool rotation speed, angle units/s (default 1 rad/s)")
      ->type_name("W");
  app->add_option("--angular-accel", o->angular_accel,
                  "--cartesian: tool rotation acceleration, angle units/s^2 (default 4 rad/s^2)")
      ->type_name("A");
  CLI::Option* via = app->add_option("--via", o->via,
                                     "--cartesian: the next --to is reached along the circular "
                                     "arc through this point X,Y,Z (length units)")
                         ->type_name("X,Y,Z");
  app->add_option("--blend", o->blend,
                  "--cartesian: round each corner between two lines with the arc tangent to both "
                  "whose ends lie at most R (length units; less on lines shorter than 2R) from "
                  "the corner; the tool passes without stopping (default 0: stops there)")
      ->type_name("R");
  add_common_options(*app, o->common);
  app->footer(
      "Output (stdout): CSV, one row per sample: t (s), the joints (display units), <joint>_vel\n"
      "(units/s), <joint>_acc (units/s^2), x,y,z,qx,qy,qz,qw of the tool (as fk --csv writes),\n"
      "status. Joint-space: every joint starts, stops at each waypoint and ends at rest, all\n"
      "arriving together; a waypoint outside the joint limits is an error (exit 2).\n"
      "--cartesian: rows x,y,z (position only: the orientation is free) or x,y,z,qx,qy,qz,qw;\n"
      "a line to each, or an arc: --via X,Y,Z --to POSE (the circle through the previous\n"
      "position, X,Y,Z and POSE), or in the CSV columns via_x,via_y,via_z (empty: a line).\n"
      "The orientation by slerp. Each waypoint is reached at rest, unless --blend R rounds the\n"
      "corners between two lines (within R of the corner, never stopping; on arcs the speed\n"
      "keeps v^2/r <= --accel). Speeds and accelerations by finite differences. Where the\n"
      "path leaves the workspace, crosses a singularity or would change IK branch, the samples\n"
      "stop: a last row with the time and the reason as status (unreachable, outside_limits,\n"
      "singular, branch_change), a message on stderr naming time and sample, exit 1.\n" +
      help_footer());
  return {app, [o, app, to, via] {
            o->via_of_to = vias_of_to(app->parse_order(), to, via, o->to, o->via);
            return run_trajectory(*o);
          }};
}

}  // namespace armkin::cli
