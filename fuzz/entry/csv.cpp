// Fuzz target "csv": the streaming CSV reader, the cell splitter, the number parsers and the
// numeric row reader of armkin ik/fk --csv.
#include "armkin/io/csv.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>
#include <string>

#include "../fuzz_input.hpp"
#include "../fuzz_targets.hpp"
#include "armkin/error.hpp"

namespace armkin::fuzz {

namespace {

/// The number parsers agree with one another on `cell`.
void check_cell(std::string_view cell) {
  const std::optional<double> value = parse_csv_number(cell);
  const std::string why = describe_bad_number(cell);
  if (value) {
    expect(std::isfinite(*value), "parse_csv_number returned a non-finite number");
    expect(why.empty(), "describe_bad_number complains about a number parse_csv_number accepts");
    expect(looks_numeric(cell), "looks_numeric rejects a number parse_csv_number accepts");
  } else {
    expect(!why.empty(), "describe_bad_number is silent about a cell parse_csv_number rejects");
  }
}

/// The rows of `text` as ik --csv reads them: x, y, z and optionally qx, qy, qz, qw (`pose`), or
/// x, y, z alone.
void read_rows(std::string_view text, bool pose, const CsvOptions& options) {
  std::istringstream in{std::string(text)};
  NumericCsvReader reader = pose ? NumericCsvReader(in, {"x", "y", "z", "qx", "qy", "qz", "qw"}, 3,
                                                    {"status", "solution"}, options)
                                 : NumericCsvReader(in, {"x", "y", "z"}, {}, options);
  NumericRow row;
  int last_line = 0;
  bool first = true;
  while (true) {
    bool more = false;
    try {
      more = reader.next(row);
    } catch (const Error& e) {
      // Only a header is an error for the whole stream, and it can only be the first record.
      expect(first, fmt::format("NumericCsvReader threw after the first row: {}", e.what()));
      expect(std::string_view(e.what()).starts_with("line "),
             "a bad-header message does not start with its line");
      return;
    }
    if (!more) break;
    first = false;
    expect(row.line > last_line, "row line numbers do not increase");
    last_line = row.line;
    if (row.ok()) {
      expect(row.values.size() == 3 || (pose && row.values.size() == 7),
             fmt::format("a good row with {} values", row.values.size()));
      for (double v : row.values) expect(std::isfinite(v), "a good row holds a non-finite value");
    } else {
      expect(row.values.empty(), "a bad row keeps values");
      expect(row.error.starts_with(fmt::format("line {}", row.line)),
             fmt::format("a row error does not name its line: '{}'", row.error));
    }
  }
}

}  // namespace

void fuzz_csv(const std::uint8_t* data, std::size_t size) {
  FuzzInput input(data, size);
  const std::uint8_t mode = input.byte();
  CsvOptions options;
  if (mode & 1u) options.delimiter = (mode & 2u) ? ';' : '\t';
  if (mode & 4u) options.comment = '%';
  const std::string_view text = input.rest();

  // Records: line numbers increase, every cell splits again the same way.
  {
    std::istringstream in{std::string(text)};
    CsvReader reader(in, options);
    CsvRecord record;
    int last_line = 0;
    while (reader.next(record)) {
      expect(record.line > last_line, "record line numbers do not increase");
      expect(record.line == reader.line(), "CsvReader::line() disagrees with the record");
      last_line = record.line;
      expect(!record.cells.empty(), "a record without cells");
      for (const std::string& cell : record.cells) check_cell(cell);
      (void)is_csv_header(record);
    }
  }
  // The splitter on the raw text, line or not.
  std::string error;
  for (const std::string& cell : split_csv_line(text, options.delimiter, error)) check_cell(cell);
  check_cell(text);

  read_rows(text, (mode & 8u) != 0, options);
}

}  // namespace armkin::fuzz
