// DH table -> Model, and the link transform of one row.
#include <fmt/format.h>

#include <cmath>

#include "armkin/error.hpp"
#include "armkin/io/dh.hpp"

namespace armkin {

namespace {

Eigen::Isometry3d rot_x(double angle) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return T;
}
Eigen::Isometry3d rot_z(double angle) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}
Eigen::Isometry3d trans(double x, double y, double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

bool is_revolute(JointType type) {
  return type == JointType::revolute || type == JointType::continuous;
}

std::string joint_name(const DhRow& row, size_t index) {
  return row.joint.empty() ? fmt::format("joint{}", index + 1) : row.joint;
}

void check_row(const DhTable& table, const DhRow& row, size_t index) {
  const std::string where = fmt::format("DH table '{}', row {} (joint '{}')", table.name, index + 1,
                                        joint_name(row, index));
  if (row.type == JointType::fixed) {
    throw Error(fmt::format("{}: type fixed: expected revolute, continuous or prismatic", where));
  }
  for (double v : {row.a, row.alpha, row.d, row.theta}) {
    if (!std::isfinite(v)) throw Error(fmt::format("{}: a, alpha, d, theta must be finite", where));
  }
  if (row.type != JointType::continuous &&
      !(std::isfinite(row.lower) && std::isfinite(row.upper) && row.lower <= row.upper)) {
    throw Error(fmt::format("{}: limits [{}, {}]: expected finite lower <= upper", where, row.lower,
                            row.upper));
  }
}

}  // namespace

std::string_view to_string(DhConvention convention) {
  return convention == DhConvention::standard ? "standard" : "modified";
}

Eigen::Isometry3d dh_link_transform(DhConvention convention, const DhRow& row, double q) {
  const double theta = row.theta + (is_revolute(row.type) ? q : 0.0);
  const double d = row.d + (row.type == JointType::prismatic ? q : 0.0);
  if (convention == DhConvention::standard) {
    return rot_z(theta) * trans(0, 0, d) * trans(row.a, 0, 0) * rot_x(row.alpha);
  }
  return rot_x(row.alpha) * trans(row.a, 0, 0) * rot_z(theta) * trans(0, 0, d);
}

Model make_dh_model(const DhTable& table) {
  ModelBuilder builder(table.name, "link0");
  for (size_t i = 0; i < table.rows.size(); ++i) {
    const DhRow& row = table.rows[i];
    check_row(table, row, i);
    const std::string name = joint_name(row, i);
    const std::string parent = fmt::format("link{}", i);
    const std::string link = fmt::format("link{}", i + 1);
    // The joint moves about (or along) z after Rz(theta) Tz(d), which commute with that motion;
    // a modified row puts its Rx(alpha) Tx(a) before them, a standard row after (fixed joint).
    Eigen::Isometry3d origin = rot_z(row.theta) * trans(0, 0, row.d);
    if (table.convention == DhConvention::modified) {
      origin = rot_x(row.alpha) * trans(row.a, 0, 0) * origin;
      builder.add_joint(name, row.type, parent, link, origin, Eigen::Vector3d::UnitZ(), row.lower,
                        row.upper);
    } else {
      const std::string moved = name + "_frame";
      builder.add_joint(name, row.type, parent, moved, origin, Eigen::Vector3d::UnitZ(), row.lower,
                        row.upper);
      builder.add_joint(name + "_a_alpha", JointType::fixed, moved, link,
                        trans(row.a, 0, 0) * rot_x(row.alpha));
    }
  }
  builder.add_joint("tool_joint", JointType::fixed, fmt::format("link{}", table.rows.size()),
                    "tool", table.T_last_tool);
  for (const auto& p : table.parameters) builder.add_parameter(p.name, p.value, p.unit);
  return std::move(builder).build();
}

Model load_dh_file(const std::string& path) {
  return make_dh_model(read_dh_file(path));
}

Model load_dh_string(const std::string& text, const std::string& source_name) {
  return make_dh_model(parse_dh_table(text, source_name));
}

}  // namespace armkin
