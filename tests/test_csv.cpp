#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "armkin/error.hpp"
#include "armkin/io/csv.hpp"

namespace armkin {
namespace {

using Cells = std::vector<std::string>;

Cells split(std::string_view line, std::string* error_out = nullptr) {
  std::string error;
  Cells cells = split_csv_line(line, ',', error);
  if (error_out) {
    *error_out = error;
  } else {
    EXPECT_EQ(error, "") << line;
  }
  return cells;
}

std::vector<NumericRow> read_all(const std::string& text, const std::vector<std::string>& columns,
                                 const std::vector<std::string>& ignored = {},
                                 bool* has_header = nullptr) {
  std::istringstream in(text);
  NumericCsvReader reader(in, columns, ignored);
  std::vector<NumericRow> rows;
  NumericRow row;
  while (reader.next(row)) rows.push_back(row);
  if (has_header) *has_header = reader.has_header();
  return rows;
}

TEST(Csv, SplitsAndTrimsCells) {
  EXPECT_EQ(split("1,2,3"), (Cells{"1", "2", "3"}));
  EXPECT_EQ(split(" 1 ,\t2 , 3"), (Cells{"1", "2", "3"}));
  EXPECT_EQ(split("a,,b,"), (Cells{"a", "", "b", ""}));
  EXPECT_EQ(split(""), (Cells{""}));
}

TEST(Csv, HandlesQuotedCells) {
  EXPECT_EQ(split("\"a,b\",c"), (Cells{"a,b", "c"}));
  EXPECT_EQ(split("\"he said \"\"hi\"\"\",x"), (Cells{"he said \"hi\"", "x"}));
  EXPECT_EQ(split(" \" padded \" ,2"), (Cells{" padded ", "2"}));
  EXPECT_EQ(split("\"\",1"), (Cells{"", "1"}));
  std::string error;
  split("1,\"open", &error);
  EXPECT_EQ(error, "cell 2: unterminated quoted cell");
  split("\"ab\"c,1", &error);
  EXPECT_EQ(error, "cell 1: unexpected 'c' after a closing quote");
}

TEST(Csv, SkipsBlankAndCommentLinesAndCountsLines) {
  std::istringstream in("# header comment\n\n1,2\r\n   \n  # indented comment\n3,4\n5,6");
  CsvReader reader(in);
  CsvRecord record;
  ASSERT_TRUE(reader.next(record));
  EXPECT_EQ(record.line, 3);
  EXPECT_EQ(record.cells, (Cells{"1", "2"}));  // the \r is gone
  ASSERT_TRUE(reader.next(record));
  EXPECT_EQ(record.line, 6);
  EXPECT_EQ(record.cells, (Cells{"3", "4"}));
  ASSERT_TRUE(reader.next(record));
  EXPECT_EQ(record.line, 7);  // no final newline
  EXPECT_EQ(record.cells, (Cells{"5", "6"}));
  EXPECT_FALSE(reader.next(record));
  EXPECT_EQ(reader.line(), 7);
}

TEST(Csv, ParsesOnlyWholeFiniteNumbers) {
  EXPECT_EQ(parse_csv_number("1.5"), 1.5);
  EXPECT_EQ(parse_csv_number(" -2e3 "), -2000.0);
  EXPECT_EQ(parse_csv_number("+4"), 4.0);
  EXPECT_EQ(parse_csv_number(".5"), 0.5);
  EXPECT_FALSE(parse_csv_number(""));
  EXPECT_FALSE(parse_csv_number("abc"));
  EXPECT_FALSE(parse_csv_number("1.5x"));
  EXPECT_FALSE(parse_csv_number("1 2"));
  EXPECT_FALSE(parse_csv_number("+-1"));
  EXPECT_FALSE(parse_csv_number("--1"));
  EXPECT_FALSE(parse_csv_number("nan"));
  EXPECT_FALSE(parse_csv_number("-inf"));
  EXPECT_FALSE(parse_csv_number("1e999"));
  EXPECT_TRUE(looks_numeric("nan"));
  EXPECT_TRUE(looks_numeric("1e999"));
  EXPECT_FALSE(looks_numeric("theta1"));
  EXPECT_FALSE(looks_numeric(""));
}

TEST(Csv, DescribesBadNumbers) {
  EXPECT_EQ(describe_bad_number("3.5"), "");
  EXPECT_EQ(describe_bad_number("abc"), "expected a number, got 'abc'");
  EXPECT_EQ(describe_bad_number("  "), "expected a number, got an empty cell");
  EXPECT_EQ(describe_bad_number("NaN"), "expected a finite number, got 'NaN'");
  EXPECT_EQ(describe_bad_number("inf"), "expected a finite number, got 'inf'");
  EXPECT_EQ(describe_bad_number("1e400"), "expected a number within double range, got '1e400'");
}

TEST(Csv, RecognisesHeaders) {
  EXPECT_TRUE(is_csv_header({{"x", "y", "z"}, 1, ""}));
  EXPECT_TRUE(is_csv_header({{"x", "", "z"}, 1, ""}));
  EXPECT_FALSE(is_csv_header({{"1", "y", "z"}, 1, ""}));        // mixed: a bad data row
  EXPECT_FALSE(is_csv_header({{"nan", "nan", "nan"}, 1, ""}));  // numbers, not names
  EXPECT_FALSE(is_csv_header({{"", ""}, 1, ""}));
  EXPECT_FALSE(is_csv_header({{"x", "y"}, 1, "cell 2: unterminated quoted cell"}));
}

TEST(NumericCsv, PicksColumnsByHeaderName) {
  bool header = false;
  const auto rows = read_all("z, X ,y\n3,1,2\n# skipped\n\n6,4,5\n", {"x", "y", "z"}, {}, &header);
  EXPECT_TRUE(header);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].line, 2);
  EXPECT_EQ(rows[0].values, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(rows[1].line, 5);
  EXPECT_EQ(rows[1].values, (std::vector<double>{4, 5, 6}));
}

TEST(NumericCsv, ReadsPositionallyWithoutHeader) {
  bool header = true;
  const auto rows = read_all("\n1,2,3\n4,5,6\n", {"x", "y", "z"}, {}, &header);
  EXPECT_FALSE(header);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].line, 2);
  EXPECT_EQ(rows[0].values, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(rows[1].values, (std::vector<double>{4, 5, 6}));
}

TEST(NumericCsv, SkipsIgnoredColumns) {
  const auto rows = read_all("x,y,z,qx,qy,qz,qw,status\n1,2,3,0,0,0,1,ok\n,,,,,,,invalid_input\n",
                             {"x", "y", "z"}, {"qx", "qy", "qz", "qw", "status"});
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_TRUE(rows[0].ok());
  EXPECT_EQ(rows[0].values, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(rows[1].error, "line 3, column 'x': expected a number, got an empty cell");
}

TEST(NumericCsv, BadRowsCarryLineAndColumnAndTheReadingGoesOn) {
  const std::string text =
      "x,y,z\n"
      "1,2,3\n"
      "# comment\n"
      "4,abc,6\n"
      "7,8\n"
      "1,2,nan\n"
      "1,\"2\n"
      "\n"
      "10,11,12\n";
  const auto rows = read_all(text, {"x", "y", "z"});
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_TRUE(rows[0].ok());
  EXPECT_EQ(rows[1].error, "line 4, column 'y': expected a number, got 'abc'");
  EXPECT_TRUE(rows[1].values.empty());
  EXPECT_EQ(rows[2].error, "line 5: expected 3 cells as in the header, got 2");
  EXPECT_EQ(rows[3].error, "line 6, column 'z': expected a finite number, got 'nan'");
  EXPECT_EQ(rows[4].error, "line 7, cell 2: unterminated quoted cell");
  EXPECT_TRUE(rows[5].ok());
  EXPECT_EQ(rows[5].line, 9);
  EXPECT_EQ(rows[5].values, (std::vector<double>{10, 11, 12}));
}

TEST(NumericCsv, WrongCellCountWithoutHeaderNamesTheColumns) {
  const auto rows = read_all("1,2,3,4\n", {"x", "y", "z"});
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].error, "line 1: expected 3 cells (x, y, z), got 4");
}

TEST(NumericCsv, FirstRowWithABadCellIsDataNotHeader) {
  const auto rows = read_all("1,y,3\n", {"x", "y", "z"});
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].error, "line 1, column 'y': expected a number, got 'y'");
}

TEST(NumericCsv, BadHeadersThrowNamingTheColumn) {
  auto message_of = [](const std::string& text, const std::vector<std::string>& ignored) {
    try {
      read_all(text, {"x", "y", "z"}, ignored);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message_of("x,y,w\n1,2,3\n", {}),
            "line 1: unknown column 'w': expected the columns x, y, z");
  EXPECT_EQ(message_of("# c\nx,y,z,extra\n", {"status"}),
            "line 2: unknown column 'extra': expected the columns x, y, z (and optionally status)");
  EXPECT_EQ(message_of("x,y\n1,2\n", {}), "line 1: the header lacks the column z (it has x, y)");
  EXPECT_EQ(message_of("x,y,x,z\n", {}), "line 1: column 'x' appears twice in the header");
  EXPECT_EQ(message_of("x,,z\n", {}), "line 1: header cell 2 has no column name");
}

TEST(NumericCsv, ExactNamesWinOverCaseInsensitiveOnes) {
  // Columns "a" and "A" both requested: matching must be exact.
  const auto rows = read_all("A,a\n1,2\n", {"a", "A"});
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].values, (std::vector<double>{2, 1}));
}

TEST(NumericCsv, EmptyInputAndHeaderOnlyGiveNoRows) {
  EXPECT_TRUE(read_all("", {"x"}).empty());
  EXPECT_TRUE(read_all("# only a comment\n\n", {"x"}).empty());
  bool header = false;
  EXPECT_TRUE(read_all("x\n", {"x"}, {}, &header).empty());
  EXPECT_TRUE(header);
}

}  // namespace
}  // namespace armkin
