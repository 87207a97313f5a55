// armkin table: the seed homework's two tables (Question 1 FK, Question 2 IK), recomputed.
#include <fmt/format.h>

#include <array>
#include <memory>
#include <numbers>

#include "armkin/data.hpp"
#include "armkin/error.hpp"
#include "armkin/kinematics.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "output.hpp"

namespace armkin::cli {

namespace {

struct TableOptions {
  CommonOptions common;
};

// The seed's inputs, in its units: Question 1 configurations (deg, deg, mm) and Question 2 points
// (mm).
constexpr std::array<std::array<double, 3>, 3> kSeedConfigurations = {{
    {130.0, 10.0, 20.0},
    {30.0, 50.0, 80.0},
    {90.0, 20.0, 250.0},
}};
constexpr std::array<std::array<double, 3>, 3> kSeedPoints = {{
    {68.4, 12.0, 703.9},
    {298.5, -250.5, 535.0},
    {184.9, 139.3, 86.3},
}};

struct IkColumn {
  std::string label;
  Eigen::Vector3d target;  // m
  IkResult result;
  Eigen::Vector3d fk = Eigen::Vector3d::Zero();  // m, FK of the preferred solution
  double residual = 0.0;                         // m
};

void check_model(const RobotSetup& setup) {
  const Model& m = setup.model;
  const bool rrp_like = m.dof() == 3 && dof_joint(m, 0).type == JointType::revolute &&
                        dof_joint(m, 1).type == JointType::revolute &&
                        dof_joint(m, 2).type == JointType::prismatic;
  if (!rrp_like || !setup.has_ik()) {
    throw Error(
        fmt::format("table: the seed's tables need a spherical RRP arm (revolute, "
                    "revolute, prismatic, with a closed-form IK); model '{}' is not one",
                    m.name()));
  }
}

std::string overrides_line(const RobotSetup& setup, const Units& units) {
  if (setup.overrides.empty())
    return "parameters: the defaults (the seed's L1 = 310 mm, L2 = 300 mm)";
  std::string out = "parameters overridden by --param:";
  for (size_t i = 0; i < setup.overrides.size(); ++i) {
    const ParameterOverride& o = setup.overrides[i];
    const std::string unit(units.parameter_unit(o.parameter));
    out +=
        fmt::format("{} {} = {}{} (default {}{})", i == 0 ? "" : ",", o.parameter.name,
                    fmt::format("{:.10g}", units.parameter_from_si(o.parameter, o.parameter.value)),
                    unit.empty() ? "" : " " + unit,
                    fmt::format("{:.10g}", units.parameter_from_si(o.parameter, o.default_si)),
                    unit.empty() ? "" : " " + unit);
  }
  return out + "; the seed's printed values assume the defaults";
}

int run_table(const TableOptions& o) {
  const Units units = o.common.units.resolve();
  const RobotSetup setup = make_robot_setup(o.common.robot, units);
  check_model(setup);
  const Model& model = setup.model;
  Data data(model);
  const auto position_of = [&](const Eigen::VectorXd& q) {
    forward_kinematics(model, data, q);
    return Eigen::Vector3d(data.T_root_frame[static_cast<size_t>(setup.tool_frame)].translation());
  };

  // Question 1: FK of the seed's configurations.
  std::vector<Eigen::VectorXd> q1;
  std::vector<Eigen::Vector3d> p1;
  for (const auto& c : kSeedConfigurations) {
    Eigen::VectorXd q(3);
    q << c[0] * std::numbers::pi / 180.0, c[1] * std::numbers::pi / 180.0, c[2] * 1e-3;
    q1.push_back(q);
    p1.push_back(position_of(q));
  }

  // Question 2: IK of the seed's points, then of Question 1's positions; FK of every answer.
  std::vector<IkColumn> q2;
  for (size_t i = 0; i < kSeedPoints.size(); ++i) {
    const auto& p = kSeedPoints[i];
    q2.push_back({fmt::format("point {}", i + 1), Eigen::Vector3d(p[0], p[1], p[2]) * 1e-3, {}});
  }
  for (size_t i = 0; i < p1.size(); ++i)
    q2.push_back({fmt::format("Q1 config {}", i + 1), p1[i], {}});
  bool all_ok = true;
  for (IkColumn& column : q2) {
    column.result = setup.solve_ik(column.target);
    if (!column.result.ok()) {
      all_ok = false;
      continue;
    }
    column.fk = position_of(column.result.solutions.front().q);
    column.residual = (column.fk - column.target).norm();
  }
  const int exit_code = all_ok ? kExitOk : kExitNoSolution;
  const auto L = [&](double metres) { return units.length_from_si(metres); };

  if (o.common.json) {
    Json out = Json::object();
    out["model"] = model.name();
    Json overrides = Json::array();
    for (const ParameterOverride& ov : setup.overrides) {
      overrides.push_back(
          {{"name", ov.parameter.name},
           {"value", json_number(units.parameter_from_si(ov.parameter, ov.parameter.value))},
           {"default", json_number(units.parameter_from_si(ov.parameter, ov.default_si))}});
    }
    out["overrides"] = std::move(overrides);
    Json question1 = Json::array();
    for (size_t i = 0; i < q1.size(); ++i) {
      question1.push_back(
          {{"joints", joints_json(model, q1[i], units)},
           {"position",
            {json_number(L(p1[i].x())), json_number(L(p1[i].y())), json_number(L(p1[i].z()))}}});
    }
    out["question1"] = std::move(question1);
    Json question2 = Json::array();
    for (const IkColumn& c : q2) {
      Json entry = Json::object();
      entry["label"] = c.label;
      entry["target"] = {json_number(L(c.target.x())), json_number(L(c.target.y())),
                         json_number(L(c.target.z()))};
      entry["status"] = std::string(to_string(c.result.status));
      entry["message"] = c.result.message;
      if (c.result.ok()) {
        entry["joints"] = joints_json(model, c.result.solutions.front().q, units);
        entry["fk"] = {json_number(L(c.fk.x())), json_number(L(c.fk.y())),
                       json_number(L(c.fk.z()))};
        entry["residual"] = json_number(L(c.residual));
      } else {
        entry["joints"] = nullptr;
        entry["fk"] = nullptr;
        entry["residual"] = nullptr;
      }
      question2.push_back(std::move(entry));
    }
    out["question2"] = std::move(question2);
    out["units"] = units.to_json();
    print_line(out.dump(2));
    return exit_code;
  }

  const std::string Lname(units.length_name());
  const std::string Aname(units.angle_name());
  const int xyz = units.length_decimals(4);
  print_line(fmt::format("The seed homework's tables, recomputed ({})", setup.description));
  print_line(overrides_line(setup, units));
  print_line("");
  print_line("Question 1: forward kinematics (tool position in the base frame)");
  TextTable t1;
  t1.add_row({"", "config 1", "config 2", "config 3"});
  for (int j = 0; j < 3; ++j) {
    const Joint& joint = dof_joint(model, j);
    std::vector<std::string> row = {fmt::format("{} ({})", joint.name, units.joint_unit(joint))};
    for (const auto& q : q1) {
      row.push_back(fixed(units.joint_from_si(joint, q[j]), units.joint_decimals(joint, 3)));
    }
    t1.add_row(std::move(row));
  }
  for (int k = 0; k < 3; ++k) {
    std::vector<std::string> row = {fmt::format("{} ({})", "XYZ"[k], Lname)};
    for (const auto& p : p1) row.push_back(fixed(L(p[k]), xyz));
    t1.add_row(std::move(row));
  }
  fmt::print("{}", t1.render(3));
  print_line("");
  print_line(
      "Question 2: inverse kinematics (the seed's three points, then Question 1's positions)");
  TextTable t2;
  std::vector<std::string> head = {""};
  for (const IkColumn& c : q2) head.push_back(c.label);
  t2.add_row(std::move(head));
  for (int j = 0; j < 3; ++j) {
    const Joint& joint = dof_joint(model, j);
    std::vector<std::string> row = {fmt::format("{} ({})", joint.name, units.joint_unit(joint))};
    for (const IkColumn& c : q2) {
      row.push_back(c.result.ok()
                        ? fixed(units.joint_from_si(joint, c.result.solutions.front().q[j]),
                                units.joint_decimals(joint, 3))
                        : "-");
    }
    t2.add_row(std::move(row));
  }
  for (int k = 0; k < 3; ++k) {
    std::vector<std::string> row = {fmt::format("{} ({})", "XYZ"[k], Lname)};
    for (const IkColumn& c : q2) row.push_back(fixed(L(c.target[k]), xyz));
    t2.add_row(std::move(row));
  }
  for (int k = 0; k < 3; ++k) {
    std::vector<std::string> row = {fmt::format("FK {} ({})", "XYZ"[k], Lname)};
    for (const IkColumn& c : q2) row.push_back(c.result.ok() ? fixed(L(c.fk[k]), xyz) : "-");
    t2.add_row(std::move(row));
  }
  std::vector<std::string> residual = {fmt::format("|FK(IK(p)) - p| ({})", Lname)};
  for (const IkColumn& c : q2)
    residual.push_back(c.result.ok() ? scientific(L(c.residual), 2) : "-");
  t2.add_row(std::move(residual));
  std::vector<std::string> status = {"status"};
  for (const IkColumn& c : q2) status.push_back(std::string(to_string(c.result.status)));
  t2.add_row(std::move(status));
  fmt::print("{}", t2.render(3));
  for (const IkColumn& c : q2) {
    if (!c.result.message.empty()) print_line(fmt::format("{}: {}", c.label, c.result.message));
  }
  return exit_code;
}

}  // namespace

Subcommand add_table_command(CLI::App& parent) {
  auto o = std::make_shared<TableOptions>();
  CLI::App* app = parent.add_subcommand(
      "table", "The seed homework's two tables, recomputed (FK of Question 1, IK of Question 2)");
  add_common_options(*app, o->common);
  app->footer(
      "Question 1: the tool position for the seed's three configurations. Question 2: IK of the\n"
      "seed's three points and of Question 1's positions, FK of each answer and the residual\n"
      "|FK(IK(p)) - p|. --param overrides are applied (and named in a header line). --json\n"
      "writes both tables as arrays (question1, question2). Exit 1 when an IK of Question 2\n"
      "finds no solution (possible with --param).\n" +
      help_footer());
  return {app, [o] { return run_table(*o); }};
}

}  // namespace armkin::cli
