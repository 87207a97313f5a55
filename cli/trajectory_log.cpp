#include "trajectory_log.hpp"

#include <fmt/format.h>

#include <string_view>

#include "armkin/error.hpp"
#include "armkin/io/csv.hpp"
#include "common.hpp"

namespace armkin::cli {

TrajectoryLog TrajectoryLog::empty_for(const Model& model, std::string source) {
  TrajectoryLog log;
  log.name = std::move(source);
  log.joints = model.dof_names();
  const size_t dof = log.joints.size();
  log.q.resize(dof);
  log.qd.resize(dof);
  log.qdd.resize(dof);
  return log;
}

void TrajectoryLog::add(double time, const double* q_dof, const double* qd_dof,
                        const double* qdd_dof) {
  t.push_back(time);
  for (size_t i = 0; i < joints.size(); ++i) {
    q[i].push_back(q_dof[i]);
    qd[i].push_back(qd_dof[i]);
    qdd[i].push_back(qdd_dof[i]);
  }
}

TrajectoryLog read_trajectory_log(const std::string& path, const Model& model,
                                  std::size_t max_samples) {
  CsvInput input = open_csv_input(path, "");
  TrajectoryLog log = TrajectoryLog::empty_for(model, input.name);
  std::vector<std::string> columns = {"t"};
  for (const char* suffix : {"", "_vel", "_acc"}) {
    for (const std::string& name : log.joints) columns.push_back(name + suffix);
  }
  // A log of armkin simulate names the speeds qd_<joint>, the accelerations qdd_<joint>, and
  // adds tau_<joint>: it reads too.
  std::vector<std::string> aliases(1 + log.joints.size());
  std::vector<std::string> skipped = {"x", "y", "z", "qx", "qy", "qz", "qw", "status"};
  for (const char* prefix : {"qd_", "qdd_"}) {
    for (const std::string& name : log.joints) aliases.push_back(prefix + name);
  }
  for (const std::string& name : log.joints) skipped.push_back("tau_" + name);
  NumericCsvReader reader(*input.stream, columns, std::move(skipped));
  reader.set_aliases(std::move(aliases));
  const size_t dof = log.joints.size();
  NumericRow row;
  std::string without_values;  // the error of the last row with empty cells, until one follows
  bool first = true;           // the first data row, after the header
  while (read_csv_row(reader, row, input)) {
    if (first && !reader.has_header()) {
      throw Error(
          fmt::format("{}: line {}: expected a header naming the columns ({}, ...), as "
                      "armkin trajectory writes it",
                      input.name, row.line, fmt::join(columns, ",")));
    }
    first = false;
    if (!without_values.empty()) {
      throw Error(
          fmt::format("{}: {} (only the last row, the stop of a Cartesian trajectory, "
                      "may have empty cells)",
                      input.name, without_values));
    }
    if (!row.ok()) {
      if (std::string_view(row.error).ends_with("got an empty cell")) {
        without_values = row.error;
        ++log.rows_without_values;
        continue;
      }
      throw Error(fmt::format("{}: {}", input.name, row.error));
    }
    if (!log.t.empty() && row.values[0] < log.t.back()) {
      throw Error(
          fmt::format("{}: line {}: t = {} s comes before the previous sample's {} s: "
                      "expected the samples in time order",
                      input.name, row.line, row.values[0], log.t.back()));
    }
    if (log.size() >= max_samples) {
      throw Error(
          fmt::format("{}: line {}: more than {} samples, the most taken here: write the "
                      "trajectory with a lower --rate",
                      input.name, row.line, max_samples));
    }
    log.add(row.values[0], &row.values[1], &row.values[1 + dof], &row.values[1 + 2 * dof]);
  }
  if (log.t.empty()) {
    throw Error(
        reader.has_header()
            ? fmt::format("{}: no samples: the header is followed by no row of values", input.name)
            : fmt::format("{}: no samples: expected a header ({}, ...) and rows, as "
                          "armkin trajectory writes them",
                          input.name, fmt::join(columns, ",")));
  }
  return log;
}

}  // namespace armkin::cli
