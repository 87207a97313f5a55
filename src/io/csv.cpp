#include "armkin/io/csv.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <system_error>

#include "armkin/error.hpp"
#include "armkin/message_text.hpp"

namespace armkin {

namespace {

bool is_blank(char c) {
  return c == ' ' || c == '\t';
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

char to_lower(char c) {
  return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c;
}

bool equal_ignoring_case(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (to_lower(a[i]) != to_lower(b[i])) return false;
  }
  return true;
}

enum class NumberParse { ok, not_a_number, not_finite, out_of_range };

/// Parses the whole (trimmed) cell as a double.
NumberParse parse_number(std::string_view cell, double& value) {
  std::string_view s = trim(cell);
  if (s.size() > 1 && s.front() == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
  if (s.empty()) return NumberParse::not_a_number;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (end != s.data() + s.size()) return NumberParse::not_a_number;
  if (ec == std::errc::result_out_of_range) return NumberParse::out_of_range;
  if (ec != std::errc()) return NumberParse::not_a_number;
  return std::isfinite(value) ? NumberParse::ok : NumberParse::not_finite;
}

/// Index of the name in `names` matching `name` (exactly, else unambiguously ignoring case), or -1.
int match_column(const std::vector<std::string>& names, std::string_view name) {
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  int found = -1;
  for (size_t i = 0; i < names.size(); ++i) {
    if (equal_ignoring_case(names[i], name)) {
      if (found >= 0) return -1;  // ambiguous without case
      found = static_cast<int>(i);
    }
  }
  return found;
}

}  // namespace

std::vector<std::string> split_csv_line(std::string_view line, char delimiter, std::string& error) {
  std::vector<std::string> cells;
  error.clear();
  size_t i = 0;
  while (true) {
    // Skip blanks before a cell to see whether it is quoted.
    size_t start = i;
    while (start < line.size() && is_blank(line[start]) && line[start] != delimiter) ++start;
    if (start < line.size() && line[start] == '"') {
      std::string cell;
      size_t j = start + 1;
      bool closed = false;
      while (j < line.size()) {
        if (line[j] == '"') {
          if (j + 1 < line.size() && line[j + 1] == '"') {
            cell += '"';
            j += 2;
            continue;
          }
          closed = true;
          ++j;
          break;
        }
        cell += line[j++];
      }
      if (!closed) {
        error = fmt::format("cell {}: unterminated quoted cell", cells.size() + 1);
        cells.push_back(std::move(cell));
        return cells;
      }
      while (j < line.size() && is_blank(line[j]) && line[j] != delimiter) ++j;
      if (j < line.size() && line[j] != delimiter) {
        error = fmt::format("cell {}: unexpected '{}' after a closing quote", cells.size() + 1,
                            printable(line.substr(j, 1)));
        cells.push_back(std::move(cell));
        return cells;
      }
      cells.push_back(std::move(cell));
      if (j >= line.size()) return cells;
      i = j + 1;
      continue;
    }
    const size_t end = line.find(delimiter, i);
    const std::string_view raw =
        line.substr(i, end == std::string_view::npos ? line.npos : end - i);
    cells.emplace_back(trim(raw));
    if (end == std::string_view::npos) return cells;
    i = end + 1;
  }
}

CsvReader::CsvReader(std::istream& in, CsvOptions options) : in_(in), options_(options) {}

bool CsvReader::read_line(bool& too_long) {
  buffer_.clear();
  too_long = false;
  bool any = false;
  char chunk[4096];
  while (true) {
    // Up to '\n' (extracted, counted by gcount) or a full chunk (failbit without eofbit).
    in_.getline(chunk, sizeof chunk);
    const auto got = static_cast<std::size_t>(in_.gcount());
    const bool chunk_full = in_.fail() && !in_.eof() && got == sizeof chunk - 1;
    const bool delimited = !in_.fail() && !in_.eof();
    const std::size_t stored = delimited ? got - 1 : got;
    any = any || got > 0;
    if (buffer_.size() + stored <= kCsvMaxLineBytes) {
      buffer_.append(chunk, stored);
    } else {
      too_long = true;
    }
    if (chunk_full) {
      in_.clear();
      continue;
    }
    return delimited || any;
  }
}

bool CsvReader::next(CsvRecord& record) {
  bool too_long = false;
  while (read_line(too_long)) {
    ++line_;
    if (too_long) {
      record.line = line_;
      record.cells.assign(1, std::string());
      record.error = fmt::format("the line is longer than {} bytes: not read", kCsvMaxLineBytes);
      return true;
    }
    if (!buffer_.empty() && buffer_.back() == '\r') buffer_.pop_back();
    // The UTF-8 byte-order mark that Excel writes before the first line.
    if (line_ == 1 && buffer_.rfind("\xEF\xBB\xBF", 0) == 0) buffer_.erase(0, 3);
    const std::string_view content = trim(buffer_);
    if (content.empty() || content.front() == options_.comment) continue;
    record.line = line_;
    record.cells = split_csv_line(buffer_, options_.delimiter, record.error);
    return true;
  }
  return false;
}

std::optional<double> parse_csv_number(std::string_view cell) {
  double value = 0.0;
  if (parse_number(cell, value) != NumberParse::ok) return std::nullopt;
  return value;
}

bool looks_numeric(std::string_view cell) {
  double value = 0.0;
  return parse_number(cell, value) != NumberParse::not_a_number;
}

std::string describe_bad_number(std::string_view cell) {
  double value = 0.0;
  switch (parse_number(cell, value)) {
    case NumberParse::ok:
      return {};
    case NumberParse::not_finite:
      return fmt::format("expected a finite number, got '{}'", printable(trim(cell)));
    case NumberParse::out_of_range:
      return fmt::format("expected a number within double range, got '{}'", printable(trim(cell)));
    case NumberParse::not_a_number:
      break;
  }
  if (trim(cell).empty()) return "expected a number, got an empty cell";
  return fmt::format("expected a number, got '{}'", printable(trim(cell)));
}

bool is_csv_header(const CsvRecord& record) {
  if (!record.error.empty()) return false;
  bool named = false;
  for (const auto& cell : record.cells) {
    if (looks_numeric(cell)) return false;
    if (!cell.empty()) named = true;
  }
  return named;
}

NumericCsvReader::NumericCsvReader(std::istream& in, std::vector<std::string> columns,
                                   std::vector<std::string> ignored, CsvOptions options)
    : NumericCsvReader(in, columns, columns.size(), std::move(ignored), options) {}

NumericCsvReader::NumericCsvReader(std::istream& in, std::vector<std::string> columns,
                                   size_t required, std::vector<std::string> ignored,
                                   CsvOptions options)
    : reader_(in, options), columns_(std::move(columns)), ignored_(std::move(ignored)) {
  if (columns_.empty()) throw Error("csv: expected at least one column to read, got none");
  required_ = std::min(required, columns_.size());
  expected_cells_ = columns_.size();
  cell_of_column_.resize(columns_.size());
  for (size_t i = 0; i < columns_.size(); ++i) cell_of_column_[i] = static_cast<int>(i);
}

void NumericCsvReader::set_aliases(std::vector<std::string> aliases) {
  if (!aliases.empty() && aliases.size() != columns_.size()) {
    throw Error(fmt::format("csv: expected {} column aliases (one per column), got {}",
                            columns_.size(), aliases.size()));
  }
  aliases_ = std::move(aliases);
}

void NumericCsvReader::bind_header(const CsvRecord& header) {
  std::fill(cell_of_column_.begin(), cell_of_column_.end(), -1);
  for (size_t c = 0; c < header.cells.size(); ++c) {
    const std::string& name = header.cells[c];
    if (name.empty()) {
      throw Error(fmt::format("line {}: header cell {} has no column name", header.line, c + 1));
    }
    int column = match_column(columns_, name);
    if (column < 0 && !aliases_.empty()) column = match_column(aliases_, name);
    if (column >= 0) {
      if (cell_of_column_[static_cast<size_t>(column)] >= 0) {
        const auto k = static_cast<size_t>(column);
        const bool aliased = !aliases_.empty() && !aliases_[k].empty();
        throw Error(fmt::format(
            "line {}: column '{}' appears twice in the header{}", header.line, printable(name),
            aliased ? fmt::format(" (as '{}' or '{}')", columns_[k], aliases_[k]) : std::string()));
      }
      cell_of_column_[static_cast<size_t>(column)] = static_cast<int>(c);
      continue;
    }
    if (match_column(ignored_, name) >= 0) continue;
    if (ignored_.empty()) {
      throw Error(fmt::format("line {}: unknown column '{}': expected the columns {}", header.line,
                              printable(name), fmt::join(columns_, ", ")));
    }
    throw Error(fmt::format(
        "line {}: unknown column '{}': expected the columns {} (and "
        "optionally {})",
        header.line, printable(name), fmt::join(columns_, ", "), fmt::join(ignored_, ", ")));
  }
  std::vector<std::string> missing, optional_missing;
  for (size_t i = 0; i < columns_.size(); ++i) {
    if (cell_of_column_[i] < 0) (i < required_ ? missing : optional_missing).push_back(columns_[i]);
  }
  const size_t optional_count = columns_.size() - required_;
  if (missing.empty() && !optional_missing.empty() && optional_missing.size() != optional_count) {
    throw Error(fmt::format(
        "line {}: the header names some of the columns {} but lacks {}: "
        "expected all of them or none",
        header.line,
        fmt::join(columns_.begin() + static_cast<long>(required_), columns_.end(), ", "),
        fmt::join(optional_missing, ", ")));
  }
  optional_in_header_ = optional_count > 0 && optional_missing.empty();
  if (!missing.empty()) {
    throw Error(fmt::format("line {}: the header lacks the column{} {} (it has {})", header.line,
                            missing.size() > 1 ? "s" : "", fmt::join(missing, ", "),
                            fmt::join(header.cells, ", ")));
  }
  expected_cells_ = header.cells.size();
}

void NumericCsvReader::convert(const CsvRecord& record, NumericRow& row) const {
  row.line = record.line;
  row.values.clear();
  row.error.clear();
  if (!record.error.empty()) {
    row.error = fmt::format("line {}, {}", record.line, record.error);
    return;
  }
  // Without a header, a row may leave out the optional columns.
  const bool short_row =
      !has_header_ && required_ < columns_.size() && record.cells.size() == required_;
  const size_t wanted = has_header_ ? (optional_in_header_ ? columns_.size() : required_)
                                    : (short_row ? required_ : columns_.size());
  if (!short_row && record.cells.size() != expected_cells_) {
    const std::string count = !has_header_ && required_ < columns_.size()
                                  ? fmt::format("{} or {}", required_, columns_.size())
                                  : fmt::format("{}", expected_cells_);
    row.error = fmt::format(
        "line {}: expected {} cells{}, got {}", record.line, count,
        has_header_ ? " as in the header" : fmt::format(" ({})", fmt::join(columns_, ", ")),
        record.cells.size());
    return;
  }
  row.values.resize(wanted);
  for (size_t i = 0; i < wanted; ++i) {
    const std::string& cell = record.cells[static_cast<size_t>(cell_of_column_[i])];
    const std::optional<double> value = parse_csv_number(cell);
    if (!value) {
      row.error = fmt::format("line {}, column '{}': {}", record.line, columns_[i],
                              describe_bad_number(cell));
      row.values.clear();
      return;
    }
    row.values[i] = *value;
  }
}

bool NumericCsvReader::next(NumericRow& row) {
  CsvRecord record;
  if (!reader_.next(record)) return false;
  if (!started_) {
    started_ = true;
    if (is_csv_header(record)) {
      bind_header(record);
      has_header_ = true;
      if (!reader_.next(record)) return false;
    }
  }
  convert(record, row);
  return true;
}

}  // namespace armkin
