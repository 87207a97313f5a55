// The waypoints of armkin trajectory from --to, --via and --csv: joint rows, tool poses, arcs.
#include "trajectory_input.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iterator>
#include <map>
#include <optional>
#include <sstream>

#include "armkin/error.hpp"
#include "common.hpp"

namespace armkin::cli {

namespace {

const std::vector<std::string> kPoseColumns = {"x", "y", "z", "qx", "qy", "qz", "qw"};
const std::vector<std::string> kViaColumns = {"via_x", "via_y", "via_z"};

/// The tool pose of a row x,y,z[,qx,qy,qz,qw] (display units; pose `index` in messages); sets
/// position_only for a row of 3.
Eigen::Isometry3d pose_of_row(const std::vector<double>& row, const Units& units, size_t index,
                              bool& position_only) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(units.length_to_si(row[0]), units.length_to_si(row[1]),
                                    units.length_to_si(row[2]));
  if (row.size() == 7) {
    const Eigen::Quaterniond r(row[6], row[3], row[4], row[5]);
    if (!(r.norm() > 1e-12) || !std::isfinite(r.norm())) {
      throw Error(
          fmt::format("trajectory: pose {}: expected a non-zero quaternion qx, qy, qz, "
                      "qw, got ({}, {}, {}, {})",
                      index, row[3], row[4], row[5], row[6]));
    }
    T.linear() = r.normalized().toRotationMatrix();
  } else {
    position_only = true;
  }
  return T;
}

/// The point of --via `text` (X,Y,Z in length units), in m.
Eigen::Vector3d via_point(const std::string& text, const Units& units) {
  const std::vector<std::string> cells = split_commas(text);
  if (cells.size() != 3) {
    throw Error(fmt::format("trajectory: --via {}: expected 3 values (x, y, z), got {}", text,
                            cells.size()));
  }
  Eigen::Vector3d p;
  for (int c = 0; c < 3; ++c) {
    p[c] = units.length_to_si(parse_number_argument(
        cells[static_cast<size_t>(c)],
        fmt::format("trajectory: --via {}: {}", text, kViaColumns[static_cast<size_t>(c)])));
  }
  return p;
}

/// The via points of a --cartesian CSV `text` (named `name`), m, by line number: the rows whose
/// via_x, via_y, via_z cells are filled (arcs; empty cells: a line). None without those columns.
std::map<int, Eigen::Vector3d> csv_vias(const std::string& text, const std::string& name,
                                        const Units& units) {
  std::istringstream in(text);
  CsvReader reader(in);
  CsvRecord record;
  std::map<int, Eigen::Vector3d> vias;
  if (!reader.next(record) || !is_csv_header(record)) return vias;
  std::vector<int> cell(3, -1);
  for (size_t i = 0; i < record.cells.size(); ++i) {
    for (size_t c = 0; c < 3; ++c) {
      const std::string& h = record.cells[i];
      if (h.size() == kViaColumns[c].size() &&
          std::equal(h.begin(), h.end(), kViaColumns[c].begin(),
                     [](char a, char b) { return std::tolower(a) == std::tolower(b); })) {
        cell[c] = static_cast<int>(i);
      }
    }
  }
  const int named =
      static_cast<int>(std::count_if(cell.begin(), cell.end(), [](int i) { return i >= 0; }));
  if (named == 0) return vias;
  if (named < 3) {
    throw Error(
        fmt::format("trajectory: {}: line {}: expected the columns via_x, via_y, via_z "
                    "together (an arc's via point), got {} of them",
                    name, record.line, named));
  }
  while (reader.next(record)) {
    std::vector<std::string> cells;
    for (int i : cell) {
      cells.push_back(
          static_cast<size_t>(i) < record.cells.size() ? record.cells[static_cast<size_t>(i)] : "");
    }
    const auto filled =
        std::count_if(cells.begin(), cells.end(), [](const std::string& c) { return !c.empty(); });
    if (filled == 0) continue;
    if (filled < 3) {
      throw Error(
          fmt::format("trajectory: {}: line {}: expected via_x, via_y, via_z all filled "
                      "(an arc through that point) or all empty (a line)",
                      name, record.line));
    }
    Eigen::Vector3d p;
    for (size_t c = 0; c < 3; ++c) {
      const std::optional<double> v = parse_csv_number(cells[c]);
      if (!v) {
        throw Error(fmt::format("trajectory: {}: line {}, column '{}': {}", name, record.line,
                                kViaColumns[c], describe_bad_number(cells[c])));
      }
      p[static_cast<int>(c)] = units.length_to_si(*v);
    }
    vias[record.line] = p;
  }
  return vias;
}

}  // namespace

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> cells;
  size_t begin = 0;
  while (true) {
    const size_t comma = text.find(',', begin);
    cells.push_back(text.substr(begin, comma - begin));
    if (comma == std::string::npos) return cells;
    begin = comma + 1;
  }
}

std::vector<int> vias_of_to(const std::vector<CLI::Option*>& order, const CLI::Option* to,
                            const CLI::Option* via, const std::vector<std::string>& to_values,
                            const std::vector<std::string>& via_values) {
  std::vector<int> result;
  int pending = -1, vias = 0;
  for (const CLI::Option* option : order) {
    if (option == via) {
      if (pending >= 0) {
        throw Error(fmt::format(
            "trajectory: --via {} follows --via {}: expected one --via per --to",
            via_values[static_cast<size_t>(vias)], via_values[static_cast<size_t>(pending)]));
      }
      pending = vias++;
    } else if (option == to) {
      result.push_back(pending);
      pending = -1;
    }
  }
  if (pending >= 0) {
    throw Error(fmt::format(
        "trajectory: --via {}: expected a --to after it (the end of the arc through it)",
        via_values[static_cast<size_t>(pending)]));
  }
  if (!via_values.empty() &&
      (result.size() != to_values.size() || static_cast<size_t>(vias) != via_values.size())) {
    throw Error(
        "trajectory: with --via, expected one value per option (--via X,Y,Z --to X,Y,Z ...)");
  }
  return result;
}

std::vector<double> to_row(const std::string& text, const std::vector<std::string>& columns,
                           size_t required) {
  const std::vector<std::string> cells = split_commas(text);
  if (cells.size() != required && cells.size() != columns.size()) {
    throw Error(fmt::format("trajectory: --to {}: expected {} values ({}), got {}", text,
                            required == columns.size()
                                ? fmt::format("{}", required)
                                : fmt::format("{} or {}", required, columns.size()),
                            fmt::join(columns, ", "), cells.size()));
  }
  std::vector<double> row;
  for (size_t c = 0; c < cells.size(); ++c) {
    row.push_back(
        parse_number_argument(cells[c], fmt::format("trajectory: --to {}: {}", text, columns[c])));
  }
  return row;
}

std::vector<NumericRow> csv_rows(std::istream& in, const std::string& name,
                                 const std::vector<std::string>& columns, size_t required,
                                 std::vector<std::string> ignored) {
  CsvInput input;
  input.name = name;
  input.stream = &in;
  ignored.insert(ignored.end(), {"status", "solution"});
  NumericCsvReader reader(in, columns, required, ignored);
  std::vector<NumericRow> rows;
  NumericRow row;
  while (read_csv_row(reader, row, input)) {
    if (!row.ok()) throw Error(fmt::format("trajectory: {}: {}", name, row.error));
    rows.push_back(row);
  }
  return rows;
}

std::vector<CartesianWaypoint> cartesian_waypoints(const std::vector<std::string>& to,
                                                   const std::vector<std::string>& via,
                                                   const std::vector<int>& via_of_to,
                                                   const std::string& csv, const Units& units,
                                                   bool& position_only) {
  std::vector<CartesianWaypoint> waypoints;
  for (size_t i = 0; i < to.size(); ++i) {
    CartesianWaypoint w = CartesianWaypoint::line(
        pose_of_row(to_row(to[i], kPoseColumns, 3), units, waypoints.size(), position_only));
    const int v = i < via_of_to.size() ? via_of_to[i] : -1;
    if (v >= 0) {
      w.kind = CartesianSegment::arc;
      w.p_via_m = via_point(via[static_cast<size_t>(v)], units);
    }
    waypoints.push_back(w);
  }
  if (!csv.empty()) {
    // Read twice: the poses, then the via cells (empty for lines) by line.
    CsvInput input = open_csv_input(csv);
    const std::string text{std::istreambuf_iterator<char>(*input.stream),
                           std::istreambuf_iterator<char>()};
    std::istringstream in(text);
    const std::vector<NumericRow> rows = csv_rows(in, input.name, kPoseColumns, 3, kViaColumns);
    const std::map<int, Eigen::Vector3d> vias = csv_vias(text, input.name, units);
    for (const NumericRow& row : rows) {
      CartesianWaypoint w =
          CartesianWaypoint::line(pose_of_row(row.values, units, waypoints.size(), position_only));
      if (const auto it = vias.find(row.line); it != vias.end()) {
        w.kind = CartesianSegment::arc;
        w.p_via_m = it->second;
      }
      waypoints.push_back(w);
    }
  }
  return waypoints;
}

}  // namespace armkin::cli
