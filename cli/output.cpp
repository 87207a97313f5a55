#include "output.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "armkin/message_text.hpp"
#include "armkin/pose.hpp"

namespace armkin::cli {

namespace {

/// "-0.000" -> "0.000" (and "-0.00e+00" -> "0.00e+00").
std::string drop_negative_zero(std::string text) {
  if (text.empty() || text.front() != '-') return text;
  const size_t mantissa_end = std::min(text.find('e'), text.size());
  const bool all_zero =
      std::all_of(text.begin() + 1, text.begin() + static_cast<long>(mantissa_end),
                  [](char c) { return c == '0' || c == '.'; });
  if (all_zero) text.erase(0, 1);
  return text;
}

std::string non_finite(double value) {
  if (std::isnan(value)) return "undefined";
  return value > 0 ? "inf" : "-inf";
}

}  // namespace

std::string fixed(double value, int decimals) {
  if (!std::isfinite(value)) return non_finite(value);
  if (std::abs(value) >= 1e9) return message_number(value);  // 1e+308, not 309 digits
  return drop_negative_zero(fmt::format("{:.{}f}", value, decimals));
}

std::string scientific(double value, int digits) {
  if (!std::isfinite(value)) return non_finite(value);
  return drop_negative_zero(fmt::format("{:.{}e}", value, digits));
}

std::string csv_number(double value) {
  if (!std::isfinite(value)) return {};
  if (value == 0.0) return "0";
  return fmt::format("{}", value);
}

std::string csv_cell(std::string_view text) {
  const bool quote = text.find_first_of(",\"") != std::string_view::npos ||
                     (!text.empty() && (text.front() == ' ' || text.back() == ' '));
  if (!quote) return std::string(text);
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

Json json_number(double value) {
  if (!std::isfinite(value)) return nullptr;
  return value == 0.0 ? 0.0 : value;
}

void print_line(std::string_view text) {
  fmt::print("{}\n", text);
}

namespace {
bool g_status_line_shown = false;  // a status line is on stderr (only the main thread writes it)
}  // namespace

void set_status_line(std::string_view text) {
  fmt::print(stderr, "\r\033[Karmkin: {}", text);
  std::fflush(stderr);
  g_status_line_shown = true;
}

void clear_status_line() {
  if (!g_status_line_shown) return;
  fmt::print(stderr, "\r\033[K");
  std::fflush(stderr);
  g_status_line_shown = false;
}

void warn(std::string_view text) {
  clear_status_line();
  std::fflush(stdout);
  fmt::print(stderr, "armkin: warning: {}\n", text);
}

void note(std::string_view text) {
  clear_status_line();
  std::fflush(stdout);
  fmt::print(stderr, "armkin: {}\n", text);
}

void TextTable::align_left(size_t column) {
  left_.push_back(column);
}

void TextTable::add_row(std::vector<std::string> cells) {
  rows_.push_back(std::move(cells));
}

std::string TextTable::render(int gap) const {
  std::vector<size_t> width;
  for (const auto& row : rows_) {
    if (row.size() > width.size()) width.resize(row.size(), 0);
    for (size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  std::string out;
  for (const auto& row : rows_) {
    std::string line;
    for (size_t c = 0; c < row.size(); ++c) {
      const bool left = std::find(left_.begin(), left_.end(), c) != left_.end();
      if (c == 0) {
        line += fmt::format("{:<{}}", row[c], width[c]);
      } else if (left) {
        line += fmt::format("{:{}}{:<{}}", "", gap, row[c], width[c]);
      } else {
        line += fmt::format("{:>{}}", row[c], width[c] + static_cast<size_t>(gap));
      }
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line;
    out += '\n';
  }
  return out;
}

std::string limits_text(const Joint& joint, const Units& units, int decimals) {
  if (!std::isfinite(joint.lower) && !std::isfinite(joint.upper)) return "unlimited";
  const int d = units.joint_decimals(joint, decimals);
  return fmt::format("[{}, {}] {}", fixed(units.joint_from_si(joint, joint.lower), d),
                     fixed(units.joint_from_si(joint, joint.upper), d), units.joint_unit(joint));
}

Json limits_json(const Joint& joint, const Units& units) {
  return Json::array({json_number(units.joint_from_si(joint, joint.lower)),
                      json_number(units.joint_from_si(joint, joint.upper))});
}

const Joint& dof_joint(const Model& model, int i) {
  return model.joints()[static_cast<size_t>(model.dof_joint(i))];
}

std::string joints_text(const Model& model, const Eigen::VectorXd& q_si, const Units& units,
                        int decimals) {
  std::string out;
  for (int i = 0; i < model.dof(); ++i) {
    const Joint& joint = dof_joint(model, i);
    if (i > 0) out += ", ";
    out += fmt::format(
        "{} = {} {}", joint.name,
        fixed(units.joint_from_si(joint, q_si[i]), units.joint_decimals(joint, decimals)),
        units.joint_unit(joint));
  }
  return out;
}

Json joints_json(const Model& model, const Eigen::VectorXd& q_si, const Units& units) {
  Json out = Json::object();
  for (int i = 0; i < model.dof(); ++i) {
    const Joint& joint = dof_joint(model, i);
    out[joint.name] = json_number(units.joint_from_si(joint, q_si[i]));
  }
  return out;
}

Json q_json(const Model& model, const Eigen::VectorXd& q_si, const Units& units) {
  Json out = Json::array();
  for (int i = 0; i < model.dof(); ++i) {
    out.push_back(json_number(units.joint_from_si(dof_joint(model, i), q_si[i])));
  }
  return out;
}

void add_pose_json(Json& out, const Eigen::Isometry3d& T, const Units& units) {
  const Eigen::Vector3d p = T.translation();
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d rpy = rpy_from_rotation(R);
  const Eigen::Quaterniond quat = quaternion_from_rotation(R);
  Json rotation = Json::array();
  for (int r = 0; r < 3; ++r) {
    rotation.push_back(
        Json::array({json_number(R(r, 0)), json_number(R(r, 1)), json_number(R(r, 2))}));
  }
  out["position"] = Json::array({json_number(units.length_from_si(p.x())),
                                 json_number(units.length_from_si(p.y())),
                                 json_number(units.length_from_si(p.z()))});
  out["rotation"] = std::move(rotation);
  out["rpy"] = Json::array({json_number(units.angle_from_si(rpy.x())),
                            json_number(units.angle_from_si(rpy.y())),
                            json_number(units.angle_from_si(rpy.z()))});
  out["quaternion"] = Json::array(
      {json_number(quat.x()), json_number(quat.y()), json_number(quat.z()), json_number(quat.w())});
}

std::string pose_text(const Eigen::Isometry3d& T, const Units& units) {
  const Eigen::Vector3d p = T.translation();
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d rpy = rpy_from_rotation(R);
  const Eigen::Quaterniond quat = quaternion_from_rotation(R);
  const int ld = units.length_decimals(4);
  const int ad = units.angle_decimals(4);
  TextTable table;
  table.add_row({fmt::format("position ({})", units.length_name()),
                 fixed(units.length_from_si(p.x()), ld), fixed(units.length_from_si(p.y()), ld),
                 fixed(units.length_from_si(p.z()), ld), ""});
  for (int r = 0; r < 3; ++r) {
    table.add_row(
        {r == 0 ? "rotation" : "", fixed(R(r, 0), 6), fixed(R(r, 1), 6), fixed(R(r, 2), 6)});
  }
  table.add_row({fmt::format("rpy ({})", units.angle_name()),
                 fixed(units.angle_from_si(rpy.x()), ad), fixed(units.angle_from_si(rpy.y()), ad),
                 fixed(units.angle_from_si(rpy.z()), ad)});
  table.add_row({"quaternion (x y z w)", fixed(quat.x(), 6), fixed(quat.y(), 6), fixed(quat.z(), 6),
                 fixed(quat.w(), 6)});
  return table.render();
}

}  // namespace armkin::cli
