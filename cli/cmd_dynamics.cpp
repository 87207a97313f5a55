// armkin dynamics: joint torques from inverse dynamics for one state or a CSV of states.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <memory>

#include "armkin/dynamics/algorithms.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "dynamics_options.hpp"
#include "output.hpp"

namespace armkin::cli {

namespace {

struct DynamicsCommandOptions {
  CommonOptions common;
  DynamicsOptions dynamics;
  std::vector<std::string> q, qd, qdd;
  std::string csv;
  std::vector<double> wrench;
  bool mass_matrix = false;
};

// A vector of display values (joint units per second^power) in SI; empty text gives zeros.
Eigen::VectorXd joint_vector(const Model& model, const std::vector<std::string>& values,
                             const Units& units, const std::string& what) {
  if (values.empty()) return Eigen::VectorXd::Zero(model.dof());
  return parse_joint_values(model, values, units, what);
}

int run_single(const DynamicsCommandOptions& o, const Model& model, const Units& units) {
  const Eigen::VectorXd q = parse_joint_values(model, o.q, units, "dynamics q");
  const Eigen::VectorXd qd = joint_vector(model, o.qd, units, "dynamics --qd");
  const Eigen::VectorXd qdd = joint_vector(model, o.qdd, units, "dynamics --qdd");
  DynamicsData data(model);
  data.gravity_root = gravity_of(o.dynamics);
  data.wrench_tool_root = wrench_of(o.wrench);
  const Eigen::VectorXd gravity = gravity_torques(model, data, q);
  const Eigen::VectorXd tau = inverse_dynamics(model, data, q, qd, qdd);
  const Eigen::MatrixXd M = mass_matrix(model, data, q);
  const auto names = model.dof_names();
  if (o.common.json) {
    Json out = Json::object();
    out["joints"] = names;
    Json t = Json::array(), g = Json::array(), units_json = Json::array();
    for (int i = 0; i < model.dof(); ++i) {
      t.push_back(json_number(tau[i]));
      g.push_back(json_number(gravity[i]));
      units_json.push_back(torque_unit(dof_joint(model, i)));
    }
    out["tau"] = std::move(t);
    out["gravity"] = std::move(g);
    out["tau_units"] = std::move(units_json);
    if (o.mass_matrix) {
      Json rows = Json::array();
      for (int r = 0; r < model.dof(); ++r) {
        Json row = Json::array();
        for (int c = 0; c < model.dof(); ++c) row.push_back(json_number(M(r, c)));
        rows.push_back(std::move(row));
      }
      out["mass_matrix"] = std::move(rows);
    }
    out["total_mass_kg"] = json_number(total_mass(model));
    out["units"] = units.to_json();
    print_line(out.dump(2));
    return kExitOk;
  }
  print_line(fmt::format("joint torques of model {} (moving mass {} kg)", model.name(),
                         fixed(moving_mass(model), 4)));
  TextTable table;
  table.align_left(0);
  table.add_row({"  joint", "tau", "gravity", "unit"});
  for (int i = 0; i < model.dof(); ++i) {
    table.add_row({"  " + names[static_cast<size_t>(i)], fixed(tau[i], 6), fixed(gravity[i], 6),
                   torque_unit(dof_joint(model, i))});
  }
  fmt::print("{}", table.render());
  if (o.mass_matrix) {
    print_line("mass matrix (kg m^2, kg m, kg):");
    for (int r = 0; r < model.dof(); ++r) {
      std::vector<std::string> cells;
      for (int c = 0; c < model.dof(); ++c) cells.push_back(fixed(M(r, c), 6));
      print_line(fmt::format("  {}", fmt::join(cells, " ")));
    }
  }
  return kExitOk;
}

int run_batch(const DynamicsCommandOptions& o, const Model& model, const Units& units) {
  const int dof = model.dof();
  std::vector<std::string> columns = model.dof_names();
  for (const auto& name : joint_columns(model, "qd_")) columns.push_back(name);
  for (const auto& name : joint_columns(model, "qdd_")) columns.push_back(name);
  // A log of armkin trajectory names the speeds <joint>_vel and <joint>_acc; it and a log of
  // armkin simulate carry t, the tool pose (and tau_<joint>): read as state files, row by row.
  std::vector<std::string> aliases(static_cast<size_t>(dof));
  for (const auto& name : model.dof_names()) aliases.push_back(name + "_vel");
  for (const auto& name : model.dof_names()) aliases.push_back(name + "_acc");
  std::vector<std::string> skipped = {"status", "t", "x", "y", "z", "qx", "qy", "qz", "qw"};
  for (const auto& name : joint_columns(model, "tau_")) skipped.push_back(name);
  CsvInput input = open_csv_input(o.csv);
  NumericCsvReader reader(*input.stream, columns, static_cast<size_t>(dof), std::move(skipped));
  reader.set_aliases(std::move(aliases));
  DynamicsData data(model);
  data.gravity_root = gravity_of(o.dynamics);
  data.wrench_tool_root = wrench_of(o.wrench);
  Eigen::VectorXd q(dof), qd(dof), qdd(dof);
  print_line(fmt::format("{},status", fmt::join(joint_columns(model, "tau_"), ",")));
  const std::string empty_cells(static_cast<size_t>(dof), ',');
  NumericRow row;
  long total = 0;
  int bad = 0;
  while (read_csv_row(reader, row, input)) {
    ++total;
    if (!row.ok()) {
      ++bad;
      print_line(empty_cells + "invalid_input");
      note(fmt::format("{}: {}", input.name, row.error));
      continue;
    }
    const bool moving = row.values.size() == static_cast<size_t>(3 * dof);
    for (int i = 0; i < dof; ++i) {
      const Joint& joint = dof_joint(model, i);
      const auto k = static_cast<size_t>(i);
      q[i] = units.joint_to_si(joint, row.values[k]);
      qd[i] = moving ? units.joint_to_si(joint, row.values[k + dof]) : 0.0;
      qdd[i] = moving ? units.joint_to_si(joint, row.values[k + 2 * dof]) : 0.0;
    }
    const Eigen::VectorXd& tau = inverse_dynamics(model, data, q, qd, qdd);
    std::string line;
    for (int i = 0; i < dof; ++i) line += csv_number(tau[i]) + ",";
    print_line(line + "ok");
  }
  if (bad > 0) {
    note(fmt::format("{}: {} row{}: {} ok, {} invalid_input", input.name, total,
                     total == 1 ? "" : "s", total - bad, bad));
  }
  return bad > 0 ? kExitBadInput : kExitOk;
}

int run_dynamics(const DynamicsCommandOptions& o) {
  const Units units = o.common.units.resolve();
  const RobotSetup setup = make_robot_setup(o.common.robot, units);
  const Model model = dynamics_model(setup.model, o.dynamics, units);
  if (!o.csv.empty()) return run_batch(o, model, units);
  return run_single(o, model, units);
}

}  // namespace

Subcommand add_dynamics_command(CLI::App& parent) {
  auto o = std::make_shared<DynamicsCommandOptions>();
  CLI::App* app = parent.add_subcommand(
      "dynamics", "Inverse dynamics: the joint torques for joint values, speeds, accelerations");
  app->add_option("q", o->q, "joint values in q order (--angle, --length units)")->type_name("");
  app->add_option("--qd", o->qd, "joint speeds (units per second; default 0)")->type_name("V...");
  app->add_option("--qdd", o->qdd, "joint accelerations (units per second^2; default 0)")
      ->type_name("A...");
  app->add_flag("--mass-matrix", o->mass_matrix, "print the joint-space mass matrix too");
  auto* csv = app->add_option("--csv", o->csv,
                              "batch: one state per row from FILE ('-': stdin), CSV out (see "
                              "below)");
  csv->type_name("FILE");
  add_dynamics_options(*app, o->dynamics);
  add_wrench_option(*app, o->wrench);
  add_common_options(*app, o->common);
  csv->excludes(app->get_option("q"));
  csv->excludes(app->get_option("--json"));
  app->footer(
      "Torques in N m (revolute) and N (prismatic), SI whatever the display units; gravity\n"
      "0 0 -9.81 m/s^2 in the root frame unless --gravity. Without --qd and --qdd, tau is the\n"
      "gravity torque. Give the joint values first: --qd, --qdd and --payload take several.\n"
      "--wrench: a force and moment that act on the tool (a push, a contact); the torques\n"
      "returned hold it (tau = ID(q, qd, qdd) - J^T w).\n"
      "Links fixed to a chain link count with it; see docs/dynamics.md.\n"
      "Batch (--csv FILE): columns q (the joints), optionally qd_<joint> and qdd_<joint> for\n"
      "every joint (a header names them; without one, dof or 3 dof cells per row). Output:\n"
      "tau_<joint>...,status per row (ok or invalid_input with empty cells and a message on\n"
      "stderr; the batch goes on and exits 2). A log of armkin trajectory or armkin simulate\n"
      "reads as it is (<joint>_vel, <joint>_acc; t, tau_<joint>, the tool pose and status are\n"
      "skipped): the torques along that motion, a row per sample, in the units it was made "
      "with.\n" +
      help_footer());
  return {app, [o] { return run_dynamics(*o); }};
}

}  // namespace armkin::cli
