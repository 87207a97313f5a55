#pragma once
// Denavit-Hartenberg tables (standard and modified), their text file format, and their Model.
#include <Eigen/Geometry>
#include <string>
#include <string_view>
#include <vector>

#include "armkin/model.hpp"

namespace armkin {

/// Which DH convention a table follows.
enum class DhConvention {
  standard,  ///< distal (Paul, Corke's DHRobot, UR): A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)
  modified,  ///< proximal (Craig): A_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)
};

/// "standard" or "modified".
std::string_view to_string(DhConvention convention);

/// One row of a DH table, SI units (m, rad). The joint value q adds to theta for revolute and
/// continuous rows (theta_i = q + theta) and to d for prismatic rows (d_i = q + d); the other of
/// the two is constant. In a modified table, a and alpha are the row's a_{i-1} and alpha_{i-1}.
struct DhRow {
  std::string joint;                     ///< joint name; empty means "joint<i>" (i from 1)
  JointType type = JointType::revolute;  ///< revolute, continuous or prismatic
  double a = 0.0;                        ///< m
  double alpha = 0.0;                    ///< rad
  double d = 0.0;                        ///< m (offset of q for prismatic rows)
  double theta = 0.0;                    ///< rad (offset of q for revolute rows)
  double lower = 0.0;                    ///< limit of q, rad or m (ignored for continuous)
  double upper = 0.0;
};

/// A whole DH arm: rows from the base, and the tool frame fixed in the last link frame.
struct DhTable {
  std::string name = "dh_robot";
  DhConvention convention = DhConvention::standard;
  std::vector<DhRow> rows;
  Eigen::Isometry3d T_last_tool = Eigen::Isometry3d::Identity();  ///< tool in link<N>, m
  std::vector<Parameter> parameters;  ///< listed on the Model (a built-in's settable values)
};

/// The link transform A_i = T_link{i-1}_link{i} of one row at joint value q (rad or m).
Eigen::Isometry3d dh_link_transform(DhConvention convention, const DhRow& row, double q);

/// The Model of a DH table. Frames: link0 (the root, DH frame {0}), link1..linkN (DH frames
/// {1}..{N}) and tool; a standard table adds, for each row, the frame "<joint>_frame" on joint
/// i's axis after its motion and before the row's Tx(a) Rx(alpha). q has one value per row.
/// Throws Error on a row with a fixed type, non-finite values or lower > upper.
Model make_dh_model(const DhTable& table);

/// Parses the DH text format of docs/models.md ("convention,standard", "angle_unit,deg", a
/// header such as "joint,type,a,alpha,d,theta,lower,upper", one row per joint). Throws Error
/// "<source>:<line>: ..." naming the column or directive at fault.
DhTable parse_dh_table(const std::string& text, const std::string& source_name = "<string>");

/// Reads and parses a DH file; throws Error naming the path when it cannot be read.
DhTable read_dh_file(const std::string& path);

/// make_dh_model(read_dh_file(path)).
Model load_dh_file(const std::string& path);

/// make_dh_model(parse_dh_table(text, source_name)).
Model load_dh_string(const std::string& text, const std::string& source_name = "<string>");

}  // namespace armkin
