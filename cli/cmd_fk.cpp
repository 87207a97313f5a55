// armkin fk: forward kinematics of one configuration, every frame, or a CSV batch.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <iterator>
#include <memory>

#include "armkin/batch.hpp"
#include "armkin/data.hpp"
#include "armkin/error.hpp"
#include "armkin/io/csv.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/pose.hpp"
#include "batch_io.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "output.hpp"

namespace armkin::cli {

namespace {

struct FkOptions {
  CommonOptions common;
  std::vector<std::string> q;
  std::string from;
  std::string to;
  bool all_frames = false;
  std::string csv;
  int threads = 0;
};

/// Asks for every joint value on the terminal (the seed's parameter dialog); prompts on stderr.
Eigen::VectorXd prompt_joint_values(const Model& model, const Units& units) {
  fmt::print(stderr, "Joint values of model '{}' (Enter keeps the default in brackets):\n",
             model.name());
  Eigen::VectorXd q(model.dof());
  for (int i = 0; i < model.dof(); ++i) {
    const Joint& joint = dof_joint(model, i);
    const double default_si = std::clamp(0.0, joint.lower, joint.upper);
    const std::string default_text =
        fixed(units.joint_from_si(joint, default_si), units.joint_decimals(joint, 4));
    while (true) {
      fmt::print(stderr, "  {} ({}, {}, limits {}) [{}]: ", joint.name, to_string(joint.type),
                 units.joint_unit(joint), limits_text(joint, units), default_text);
      std::fflush(stderr);
      std::string line;
      if (!std::getline(std::cin, line)) {
        fmt::print(stderr, "\n");
        throw Error(
            fmt::format("fk: input ended before a value for joint '{}' was given", joint.name));
      }
      if (line.find_first_not_of(" \t\r") == std::string::npos) {
        q[i] = default_si;
        break;
      }
      if (const auto value = parse_csv_number(line)) {
        q[i] = units.joint_to_si(joint, *value);
        break;
      }
      fmt::print(stderr, "  {}; try again\n", describe_bad_number(line));
    }
  }
  return q;
}

Json frame_pose_json(const Model& model, const Data& data, int from, int to, const Units& units) {
  Json out = Json::object();
  out["frame"] = model.frames()[static_cast<size_t>(to)].name;
  out["relative_to"] = model.frames()[static_cast<size_t>(from)].name;
  add_pose_json(out, relative_pose(data, from, to), units);
  return out;
}

Json violations_json(const Model& model, const Eigen::VectorXd& q, const Units& units) {
  Json out = Json::array();
  for (const LimitViolation& v : limit_violations(model, q)) {
    const Joint& joint = dof_joint(model, v.dof);
    out.push_back({{"joint", joint.name},
                   {"value", json_number(units.joint_from_si(joint, v.value))},
                   {"limits", limits_json(joint, units)}});
  }
  return out;
}

int run_single(const FkOptions& o, const RobotSetup& setup, const Units& units, int from, int to) {
  const Model& model = setup.model;
  Eigen::VectorXd q;
  require_movable_joints(model, "fk");
  if (!o.q.empty()) {
    q = parse_joint_values(model, o.q, units, "fk");
  } else if (isatty(STDIN_FILENO)) {
    q = prompt_joint_values(model, units);
  } else {
    throw Error(
        fmt::format("fk: no joint values: expected {} values ({}) as arguments, or "
                    "--csv FILE (run `armkin fk --help`)",
                    model.dof(), joint_list_text(model, units)));
  }
  const bool within = check_limits_and_warn(model, q, units, "");
  Data data(model);
  forward_kinematics(model, data, q);
  const std::string& from_name = model.frames()[static_cast<size_t>(from)].name;

  if (o.common.json) {
    Json out = Json::object();
    out["model"] = model.name();
    if (o.all_frames) {
      out["relative_to"] = from_name;
      Json frames = Json::array();
      for (int f = 0; f < static_cast<int>(model.frames().size()); ++f) {
        Json entry = frame_pose_json(model, data, from, f, units);
        const int parent = model.frames()[static_cast<size_t>(f)].parent_frame;
        entry["parent"] =
            parent < 0 ? Json(nullptr) : Json(model.frames()[static_cast<size_t>(parent)].name);
        frames.push_back(std::move(entry));
      }
      out["frames"] = std::move(frames);
    } else {
      out["frame"] = model.frames()[static_cast<size_t>(to)].name;
      out["relative_to"] = from_name;
      add_pose_json(out, relative_pose(data, from, to), units);
    }
    out["joints"] = joints_json(model, q, units);
    out["within_limits"] = within;
    out["limit_violations"] = violations_json(model, q, units);
    out["units"] = units.to_json();
    print_line(out.dump(2));
    return kExitOk;
  }

  const std::string joints = joints_text(model, q, units) + (within ? "" : "  (outside limits)");
  if (o.all_frames) {
    print_line(
        fmt::format("poses of every frame in frame '{}' (model {})", from_name, model.name()));
    print_line(fmt::format("joints: {}", joints));
    TextTable table;
    table.align_left(1);
    const auto L = units.length_name();
    const auto A = units.angle_name();
    table.add_row({"frame", "parent", fmt::format("x ({})", L), fmt::format("y ({})", L),
                   fmt::format("z ({})", L), fmt::format("roll ({})", A),
                   fmt::format("pitch ({})", A), fmt::format("yaw ({})", A)});
    const int ld = units.length_decimals(4);
    const int ad = units.angle_decimals(4);
    for (int f = 0; f < static_cast<int>(model.frames().size()); ++f) {
      const Frame& frame = model.frames()[static_cast<size_t>(f)];
      const Eigen::Isometry3d T = relative_pose(data, from, f);
      const Eigen::Vector3d rpy = rpy_from_rotation(T.linear());
      const Eigen::Vector3d p = T.translation();
      table.add_row(
          {frame.name,
           frame.parent_frame < 0 ? "-"
                                  : model.frames()[static_cast<size_t>(frame.parent_frame)].name,
           fixed(units.length_from_si(p.x()), ld), fixed(units.length_from_si(p.y()), ld),
           fixed(units.length_from_si(p.z()), ld), fixed(units.angle_from_si(rpy.x()), ad),
           fixed(units.angle_from_si(rpy.y()), ad), fixed(units.angle_from_si(rpy.z()), ad)});
    }
    fmt::print("{}", table.render());
    return kExitOk;
  }
  print_line(fmt::format("pose of frame '{}' in frame '{}' (model {})",
                         model.frames()[static_cast<size_t>(to)].name, from_name, model.name()));
  print_line(fmt::format("joints: {}", joints));
  fmt::print("{}", pose_text(relative_pose(data, from, to), units));
  return kExitOk;
}

int run_batch(const FkOptions& o, const RobotSetup& setup, const Units& units, int from, int to) {
  const Model& model = setup.model;
  const std::size_t dof = static_cast<std::size_t>(model.dof());
  CsvInput input = open_csv_input(o.csv);
  NumericCsvReader reader(*input.stream, model.dof_names(), {"status", "solution"});
  const BatchOptions options = batch_options(o.threads);
  // One block at a time: read, convert, FK on every thread (fk_batch), format on every thread,
  // print in input order with the messages of its rows.
  std::vector<NumericRow> rows(batch_block_rows(input));
  std::vector<double> q_block;    // the good rows' q, SI, row-major
  std::vector<std::size_t> good;  // their index in the block
  std::vector<Eigen::Isometry3d> poses;
  std::vector<std::string> lines(rows.size());
  std::vector<char> within(rows.size());
  std::size_t count = read_csv_block(reader, rows, input);  // a bad header throws before output
  print_line("x,y,z,qx,qy,qz,qw,status");
  BatchProgress progress(input, "fk");
  long total = 0;
  int bad = 0, outside = 0;
  while (count > 0) {
    q_block.clear();
    good.clear();
    for (std::size_t k = 0; k < count; ++k) {
      if (!rows[k].ok()) continue;
      good.push_back(k);
      for (std::size_t i = 0; i < dof; ++i) {
        q_block.push_back(
            units.joint_to_si(dof_joint(model, static_cast<int>(i)), rows[k].values[i]));
      }
    }
    poses.resize(good.size());
    fk_batch(model, to, q_block, poses, options, from);
    parallel_for(good.size(), options, kFormatGrain, [&](std::size_t begin, std::size_t end, int) {
      for (std::size_t g = begin; g < end; ++g) {
        const Eigen::Map<const Eigen::VectorXd> q(q_block.data() + g * dof,
                                                  static_cast<Eigen::Index>(dof));
        const bool in_limits = within_limits(model, q);
        within[good[g]] = in_limits;
        const Eigen::Isometry3d& T = poses[g];
        const Eigen::Vector3d p = T.translation();
        const Eigen::Quaterniond quat = quaternion_from_rotation(T.linear());
        std::string& line = lines[good[g]];
        line.clear();
        fmt::format_to(
            std::back_inserter(line), "{},{},{},{},{},{},{},{}\n",
            csv_number(units.length_from_si(p.x())), csv_number(units.length_from_si(p.y())),
            csv_number(units.length_from_si(p.z())), csv_number(quat.x()), csv_number(quat.y()),
            csv_number(quat.z()), csv_number(quat.w()), in_limits ? "ok" : "outside_limits");
      }
    });
    // In input order: a bad row's line, then its message; a row outside the limits: its
    // warnings, then its line (as one row at a time would print them).
    std::size_t g = 0;
    for (std::size_t k = 0; k < count; ++k) {
      ++total;
      if (!rows[k].ok()) {
        ++bad;
        print_line(",,,,,,,invalid_input");
        note(fmt::format("{}: {}", input.name, rows[k].error));
        continue;
      }
      if (!within[k]) {
        ++outside;
        const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(q_block.data() + g * dof,
                                                                    static_cast<Eigen::Index>(dof));
        check_limits_and_warn(model, q, units,
                              fmt::format("{}: line {}", input.name, rows[k].line));
      }
      ++g;
      std::fwrite(lines[k].data(), 1, lines[k].size(), stdout);
    }
    progress.update(total);
    if (count < rows.size()) break;
    count = read_csv_block(reader, rows, input);
  }
  progress.finish();
  const long rows_total = total;
  if (bad > 0 || outside > 0) {
    note(fmt::format("{}: {} row{}: {} ok, {} outside_limits (computed anyway), {} invalid_input",
                     input.name, rows_total, rows_total == 1 ? "" : "s", rows_total - bad - outside,
                     outside, bad));
  }
  return bad > 0 ? kExitBadInput : kExitOk;
}

int run_fk(const FkOptions& o) {
  const Units units = o.common.units.resolve();
  const RobotSetup setup = make_robot_setup(o.common.robot, units);
  const int from = o.from.empty() ? 0 : frame_option(setup.model, o.from, "--from");
  const int to = o.to.empty() ? setup.tool_frame : frame_option(setup.model, o.to, "--to");
  if (!o.csv.empty()) return run_batch(o, setup, units, from, to);
  return run_single(o, setup, units, from, to);
}

}  // namespace

Subcommand add_fk_command(CLI::App& parent) {
  auto o = std::make_shared<FkOptions>();
  CLI::App* app = parent.add_subcommand(
      "fk", "Forward kinematics: the pose of the tool (or any frame) for given joint values");
  app->add_option("q", o->q,
                  "joint values in q order (`armkin info` lists the joints): revolute in --angle "
                  "units, prismatic in --length units. None given on a terminal: fk asks for each")
      ->type_name("");
  app->add_option("--from", o->from, "frame the pose is expressed in (default: the root frame)")
      ->type_name("FRAME");
  app->add_option("--to", o->to, "frame whose pose is computed (default: the tool frame)")
      ->type_name("FRAME");
  auto* all = app->add_flag("--all-frames", o->all_frames,
                            "print the pose of every frame (in the --from frame)");
  auto* csv = app->add_option("--csv", o->csv,
                              "batch: one configuration per row from FILE ('-': stdin), CSV out "
                              "(see below)");
  csv->type_name("FILE");
  add_threads_option(*app, o->threads);
  add_common_options(*app, o->common);
  csv->excludes(all);
  csv->excludes(app->get_option("q"));
  csv->excludes(app->get_option("--json"));
  app->footer(
      "Output: the pose of --to in --from: position, rotation matrix, roll-pitch-yaw (R = Rz(yaw)\n"
      "Ry(pitch) Rx(roll), fixed axes) and quaternion (x y z w, w >= 0). --json keys: frame,\n"
      "relative_to, position, rotation (3x3, row-major), rpy, quaternion, joints, within_limits,\n"
      "limit_violations, units. Joint values outside their limits are computed anyway, with a\n"
      "warning on stderr and within_limits false.\n"
      "Batch (--csv FILE): writes a header and one row per input row: x,y,z,qx,qy,qz,qw,status\n"
      "(status ok, outside_limits or invalid_input). The first row may be a header naming the\n"
      "joint columns in any order (status and solution columns, as ik --csv writes them, are\n"
      "ignored; any other name is an error); without one the cells are the joints in q order.\n"
      "Blank lines and lines starting with # are skipped. A bad row (wrong cell count, a cell\n"
      "that is empty, not a number or not finite) gets status invalid_input with empty cells and\n"
      "a message on stderr naming its line and column; the batch goes on and exits 2.\n" +
      batch_help_text() + help_footer());
  return {app, [o] { return run_fk(*o); }};
}

}  // namespace armkin::cli
