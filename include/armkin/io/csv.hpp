#pragma once
// A small streaming CSV reader that keeps line numbers, and a reader of numeric rows by column
// name.
#include <cstddef>
#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace armkin {

/// How CsvReader splits lines.
struct CsvOptions {
  char delimiter = ',';  ///< cell separator
  char comment = '#';    ///< a line whose first non-blank character is this is skipped
};

/// One record (one line) of a CSV stream.
struct CsvRecord {
  std::vector<std::string> cells;  ///< unquoted; unquoted cells are trimmed of blanks
  int line = 0;                    ///< 1-based line number in the stream
  std::string error;               ///< why the line could not be split (bad quoting); "" if fine
};

/// Longest line CsvReader keeps, in bytes; a longer one is skipped and its record has an error, so
/// that memory stays bounded whatever comes in.
inline constexpr std::size_t kCsvMaxLineBytes = std::size_t{1} << 20;

/// Reads a CSV stream one record at a time. Blank lines and comment lines are skipped; a trailing
/// "\r" is dropped. Cells may be quoted with '"' ("" inside quotes is one quote); a quoted cell
/// cannot span lines. The stream must outlive the reader.
class CsvReader {
 public:
  explicit CsvReader(std::istream& in, CsvOptions options = {});

  /// Reads the next record; false at the end of the stream. Never throws for bad content: a line
  /// with bad quoting comes back with `error` set (and its cells as far as they could be split),
  /// a line longer than kCsvMaxLineBytes with `error` set and one empty cell.
  bool next(CsvRecord& record);

  /// Number of the last line read (0 before the first).
  int line() const { return line_; }

 private:
  /// Reads one line into buffer_ (at most kCsvMaxLineBytes of it); false at the end.
  bool read_line(bool& too_long);

  std::istream& in_;
  CsvOptions options_;
  int line_ = 0;
  std::string buffer_;
};

/// Splits one line into cells (no comment or blank-line handling). Sets `error` on bad quoting.
std::vector<std::string> split_csv_line(std::string_view line, char delimiter, std::string& error);

/// The finite number in `cell` (blanks around it allowed, a leading '+' allowed), or nothing.
std::optional<double> parse_csv_number(std::string_view cell);

/// True when `cell` reads as a number, finite or not ("1.5", "-2e3", "nan", "inf").
bool looks_numeric(std::string_view cell);

/// Why `cell` is not a finite number, e.g. "expected a number, got 'abc'"; "" when it is one.
std::string describe_bad_number(std::string_view cell);

/// True when the record is a header: no cell looks numeric and some cell is not empty.
bool is_csv_header(const CsvRecord& record);

/// One data row read by NumericCsvReader.
struct NumericRow {
  int line = 0;  ///< 1-based line number in the stream
  std::vector<double>
      values;         ///< one per requested column present, in request order; empty on error
  std::string error;  ///< "line 7, column 'y': expected a number, got 'abc'"; "" if fine
  bool ok() const { return error.empty(); }
};

/// Reads rows of numbers for a fixed list of columns. The first record is a header when
/// is_csv_header says so: its cells name the columns (matched exactly, else ignoring case when that
/// is unambiguous), in any order; every requested column must appear once, `ignored` columns are
/// skipped, any other column is an error. Without a header the cells are the requested columns in
/// order. Bad rows (wrong cell count, bad number, bad quoting) come back with `error` set.
class NumericCsvReader {
 public:
  /// `columns`: the names of the numbers wanted; `ignored`: names allowed in a header and skipped.
  NumericCsvReader(std::istream& in, std::vector<std::string> columns,
                   std::vector<std::string> ignored = {}, CsvOptions options = {});
  /// As above, but only the first `required` columns must be there; the others are optional as a
  /// group: a header names all of them or none, and a row without a header has either `required`
  /// cells or one per column. Rows then carry `required` or all values.
  NumericCsvReader(std::istream& in, std::vector<std::string> columns, size_t required,
                   std::vector<std::string> ignored = {}, CsvOptions options = {});

  /// Reads the next data row; false at the end of the stream. Throws Error for a bad header
  /// (unknown, missing, duplicate or unnamed column), naming the line and the column.
  bool next(NumericRow& row);

  /// A second name per requested column that a header may use instead (in column order; an empty
  /// name gives none), e.g. `j1_vel` for `qd_j1`, so that one file format reads another's log.
  /// Call before the first next().
  void set_aliases(std::vector<std::string> aliases);

  /// True once a header has been read.
  bool has_header() const { return has_header_; }
  /// The requested column names.
  const std::vector<std::string>& columns() const { return columns_; }

 private:
  void bind_header(const CsvRecord& header);
  void convert(const CsvRecord& record, NumericRow& row) const;

  CsvReader reader_;
  std::vector<std::string> columns_;
  std::vector<std::string> ignored_;
  std::vector<std::string> aliases_;  ///< empty, or one (possibly empty) name per column
  bool started_ = false;
  bool has_header_ = false;
  size_t expected_cells_ = 0;
  size_t required_ = 0;              ///< columns that must be there; the rest are optional
  bool optional_in_header_ = false;  ///< the header names the optional columns
  std::vector<int> cell_of_column_;  ///< cell index of each requested column
};

}  // namespace armkin
