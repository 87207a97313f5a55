// The DH text format: comma-separated directives, a header naming the columns, one row per joint.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>

#include "armkin/error.hpp"
#include "armkin/io/dh.hpp"
#include "armkin/pose.hpp"
#include "text_file.hpp"

namespace armkin {

namespace {

/// The UTF-8 byte-order mark that Excel and Notepad write before the first line.
constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";

constexpr std::array<std::string_view, 5> kDirectives = {"robot", "convention", "angle_unit",
                                                         "length_unit", "tool"};
constexpr std::array<std::string_view, 8> kColumns = {"joint", "type",  "a",     "alpha",
                                                      "d",     "theta", "lower", "upper"};
constexpr std::array<std::string_view, 5> kRequiredColumns = {"type", "a", "alpha", "d", "theta"};

std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return std::string(s.substr(first, last - first + 1));
}

std::string lower_case(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::vector<std::string> split_fields(std::string_view line) {
  std::vector<std::string> fields;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    fields.push_back(
        trim(line.substr(start, comma == std::string_view::npos ? comma : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

template <size_t N>
bool contains(const std::array<std::string_view, N>& names, std::string_view name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// Reads text line by line and says where an error happened.
class Parser {
 public:
  Parser(const std::string& source, int line) : source_(source), line_(line) {}

  [[noreturn]] void fail(std::string_view message) const {
    throw Error(fmt::format("{}:{}: {}", source_, line_, message));
  }

  // A finite number, or with allow_pi: [-][k*]pi[/m] (k, m numbers).
  double number(const std::string& text, std::string_view what, bool allow_pi) const {
    if (text.empty()) fail(fmt::format("{}: expected a number, got an empty field", what));
    const auto pi_at = text.find("pi");
    if (pi_at != std::string::npos) {
      if (!allow_pi) {
        fail(
            fmt::format("{}: '{}': pi expressions are for angles with angle_unit rad", what, text));
      }
      return pi_expression(text, pi_at, what);
    }
    double value = 0.0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (ec != std::errc() || ptr != end || !std::isfinite(value)) {
      fail(fmt::format("{}: expected a finite number, got '{}'", what, text));
    }
    return value;
  }

 private:
  double pi_expression(const std::string& text, size_t pi_at, std::string_view what) const {
    std::string before = text.substr(0, pi_at);
    const std::string after = text.substr(pi_at + 2);
    double sign = 1.0;
    if (!before.empty() && (before[0] == '-' || before[0] == '+')) {
      sign = before[0] == '-' ? -1.0 : 1.0;
      before.erase(0, 1);
    }
    double factor = 1.0;
    if (!before.empty()) {
      if (before.back() != '*') fail(fmt::format("{}: expected k*pi, got '{}'", what, text));
      before.pop_back();
      factor = number(before, what, false);
    }
    double divisor = 1.0;
    if (!after.empty()) {
      if (after[0] != '/') fail(fmt::format("{}: expected pi/m, got '{}'", what, text));
      divisor = number(after.substr(1), what, false);
      if (divisor == 0.0) fail(fmt::format("{}: division by zero in '{}'", what, text));
    }
    const double value = sign * factor * std::numbers::pi / divisor;
    if (!std::isfinite(value)) {
      fail(fmt::format("{}: '{}' overflows: expected a finite number", what, text));
    }
    return value;
  }

  const std::string& source_;
  int line_;
};

std::optional<JointType> parse_type(std::string text) {
  text = lower_case(std::move(text));
  if (text == "revolute" || text == "r") return JointType::revolute;
  if (text == "prismatic" || text == "p") return JointType::prismatic;
  if (text == "continuous" || text == "c") return JointType::continuous;
  return std::nullopt;
}

struct Units {
  std::optional<double> angle;  // rad per file unit
  double length = 1.0;          // m per file unit
};

}  // namespace

DhTable parse_dh_table(const std::string& text, const std::string& source_name) {
  DhTable table;
  Units units;
  bool have_convention = false;
  std::vector<std::string> tool;  // x, y, z, roll, pitch, yaw as written
  int tool_line = 0;
  std::map<std::string, size_t> column;  // name -> field index
  size_t column_count = 0;
  // Joint names of the model so far -> what uses them (see the rows below).
  std::map<std::string, std::string> joint_names = {
      {"tool_joint", "reserved for the tool's fixed joint"}};
  std::map<std::string, int> directive_lines;  // directive -> its line
  int header_line = 0;
  int line_number = 0;
  int last_line = 0;  // the last line with content, for errors about the whole file
  size_t pos = 0;
  while (pos <= text.size()) {
    const size_t newline = text.find('\n', pos);
    std::string_view line(text.data() + pos,
                          (newline == std::string::npos ? text.size() : newline) - pos);
    pos = newline == std::string::npos ? text.size() + 1 : newline + 1;
    ++line_number;
    if (line_number == 1 && line.substr(0, 3) == kUtf8Bom) line.remove_prefix(3);  // Excel's
    line = line.substr(0, line.find('#'));
    if (trim(line).empty()) continue;
    last_line = line_number;
    const Parser p(source_name, line_number);
    // Names and numbers are text: a control character (a NUL, an escape) would end up in joint
    // names, headers and messages.
    if (const auto bad = std::find_if(
            line.begin(), line.end(),
            [](unsigned char c) { return (c < 0x20 && c != '\t' && c != '\r') || c == 0x7F; });
        bad != line.end()) {
      p.fail(
          fmt::format("control character \\x{:02X} in column {}: expected text (comments after "
                      "'#' may hold anything)",
                      static_cast<unsigned char>(*bad), bad - line.begin() + 1));
    }
    std::vector<std::string> fields = split_fields(line);
    const std::string key = lower_case(fields[0]);

    if (header_line == 0 && contains(kDirectives, key)) {
      if (const auto [first, fresh] = directive_lines.emplace(key, line_number); !fresh) {
        p.fail(
            fmt::format("directive '{}' is given twice (first on line {}): expected each "
                        "directive once",
                        key, first->second));
      }
      const auto expect_fields = [&](size_t n) {
        if (fields.size() != n) {
          p.fail(fmt::format("directive '{}': expected {} value{}, got {}", key, n - 1,
                             n == 2 ? "" : "s", fields.size() - 1));
        }
      };
      if (key == "tool") {
        expect_fields(7);
        tool.assign(fields.begin() + 1, fields.end());
        tool_line = line_number;
        continue;
      }
      expect_fields(2);
      const std::string value = lower_case(fields[1]);
      if (key == "robot") {
        if (fields[1].empty()) p.fail("directive 'robot': expected a name");
        table.name = fields[1];
      } else if (key == "convention") {
        if (value != "standard" && value != "modified") {
          p.fail(fmt::format("convention: expected standard or modified, got '{}'", fields[1]));
        }
        table.convention = value == "standard" ? DhConvention::standard : DhConvention::modified;
        have_convention = true;
      } else if (key == "angle_unit") {
        if (value != "rad" && value != "deg") {
          p.fail(fmt::format("angle_unit: expected rad or deg, got '{}'", fields[1]));
        }
        units.angle = value == "rad" ? 1.0 : std::numbers::pi / 180.0;
      } else {
        if (value != "m" && value != "mm") {
          p.fail(fmt::format("length_unit: expected m or mm, got '{}'", fields[1]));
        }
        units.length = value == "m" ? 1.0 : 1e-3;
      }
      continue;
    }

    if (header_line == 0) {
      for (size_t i = 0; i < fields.size(); ++i) {
        const std::string name = lower_case(fields[i]);
        if (!contains(kColumns, name)) {
          p.fail(
              fmt::format("'{}' is neither a directive ({}) nor a column ({}); directives come "
                          "before the header line",
                          fields[i], fmt::join(kDirectives, ", "), fmt::join(kColumns, ", ")));
        }
        if (!column.emplace(name, i).second) p.fail(fmt::format("column '{}' appears twice", name));
      }
      for (auto required : kRequiredColumns) {
        if (column.count(std::string(required)) == 0) {
          p.fail(fmt::format("header: missing column '{}' (required: {})", required,
                             fmt::join(kRequiredColumns, ", ")));
        }
      }
      column_count = fields.size();
      header_line = line_number;
      continue;
    }

    const auto joint_column = column.find("joint");
    if (contains(kDirectives, key) && (joint_column == column.end() || joint_column->second != 0)) {
      p.fail(fmt::format("directive '{}' after the header on line {}: directives come before it",
                         key, header_line));
    }
    if (fields.size() != column_count) {
      p.fail(fmt::format("expected {} fields as in the header on line {}, got {}", column_count,
                         header_line, fields.size()));
    }
    if (!units.angle) p.fail("angle_unit (rad or deg) must be given before the table");
    const bool rad = *units.angle == 1.0;
    const auto field = [&](std::string_view name) -> const std::string& {
      return fields[column.at(std::string(name))];
    };
    const auto has = [&](std::string_view name) { return column.count(std::string(name)) != 0; };
    DhRow row;
    const auto type = parse_type(field("type"));
    if (!type) {
      p.fail(
          fmt::format("column 'type': expected revolute (R), prismatic (P) or continuous (C), "
                      "got '{}'",
                      field("type")));
    }
    row.type = *type;
    if (has("joint")) row.joint = field("joint");
    {
      // The joint names make_dh_model gives: the cell, or joint<row> when it is empty (or there
      // is no joint column); in the standard convention also <name>_a_alpha; tool_joint last.
      // Each must be new, or the model would be refused without a line to point at.
      const size_t index = table.rows.size();
      const bool named = !row.joint.empty();
      const std::string name = named ? row.joint : fmt::format("joint{}", index + 1);
      const std::string what = named ? fmt::format("column 'joint': '{}'", name)
                                     : fmt::format(
                                           "column 'joint': the default name '{}' of this "
                                           "row (its joint cell is empty)",
                                           name);
      const auto taken = joint_names.find(name);
      if (taken != joint_names.end()) p.fail(fmt::format("{} is {}", what, taken->second));
      joint_names.emplace(name, named ? "used by an earlier row"
                                      : fmt::format("the default name of row {}, whose joint cell "
                                                    "is empty",
                                                    index + 1));
      if (table.convention == DhConvention::standard) {
        const std::string fixed = name + "_a_alpha";
        const auto clash = joint_names.find(fixed);
        if (clash != joint_names.end()) {
          p.fail(fmt::format("{} would add the fixed joint '{}' (standard convention), which is {}",
                             what, fixed, clash->second));
        }
        joint_names.emplace(fixed, fmt::format("the fixed joint that the standard convention "
                                               "adds after row {} ('{}')",
                                               index + 1, name));
      }
    }
    row.a = units.length * p.number(field("a"), "column 'a'", false);
    row.d = units.length * p.number(field("d"), "column 'd'", false);
    row.alpha = *units.angle * p.number(field("alpha"), "column 'alpha'", rad);
    row.theta = *units.angle * p.number(field("theta"), "column 'theta'", rad);
    if (row.type != JointType::continuous) {
      if (!has("lower") || !has("upper")) {
        p.fail(fmt::format("{} row: expected columns 'lower' and 'upper' in the header",
                           to_string(row.type)));
      }
      const bool angle = row.type == JointType::revolute;
      const double scale = angle ? *units.angle : units.length;
      row.lower = scale * p.number(field("lower"), "column 'lower'", angle && rad);
      row.upper = scale * p.number(field("upper"), "column 'upper'", angle && rad);
      if (row.lower > row.upper) {
        p.fail(fmt::format("limits: expected lower <= upper, got {} > {}", field("lower"),
                           field("upper")));
      }
    }
    table.rows.push_back(std::move(row));
  }

  const Parser at_end(source_name, std::max(last_line, 1));
  if (!have_convention) at_end.fail("missing directive 'convention' (standard or modified)");
  if (header_line == 0)
    at_end.fail("missing the header line (e.g. type,a,alpha,d,theta,lower,upper)");
  if (table.rows.empty()) at_end.fail("the table has no rows");
  if (!tool.empty()) {
    const Parser p(source_name, tool_line);
    const bool rad = units.angle.value_or(1.0) == 1.0;
    Eigen::Vector3d xyz;
    Eigen::Vector3d rpy;
    for (int i = 0; i < 3; ++i) {
      xyz[i] = units.length * p.number(tool[static_cast<size_t>(i)], "tool xyz", false);
      rpy[i] =
          units.angle.value_or(1.0) * p.number(tool[static_cast<size_t>(i + 3)], "tool rpy", rad);
    }
    table.T_last_tool.linear() = rotation_from_rpy(rpy);
    table.T_last_tool.translation() = xyz;
  }
  return table;
}

DhTable read_dh_file(const std::string& path) {
  return parse_dh_table(detail::read_text_file(path, "DH file"), path);
}

}  // namespace armkin
