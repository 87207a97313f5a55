// armkin ik: inverse kinematics of the tool position, for one target or a CSV batch.
#include <fmt/format.h>

#include <cmath>
#include <iterator>
#include <map>
#include <memory>

#include "armkin/error.hpp"
#include "armkin/ik/solver.hpp"
#include "armkin/io/csv.hpp"
#include "armkin/message_text.hpp"
#include "armkin/pose.hpp"
#include "batch_io.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "ik_output.hpp"
#include "output.hpp"

namespace armkin::cli {

namespace {

struct IkOptions {
  CommonOptions common;
  std::vector<std::string> target;
  std::vector<std::string> rpy;
  std::vector<std::string> seed;
  bool all = false;
  std::string csv;
  int threads = 0;
};

/// The status in words, with how far outside the workspace an unreachable target lies.
std::string status_words(const IkResult& result, const Units& units) {
  switch (result.status) {
    case IkStatus::solved:
      return "solved";
    case IkStatus::singular:
      return "solved at a singular configuration (a joint is free)";
    case IkStatus::unreachable:
      return fmt::format(
          "unreachable: the target lies {} {} outside the workspace",
          fixed(units.length_from_si(result.distance_outside), units.length_decimals(4)),
          units.length_name());
    case IkStatus::outside_limits:
      return "reachable only with joints outside their limits";
    case IkStatus::not_converged:
      return "the numerical solver did not converge";
    case IkStatus::invalid_input:
      return "invalid input";
  }
  return std::string(to_string(result.status));
}

int exit_code_of(const IkResult& result) {
  if (result.ok()) return kExitOk;
  return result.status == IkStatus::invalid_input ? kExitBadInput : kExitNoSolution;
}

/// A target from the command line or a CSV row: a position, or a pose.
struct Target {
  Eigen::Isometry3d T_root_tool = Eigen::Isometry3d::Identity();
  bool pose = false;
};

/// Orientation from quaternion components x, y, z, w (any non-zero scale); throws Error naming
/// `where` for a zero quaternion.
Eigen::Matrix3d rotation_from_quaternion(double x, double y, double z, double w,
                                         const std::string& where) {
  const std::optional<Eigen::Quaterniond> q = unit_quaternion(x, y, z, w);
  if (!q) {
    throw Error(fmt::format(
        "{}: expected a non-zero finite quaternion QX QY QZ QW, got ({}, {}, "
        "{}, {})",
        where, message_number(x), message_number(y), message_number(z), message_number(w)));
  }
  return q->toRotationMatrix();
}

IkResult solve(const RobotSetup& setup, const Target& target,
               const std::optional<Eigen::VectorXd>& seed, bool all) {
  return target.pose ? setup.solve_ik_pose(target.T_root_tool, seed, all)
                     : setup.solve_ik(target.T_root_tool.translation(), seed, all);
}

Target parse_target(const IkOptions& o, const Units& units) {
  const size_t n = o.target.size();
  if (n == 7 && !o.rpy.empty()) {
    throw Error(
        "ik: the target's orientation is given twice, as a quaternion (QX QY QZ QW after "
        "X Y Z) and as --rpy R P Y: give one of them");
  }
  if (n != 3 && n != 7) {
    throw Error(
        fmt::format("ik: expected a target X Y Z ({}), optionally followed by a "
                    "quaternion QX QY QZ QW or given --rpy R P Y, or --csv FILE; got {} "
                    "value{}",
                    units.length_name(), n, n == 1 ? "" : "s"));
  }
  std::vector<double> v;
  const char* names[7] = {"x", "y", "z", "qx", "qy", "qz", "qw"};
  for (size_t i = 0; i < n; ++i) {
    v.push_back(parse_number_argument(o.target[i], fmt::format("ik: target {}", names[i])));
  }
  Target target;
  target.T_root_tool.translation() =
      Eigen::Vector3d(units.length_to_si(v[0]), units.length_to_si(v[1]), units.length_to_si(v[2]));
  if (n == 7) {
    target.pose = true;
    target.T_root_tool.linear() = rotation_from_quaternion(v[3], v[4], v[5], v[6], "ik: target");
  } else if (!o.rpy.empty()) {
    Eigen::Vector3d rpy;
    for (int i = 0; i < 3; ++i) {
      rpy[i] = units.angle_to_si(parse_number_argument(o.rpy[static_cast<size_t>(i)],
                                                       fmt::format("ik: --rpy value {}", i + 1)));
    }
    target.pose = true;
    target.T_root_tool.linear() = rotation_from_rpy(rpy);
  }
  return target;
}

std::optional<Eigen::VectorXd> parse_seed(const IkOptions& o, const Model& model,
                                          const Units& units) {
  if (o.seed.empty()) return std::nullopt;
  if (static_cast<int>(o.seed.size()) != model.dof()) {
    throw Error(
        fmt::format("--seed: expected {} joint values ({}), got {}; --seed takes every "
                    "value that follows it, so put X Y Z before --seed (or write "
                    "--seed=a,b,c)",
                    model.dof(), joint_list_text(model, units), o.seed.size()));
  }
  return parse_joint_values(model, o.seed, units, "--seed");
}

int run_single(const IkOptions& o, const RobotSetup& setup, const Units& units,
               const std::optional<Eigen::VectorXd>& seed) {
  const Model& model = setup.model;
  const Target target = parse_target(o, units);
  const Eigen::Vector3d p = target.T_root_tool.translation();
  const IkResult result = solve(setup, target, seed, o.all);
  const std::string& root = model.frames()[0].name;
  const std::string& tool = model.frames()[static_cast<size_t>(setup.tool_frame)].name;

  if (o.common.json) {
    Json out = Json::object();
    out["status"] = std::string(to_string(result.status));
    out["message"] = result.message;
    out["target"] = Json::array({json_number(units.length_from_si(p.x())),
                                 json_number(units.length_from_si(p.y())),
                                 json_number(units.length_from_si(p.z()))});
    Json solutions = Json::array();
    for (const IkSolution& s : result.solutions) {
      solutions.push_back(ik_solution_json(model, s, units));
      if (!o.all) break;
    }
    if (target.pose) {
      const Eigen::Quaterniond q = quaternion_from_rotation(target.T_root_tool.linear());
      out["target_quaternion"] = Json::array({q.x(), q.y(), q.z(), q.w()});
    }
    out["solutions"] = std::move(solutions);
    out["iterations"] = result.iterations;
    out["restarts"] = result.restarts;
    out["distance_outside"] = json_number(units.length_from_si(result.distance_outside));
    out["model"] = model.name();
    out["frame"] = tool;
    out["relative_to"] = root;
    out["solver"] = setup.ik_solver_name();
    out["units"] = units.to_json();
    print_line(out.dump(2));
    return exit_code_of(result);
  }

  const int ld = units.length_decimals(4);
  print_line(fmt::format("target ({}): {} {} {}  (frame '{}' in frame '{}', model {})",
                         units.length_name(), fixed(units.length_from_si(p.x()), ld),
                         fixed(units.length_from_si(p.y()), ld),
                         fixed(units.length_from_si(p.z()), ld), tool, root, model.name()));
  print_line(fmt::format("status: {}", status_words(result, units)));
  if (!result.message.empty()) print_line(fmt::format("message: {}", result.message));
  if (result.solutions.empty()) {
    print_line("no solution");
    return exit_code_of(result);
  }
  if (!o.all) {
    const IkSolution& s = result.solutions.front();
    print_line(fmt::format(
        "solution: {}{}", joints_text(model, s.q, units),
        s.valid && !s.singular ? "" : fmt::format("  ({})", ik_solution_status(model, s, units))));
    print_line(fmt::format("position error: {} {}",
                           scientific(units.length_from_si(s.position_error), 2),
                           units.length_name()));
    if (target.pose) {
      print_line(fmt::format("orientation error: {} {}",
                             scientific(units.angle_from_si(s.orientation_error), 2),
                             units.angle_name()));
    }
    if (result.solutions.size() > 1) {
      print_line(fmt::format("({} solutions in all; --all lists them)", result.solutions.size()));
    }
    return exit_code_of(result);
  }
  print_line(fmt::format("solutions ({}, preferred first):", result.solutions.size()));
  TextTable table;
  std::vector<std::string> header = {"#"};
  for (int i = 0; i < model.dof(); ++i) {
    const Joint& joint = dof_joint(model, i);
    header.push_back(fmt::format("{} ({})", joint.name, units.joint_unit(joint)));
  }
  header.push_back("status");
  header.push_back(fmt::format("position error ({})", units.length_name()));
  table.add_row(std::move(header));
  for (size_t k = 0; k < result.solutions.size(); ++k) {
    const IkSolution& s = result.solutions[k];
    std::vector<std::string> row = {fmt::format("{}", k)};
    for (int i = 0; i < model.dof(); ++i) {
      const Joint& joint = dof_joint(model, i);
      row.push_back(fixed(units.joint_from_si(joint, s.q[i]), units.joint_decimals(joint, 4)));
    }
    row.push_back(ik_solution_status(model, s, units));
    row.push_back(scientific(units.length_from_si(s.position_error), 2));
    table.add_row(std::move(row));
  }
  fmt::print("{}", table.render());
  return exit_code_of(result);
}

int run_batch(const IkOptions& o, const RobotSetup& setup, const Units& units,
              const std::optional<Eigen::VectorXd>& seed) {
  const Model& model = setup.model;
  CsvInput input = open_csv_input(o.csv);
  // x, y, z alone: a position target; with qx, qy, qz, qw (as fk --csv writes): a pose.
  NumericCsvReader reader(*input.stream, {"x", "y", "z", "qx", "qy", "qz", "qw"}, 3,
                          {"status", "solution"});
  // One block at a time: read and check, solve on every thread (IkSolver, one solver per
  // thread), format on every thread, print in input order with the messages of its rows.
  std::vector<NumericRow> rows(batch_block_rows(input));
  std::size_t count = read_csv_block(reader, rows, input);  // a bad header throws before output
  std::string header = o.all ? "status,solution" : "status";
  for (const std::string& name : model.dof_names()) {
    header += ',';
    header += csv_cell(name);
  }
  print_line(header);
  const std::string empty_joints(static_cast<size_t>(model.dof()), ',');
  const std::string empty_cells = (o.all ? "," : "") + empty_joints;

  IkSolver& solver = *setup.ik;
  const BatchOptions options = batch_options(o.threads);
  const std::span<const double> seeds =
      seed ? std::span<const double>(seed->data(), static_cast<std::size_t>(seed->size()))
           : std::span<const double>();
  constexpr std::size_t kZeroQuaternion = static_cast<std::size_t>(-1);
  constexpr std::size_t kBadRow = static_cast<std::size_t>(-2);
  std::vector<std::size_t> slot(rows.size());  // target index of each row, or why it has none
  std::vector<IkTarget> targets;
  std::vector<IkResult> results;  // every solution (--all)
  std::vector<double> q_rows;     // else the preferred one, dof values a target
  std::vector<IkStatus> statuses;
  std::vector<std::string> lines;
  const std::size_t dof = static_cast<std::size_t>(model.dof());

  std::map<std::string, int> counts;
  long total = 0;
  bool bad = false, failed = false;
  BatchProgress progress(input, "ik");
  auto joint_cells = [&](const double* q, std::string& out) {
    for (int i = 0; i < model.dof(); ++i) {
      out += ',';
      out += csv_number(units.joint_from_si(dof_joint(model, i), q[i]));
    }
  };
  while (count > 0) {
    targets.clear();
    for (std::size_t k = 0; k < count; ++k) {
      const NumericRow& row = rows[k];
      if (!row.ok()) {
        slot[k] = kBadRow;
        continue;
      }
      IkTarget target = IkTarget::position(Eigen::Vector3d(units.length_to_si(row.values[0]),
                                                           units.length_to_si(row.values[1]),
                                                           units.length_to_si(row.values[2])));
      if (row.values.size() == 7) {
        const double norm =
            std::sqrt(row.values[3] * row.values[3] + row.values[4] * row.values[4] +
                      row.values[5] * row.values[5] + row.values[6] * row.values[6]);
        if (!(norm > 1e-12)) {
          slot[k] = kZeroQuaternion;
          continue;
        }
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.translation() = target.T_root_tip.translation();
        T.linear() = rotation_from_quaternion(row.values[3], row.values[4], row.values[5],
                                              row.values[6], "");
        target = IkTarget::pose(T);
      }
      slot[k] = targets.size();
      targets.push_back(target);
    }
    lines.resize(targets.size());
    statuses.resize(targets.size());
    if (o.all) {
      results.resize(targets.size());
      solver.solve(targets, results, options, seeds, true);
      for (std::size_t t = 0; t < targets.size(); ++t) statuses[t] = results[t].status;
    } else {
      // The preferred solution alone: the closed forms' batch lanes where they serve.
      q_rows.resize(targets.size() * dof);
      solver.solve(targets, q_rows, statuses, options, seeds);
    }
    parallel_for(
        targets.size(), options, kFormatGrain, [&](std::size_t begin, std::size_t end, int) {
          for (std::size_t t = begin; t < end; ++t) {
            std::string& line = lines[t];
            line.clear();
            const std::string_view status = to_string(statuses[t]);
            const bool ok = statuses[t] == IkStatus::solved || statuses[t] == IkStatus::singular;
            if (!ok) {
              line.append(status).append(empty_cells).append("\n");
            } else if (!o.all) {
              line.append(status);
              joint_cells(&q_rows[t * dof], line);
              line += '\n';
            } else {
              int index = 0;
              for (const IkSolution& s : results[t].solutions) {
                if (!s.valid) continue;
                fmt::format_to(std::back_inserter(line), "{},{}", status, index++);
                joint_cells(s.q.data(), line);
                line += '\n';
              }
            }
          }
        });
    for (std::size_t k = 0; k < count; ++k) {
      ++total;
      if (slot[k] == kBadRow || slot[k] == kZeroQuaternion) {
        bad = true;
        ++counts["invalid_input"];
        print_line("invalid_input" + empty_cells);
        note(slot[k] == kBadRow
                 ? fmt::format("{}: {}", input.name, rows[k].error)
                 : fmt::format("{}: line {}: expected a non-zero quaternion qx, qy, qz, qw",
                               input.name, rows[k].line));
        continue;
      }
      const IkStatus status = statuses[slot[k]];
      ++counts[std::string(to_string(status))];
      if (status != IkStatus::solved && status != IkStatus::singular) {
        if (status == IkStatus::invalid_input)
          bad = true;
        else
          failed = true;
      }
      std::fwrite(lines[slot[k]].data(), 1, lines[slot[k]].size(), stdout);
    }
    progress.update(total);
    if (count < rows.size()) break;
    count = read_csv_block(reader, rows, input);
  }
  progress.finish();
  if (bad || failed) {
    std::string summary;
    for (const auto& [status, n] : counts) summary += fmt::format(", {} {}", n, status);
    note(fmt::format("{}: {} row{}:{}", input.name, total, total == 1 ? "" : "s",
                     summary.substr(1)));
  }
  return bad ? kExitBadInput : (failed ? kExitNoSolution : kExitOk);
}

int run_ik(const IkOptions& o) {
  const Units units = o.common.units.resolve();
  const RobotSetup setup = make_robot_setup(o.common.robot, units);
  if (!setup.has_ik()) {
    throw Error(fmt::format("ik: no IK solver for model '{}' (tool frame '{}'): no joint moves it",
                            setup.model.name(),
                            setup.model.frames()[static_cast<size_t>(setup.tool_frame)].name));
  }
  const std::optional<Eigen::VectorXd> seed = parse_seed(o, setup.model, units);
  if (!o.csv.empty()) return run_batch(o, setup, units, seed);
  return run_single(o, setup, units, seed);
}

}  // namespace

Subcommand add_ik_command(CLI::App& parent) {
  auto o = std::make_shared<IkOptions>();
  CLI::App* app = parent.add_subcommand(
      "ik", "Inverse kinematics: joint values that put the tool at a position or pose");
  auto* target = app->add_option("target", o->target,
                                 "target position X Y Z of the tool frame in the root frame, in "
                                 "--length units, optionally followed by an orientation as a "
                                 "quaternion QX QY QZ QW")
                     ->type_name("X Y Z [QX QY QZ QW]");
  app->add_option("--rpy", o->rpy,
                  "target orientation as roll pitch yaw (fixed axes x, y, z, in --angle units)")
      ->type_name("R P Y")
      ->expected(3)
      ->allow_extra_args(false);  // exactly three: the target may follow
  app->add_flag(
      "--all", o->all,
      "print every solution with its validity and position error (preferred first; the numerical "
      "solver then collects the distinct solutions)");
  app->add_option("--seed", o->seed,
                  "joint values to prefer, in q order and display units: free joints take them and "
                  "solutions are ordered by distance to them. Takes every value that follows: "
                  "write it after X Y Z, or as --seed=a,b,c")
      ->type_name("Q...")
      ->delimiter(',');
  auto* csv = app->add_option("--csv", o->csv,
                              "batch: one target per row from FILE ('-': stdin), CSV out (see "
                              "below)");
  csv->type_name("FILE");
  add_threads_option(*app, o->threads);
  add_common_options(*app, o->common);
  add_lock_option(*app, o->common.robot);
  csv->excludes(target);
  csv->excludes(app->get_option("--json"));
  app->footer(
      "Solvers (picked from the model; --solver auto|analytic|numeric forces one): closed form "
      "for\n"
      "spherical RRP arms (position; a pose target keeps the solutions whose orientation "
      "matches);\n"
      "analytic for 6R arms with a spherical wrist (with axes 2, 3 parallel or axes 1, 2 meeting)\n"
      "or three parallel axes, or one of those read from the tip (a Panda with --lock\n"
      "panda_joint7=...; pose targets: every branch and every +-2 pi copy within the\n"
      "limits, docs/ik.md); numerical "
      "(Levenberg-Marquardt\n"
      "inside the joint limits, seeded restarts, deterministic) for every other chain and target.\n"
      "--all lists every solution: a closed form's, or the distinct ones the numerical solver "
      "finds\n"
      "within its budget. `armkin info` names the solver, or why a 6R arm has no closed form.\n"
      "--lock JOINT=VALUE (repeatable) holds a joint at VALUE (display units, within its limits):\n"
      "IK solves the other joints, every solution keeps VALUE; a 7-DoF SRS arm (iiwa) with one\n"
      "joint locked is solved in closed form, e.g. --lock iiwa_joint_3=20 --all.\n"
      "Status: solved; singular (solved, but a joint is free: it takes the seed value or 0);\n"
      "unreachable (the message says by how much); outside_limits (reachable only outside the\n"
      "joint limits); not_converged (the numerical solver's budget ran out). Text output prints "
      "the status, the message and the\n"
      "preferred solution (--all: every solution with its validity and position error).\n"
      "--json keys: status, message, target, solutions (preferred first; every one with --all:\n"
      "joints, q, valid, position_error), distance_outside, model, frame, relative_to, solver,\n"
      "units.\n"
      "Batch (--csv FILE): writes a header and one row per input row: status then one column\n"
      "per joint (--all: status, solution index, joints; one row per valid solution). The first\n"
      "row may be a header naming x, y, z and optionally qx, qy, qz, qw in any order (a pose\n"
      "target, as fk --csv writes it; its status column is ignored; any other name is an\n"
      "error); without one a row has 3 cells (x, y, z) or 7 (x, y, z, qx, qy, qz, qw). Blank lines "
      "and lines starting with # are skipped. A bad row\n"
      "gets status invalid_input and a message on stderr naming its line and column; a target\n"
      "without solution gets its status; both have empty joint cells and the batch goes on.\n"
      "Exit 2 if any row was bad, else 1 if any target had no solution, else 0.\n" +
      batch_help_text() + help_footer());
  return {app, [o] { return run_ik(*o); }};
}

}  // namespace armkin::cli
