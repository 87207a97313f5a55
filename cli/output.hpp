#pragma once
// Text, JSON and CSV formatting shared by the subcommands. No value is ever printed as "nan":
// text shows non-finite values as "inf"/"-inf"/"undefined", JSON as null, CSV as an empty cell.
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "armkin/model.hpp"
#include "units.hpp"

namespace armkin::cli {

/// JSON with keys in insertion order (joint order stays q order).
using Json = nlohmann::ordered_json;

/// `value` with `decimals` decimals; "-0.000" is printed "0.000"; from 1e9 in magnitude in
/// scientific notation (message_number), never hundreds of digits.
std::string fixed(double value, int decimals);
/// `value` in scientific notation with `digits` digits after the point, e.g. "1.23e-13".
std::string scientific(double value, int digits);
/// Shortest text that reads back to the same double (CSV output); "" when not finite; -0 is "0".
std::string csv_number(double value);
/// A CSV cell, quoted when it holds a comma, a quote or outer blanks.
std::string csv_cell(std::string_view text);
/// A finite number as JSON (-0 as 0), null otherwise.
Json json_number(double value);

/// Writes a line to stdout.
void print_line(std::string_view text);
/// Writes "armkin: warning: <text>" to stderr.
void warn(std::string_view text);
/// Writes "armkin: <text>" to stderr.
void note(std::string_view text);
/// Shows "armkin: <text>" as a status line on stderr (a terminal), redrawn in place; warn() and
/// note() clear it before they write.
void set_status_line(std::string_view text);
/// Erases the status line, if one is shown.
void clear_status_line();

/// Columns of text: the first column left-aligned, the others right-aligned unless told.
class TextTable {
 public:
  /// Left-aligns `column` (numbers stay right-aligned in the others).
  void align_left(size_t column);
  /// Adds one row; rows may have fewer cells than the widest.
  void add_row(std::vector<std::string> cells);
  /// The table, one line per row, columns separated by at least `gap` blanks.
  std::string render(int gap = 2) const;

 private:
  std::vector<std::vector<std::string>> rows_;
  std::vector<size_t> left_ = {0};
};

/// A joint's limits in display units, e.g. "[-180.0000, 180.0000] deg" or "unlimited".
std::string limits_text(const Joint& joint, const Units& units, int decimals = 4);
/// A joint's limits as [lower, upper] in display units, null for an infinite bound.
Json limits_json(const Joint& joint, const Units& units);

/// The joint driving q[i].
const Joint& dof_joint(const Model& model, int i);
/// "theta1 = 130.0000 deg, theta2 = ..." for q in SI.
std::string joints_text(const Model& model, const Eigen::VectorXd& q_si, const Units& units,
                        int decimals = 4);
/// {"theta1": 130.0, ...} in display units, for q in SI.
Json joints_json(const Model& model, const Eigen::VectorXd& q_si, const Units& units);
/// q in display units as a JSON array.
Json q_json(const Model& model, const Eigen::VectorXd& q_si, const Units& units);

/// Adds the pose keys of fk --json to `out`: position (length units), rotation (3x3 row-major),
/// rpy (angle units), quaternion [x, y, z, w] with w >= 0.
void add_pose_json(Json& out, const Eigen::Isometry3d& T, const Units& units);
/// Multi-line text of a pose: position, rotation matrix, rpy and quaternion.
std::string pose_text(const Eigen::Isometry3d& T, const Units& units);

}  // namespace armkin::cli
