// armkin simulate: forward dynamics integrated in time, logged as CSV (t, q, qd, qdd, tau and
// the tool pose), under no torque, a torque CSV, or a controller tracking a joint trajectory.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <memory>

#include "armkin/dynamics/simulation.hpp"
#include "armkin/error.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/pose.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "dynamics_options.hpp"
#include "output.hpp"

namespace armkin::cli {

namespace {

struct SimulateOptions {
  CommonOptions common;
  DynamicsOptions dynamics;
  std::vector<std::string> q0, qd0;
  double duration = 1.0, dt = 1e-3, damping = 0.0, kp = 100.0, kd = 20.0;
  std::string integrator = "rk4", controller = "computed-torque";
  std::string torque_csv, track_csv;
  std::vector<double> wrench;
  bool no_stops = false;
  int every = 1;
};

// Samples t (s) plus one column per joint from a CSV file; `joint_units` converts the values
// from display joint units (the trajectory), else they are SI (torques). A bad row is an Error.
SampledSignal read_signal(const Model& model, const std::string& path, const std::string& prefix,
                          bool joint_units, const Units& units) {
  std::vector<std::string> columns = {"t"};
  for (const auto& name : joint_columns(model, prefix)) columns.push_back(name);
  CsvInput input = open_csv_input(path);
  NumericCsvReader reader(*input.stream, columns);
  std::vector<double> t;
  std::vector<Eigen::VectorXd> values;
  NumericRow row;
  while (read_csv_row(reader, row, input)) {
    if (!row.ok()) throw Error(fmt::format("{}: {}", input.name, row.error));
    t.push_back(row.values[0]);
    Eigen::VectorXd v(model.dof());
    for (int i = 0; i < model.dof(); ++i) {
      const double x = row.values[static_cast<size_t>(i) + 1];
      v[i] = joint_units ? units.joint_to_si(dof_joint(model, i), x) : x;
    }
    values.push_back(std::move(v));
  }
  return SampledSignal(std::move(t), std::move(values), input.name);
}

int run_simulate(const SimulateOptions& o) {
  const Units units = o.common.units.resolve();
  const RobotSetup setup = make_robot_setup(o.common.robot, units);
  const Model model = dynamics_model(setup.model, o.dynamics, units);
  const int dof = model.dof();
  const Eigen::VectorXd q0 = o.q0.empty() ? Eigen::VectorXd::Zero(dof)
                                          : parse_joint_values(model, o.q0, units, "simulate --q0");
  const Eigen::VectorXd qd0 = o.qd0.empty()
                                  ? Eigen::VectorXd::Zero(dof)
                                  : parse_joint_values(model, o.qd0, units, "simulate --qd0");
  if (o.every < 1) throw Error(fmt::format("--every {}: expected a count >= 1", o.every));
  SimulationOptions options;
  options.dt_s = o.dt;
  options.duration_s = o.duration;
  options.damping = o.damping;
  options.joint_stops = !o.no_stops;
  options.gravity_root = gravity_of(o.dynamics);
  options.wrench_tool_root = wrench_of(o.wrench);
  options.integrator = o.integrator == "euler" ? Integrator::semi_implicit_euler : Integrator::rk4;
  TorqueLaw law = zero_torque();
  if (!o.torque_csv.empty()) {
    law = sampled_torque(model, read_signal(model, o.torque_csv, "tau_", false, units));
  } else if (!o.track_csv.empty()) {
    const Controller kind =
        o.controller == "pd" ? Controller::pd_gravity : Controller::computed_torque;
    law = tracking_controller(model, read_signal(model, o.track_csv, "", true, units), kind, o.kp,
                              o.kd);
  }
  std::vector<std::string> header = {"t"};
  for (const char* prefix : {"", "qd_", "qdd_", "tau_"}) {
    for (const auto& name : joint_columns(model, prefix)) header.push_back(name);
  }
  for (const char* name : {"x", "y", "z", "qx", "qy", "qz", "qw"}) header.emplace_back(name);
  print_line(fmt::format("{}", fmt::join(header, ",")));
  Data kin(model);
  long step = 0;
  std::string line;
  simulate(model, q0, qd0, law, options, [&](const SimulationSample& s) {
    if (step++ % o.every != 0) return;
    line = csv_number(s.t_s);
    const auto add = [&](double x) { line += "," + csv_number(x); };
    for (int i = 0; i < dof; ++i) add(units.joint_from_si(dof_joint(model, i), s.q[i]));
    for (int i = 0; i < dof; ++i) add(units.joint_from_si(dof_joint(model, i), s.qd[i]));
    for (int i = 0; i < dof; ++i) add(units.joint_from_si(dof_joint(model, i), s.qdd[i]));
    for (int i = 0; i < dof; ++i) add(s.tau[i]);
    forward_kinematics(model, kin, s.q);
    const Eigen::Isometry3d& T = kin.T_root_frame[static_cast<size_t>(setup.tool_frame)];
    for (int i = 0; i < 3; ++i) add(units.length_from_si(T.translation()[i]));
    const Eigen::Quaterniond quat = quaternion_from_rotation(T.linear());
    for (const double c : {quat.x(), quat.y(), quat.z(), quat.w()}) add(c);
    print_line(line);
  });
  return kExitOk;
}

}  // namespace

Subcommand add_simulate_command(CLI::App& parent) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* app = parent.add_subcommand(
      "simulate", "Simulate the arm in time under joint torques (forward dynamics), CSV log out");
  app->add_option("--q0", o->q0, "initial joint values (default 0)")->type_name("Q...");
  app->add_option("--qd0", o->qd0, "initial joint speeds, units per second (default 0)")
      ->type_name("V...");
  app->add_option("--duration", o->duration, "simulated time, s (default 1)")->type_name("S");
  app->add_option("--dt", o->dt, "fixed step, s (default 0.001)")->type_name("S");
  app->add_option("--integrator", o->integrator, "rk4 (default) or euler (semi-implicit)")
      ->check(CLI::IsMember({"rk4", "euler"}));
  app->add_option("--damping", o->damping, "viscous friction on every joint, N m s/rad (N s/m)")
      ->type_name("B");
  app->add_flag("--no-stops", o->no_stops, "joint limits are not stops (default: they are)");
  auto* torque = app->add_option("--torque", o->torque_csv,
                                 "joint torques from FILE: columns t,tau_<joint>... (s; N m, N), "
                                 "linear between rows");
  torque->type_name("FILE");
  auto* track = app->add_option("--track", o->track_csv,
                                "track the joint trajectory in FILE: columns t,<joint>... (s; "
                                "--angle, --length units)");
  track->type_name("FILE");
  track->excludes(torque);
  app->add_option("--controller", o->controller,
                  "for --track: computed-torque (default) or pd (PD plus gravity)")
      ->check(CLI::IsMember({"computed-torque", "pd"}));
  app->add_option("--kp", o->kp, "for --track: position gain (default 100)")->type_name("KP");
  app->add_option("--kd", o->kd, "for --track: speed gain (default 20)")->type_name("KD");
  app->add_option("--every", o->every, "log every Nth step (default 1)")->type_name("N");
  add_dynamics_options(*app, o->dynamics);
  add_wrench_option(*app, o->wrench);
  add_common_options(*app, o->common);
  app->footer(
      "Without --torque or --track no torque acts: the arm falls. Output: a header, then\n"
      "t,<joint>...,qd_<joint>...,qdd_<joint>...,tau_<joint>...,x,y,z,qx,qy,qz,qw per logged\n"
      "step (joint values in --angle/--length units, per second and per second^2; torques in\n"
      "N m and N; the tool pose in the root frame). Joint limits are inelastic stops: the\n"
      "value is held at the limit and its speed into the limit set to zero after each step;\n"
      "--q0 must then lie within the limits (exit 2 otherwise; --no-stops lifts both).\n"
      "--wrench acts on the tool throughout (the controllers of --track do not know it).\n"
      "See docs/dynamics.md.\n" +
      help_footer());
  return {app, [o] { return run_simulate(*o); }};
}

}  // namespace armkin::cli
