#include "common.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "armkin/error.hpp"
#include "armkin/io/csv.hpp"
#include "armkin/kinematics.hpp"
#include "output.hpp"

namespace armkin::cli {

std::string help_footer() {
  return "Units: lengths in mm and angles in deg unless --length m / --angle rad; they apply to\n"
         "every input (arguments, CSV cells, --param values) and every output. Revolute joint\n"
         "values are angles, prismatic joint values lengths.\n"
         "Exit codes: 0 success, 1 no solution (unreachable, outside_limits, not_converged),\n"
         "2 bad input or usage.";
}

void add_common_options(CLI::App& app, CommonOptions& options) {
  add_unit_options(app, options.units);
  add_robot_options(app, options.robot);
  app.add_flag("--json", options.json, "write JSON to stdout instead of text")->group("Output");
}

double parse_number_argument(const std::string& text, const std::string& what) {
  const std::optional<double> value = parse_csv_number(text);
  if (!value) throw Error(fmt::format("{}: {}", what, describe_bad_number(text)));
  return *value;
}

void require_movable_joints(const Model& model, std::string_view where) {
  if (model.dof() > 0) return;
  throw Error(
      fmt::format("{}: the chain of model '{}' from '{}' to '{}' has no movable joint "
                  "(fixed joints only), so it takes no joint values: pick a --tip below a "
                  "movable joint, or another --base (`armkin info` lists the frames)",
                  where, model.name(), model.frames().front().name, model.frames().back().name));
}

std::string joint_list_text(const Model& model, const Units& units) {
  std::string out;
  for (int i = 0; i < model.dof(); ++i) {
    const Joint& joint = dof_joint(model, i);
    if (i > 0) out += ", ";
    out += fmt::format("{} [{}]", joint.name, units.joint_unit(joint));
  }
  return out;
}

Eigen::VectorXd parse_joint_values(const Model& model, const std::vector<std::string>& values,
                                   const Units& units, const std::string& where) {
  require_movable_joints(model, where);
  if (static_cast<int>(values.size()) != model.dof()) {
    throw Error(fmt::format("{}: expected {} joint values for model '{}' ({}), got {}", where,
                            model.dof(), model.name(), joint_list_text(model, units),
                            values.size()));
  }
  Eigen::VectorXd q(model.dof());
  for (int i = 0; i < model.dof(); ++i) {
    const Joint& joint = dof_joint(model, i);
    const double value = parse_number_argument(values[static_cast<size_t>(i)],
                                               fmt::format("{}: joint '{}'", where, joint.name));
    q[i] = units.joint_to_si(joint, value);
  }
  return q;
}

int frame_option(const Model& model, const std::string& name, const std::string& option) {
  try {
    return model.frame_index(name);
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", option, e.what()));
  }
}

CsvInput open_csv_input(const std::string& path, std::string_view option) {
  const std::string where = option.empty() ? "" : fmt::format("{}: ", option);
  CsvInput input;
  if (path == "-") {
    input.name = "<stdin>";
    input.stream = &std::cin;
    return input;
  }
  input.name = path;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw Error(fmt::format("{}'{}' is a directory, expected a CSV file", where, path));
  }
  input.file = std::make_unique<std::ifstream>(path);
  if (!*input.file) {
    throw Error(
        fmt::format("{}cannot open '{}' for reading: {}", where, path, std::strerror(errno)));
  }
  input.stream = input.file.get();
  return input;
}

bool read_csv_row(NumericCsvReader& reader, NumericRow& row, const CsvInput& input) {
  try {
    return reader.next(row);
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", input.name, e.what()));
  }
}

bool check_limits_and_warn(const Model& model, const Eigen::VectorXd& q_si, const Units& units,
                           const std::string& where) {
  const auto violations = limit_violations(model, q_si);
  for (const LimitViolation& v : violations) {
    const Joint& joint = dof_joint(model, v.dof);
    const int d = units.joint_decimals(joint, 4);
    warn(fmt::format("{}joint '{}' = {} {} is outside its limits {}; computed anyway",
                     where.empty() ? "" : where + ": ", joint.name,
                     fixed(units.joint_from_si(joint, v.value), d), units.joint_unit(joint),
                     limits_text(joint, units)));
  }
  return violations.empty();
}

}  // namespace armkin::cli
