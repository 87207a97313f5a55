#pragma once
// The waypoints of armkin trajectory from --to, --via and --csv: joint rows, tool poses (lines or
// arcs through a via point).
#include <CLI/CLI.hpp>
#include <istream>
#include <string>
#include <vector>

#include "armkin/io/csv.hpp"
#include "armkin/motion/cartesian_path.hpp"
#include "units.hpp"

namespace armkin::cli {

/// Splits "1,2,3" into its cells.
std::vector<std::string> split_commas(const std::string& text);

/// For each --to (values `to_values`), the index of the --via given just before it (-1: none),
/// from the command line's `order` of options. Throws Error for a --via without a --to after it,
/// two in a row, or an option with several values.
std::vector<int> vias_of_to(const std::vector<CLI::Option*>& order, const CLI::Option* to,
                            const CLI::Option* via, const std::vector<std::string>& to_values,
                            const std::vector<std::string>& via_values);

/// The numbers of one --to value under `columns` (the first `required` of them needed).
std::vector<double> to_row(const std::string& text, const std::vector<std::string>& columns,
                           size_t required);

/// The rows of numbers of a CSV `in` (named `name`) under `columns`, the first `required` needed,
/// `ignored` columns (and status, solution) skipped, with each row's line number; a bad row
/// throws Error naming the input and the line.
std::vector<NumericRow> csv_rows(std::istream& in, const std::string& name,
                                 const std::vector<std::string>& columns, size_t required,
                                 std::vector<std::string> ignored);

/// The --cartesian waypoints (m): each --to pose X,Y,Z[,QX,QY,QZ,QW] (display units), an arc
/// through the point of its --via (`via_of_to`, from vias_of_to) or a line; then each row of the
/// CSV `csv` (a path, "-" for stdin; "" for none) under x,y,z[,qx,qy,qz,qw], an arc where its
/// via_x, via_y, via_z cells are filled, a line where they are empty. Sets position_only when a
/// pose has 3 values. Throws Error naming the option, the file and line, or the pose.
std::vector<CartesianWaypoint> cartesian_waypoints(const std::vector<std::string>& to,
                                                   const std::vector<std::string>& via,
                                                   const std::vector<int>& via_of_to,
                                                   const std::string& csv, const Units& units,
                                                   bool& position_only);

}  // namespace armkin::cli
