#pragma once
// What every subcommand shares: exit codes, the common options, joint-value parsing, CSV input.
#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <fstream>
#include <istream>
#include <memory>
#include <string>
#include <vector>

#include "armkin/io/csv.hpp"
#include "armkin/model.hpp"
#include "robot_options.hpp"
#include "units.hpp"

namespace armkin::cli {

inline constexpr int kExitOk = 0;          ///< success
inline constexpr int kExitNoSolution = 1;  ///< unreachable, outside_limits, not_converged
inline constexpr int kExitBadInput = 2;    ///< bad input or usage

/// Text for the footer of every --help: units and exit codes.
std::string help_footer();

/// Options of every subcommand: units, model and --json.
struct CommonOptions {
  UnitOptions units;
  RobotOptions robot;
  bool json = false;
};

/// Adds --length, --angle, --robot, --param and --json to a subcommand.
void add_common_options(CLI::App& app, CommonOptions& options);

/// One number from the command line, e.g. for `what` = "joint 'd'"; throws Error naming `what`.
double parse_number_argument(const std::string& text, const std::string& what);

/// q (SI) from one value per degree of freedom in display units; throws Error on a wrong count
/// or a bad value, naming `where` (e.g. "fk") and the joint.
Eigen::VectorXd parse_joint_values(const Model& model, const std::vector<std::string>& values,
                                   const Units& units, const std::string& where);

/// Throws Error, naming `where` and the chain, when the model has no degree of freedom (a chain
/// of fixed joints only): nothing to give joint values for.
void require_movable_joints(const Model& model, std::string_view where);

/// "theta1 [deg], theta2 [deg], d [mm]".
std::string joint_list_text(const Model& model, const Units& units);

/// Frame index by name for an option such as --from; throws Error naming the option.
int frame_option(const Model& model, const std::string& name, const std::string& option);

/// An open CSV input: a file, or stdin for "-".
struct CsvInput {
  std::string name;  ///< the path, or "<stdin>"
  std::istream* stream = nullptr;
  std::unique_ptr<std::ifstream> file;
};

/// Opens --csv PATH ("-" for stdin); throws Error, prefixed by `option` when not empty, when the
/// file cannot be read.
CsvInput open_csv_input(const std::string& path, std::string_view option = "--csv");

/// reader.next(row), with the input's name added to the message of a bad-header Error.
bool read_csv_row(NumericCsvReader& reader, NumericRow& row, const CsvInput& input);

/// Warns on stderr about every joint of q (SI) outside its limits, prefixed by `where` when not
/// empty; true when q is within limits.
bool check_limits_and_warn(const Model& model, const Eigen::VectorXd& q_si, const Units& units,
                           const std::string& where);

}  // namespace armkin::cli
