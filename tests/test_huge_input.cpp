// Huge input: a million-row CSV with one bad row, generated on the fly and piped into
// `armkin ik --csv -`, streams through in bounded memory and keeps every good row.
// ARMKIN_HUGE_ROWS overrides the row count (e.g. 10000000 for the 1e7 check of docs/bad-input.md).
#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "armkin/io/csv.hpp"
#include "armkin/io/urdf.hpp"
#include "cli_run.hpp"
#include "sanitized.hpp"

namespace armkin {
namespace {

#if defined(ARMKIN_SANITIZED)
constexpr bool kSanitized = true;  // slower, and ASan's allocator keeps freed memory a while
#else
constexpr bool kSanitized = false;
#endif

long rows_wanted() {
  if (const char* text = std::getenv("ARMKIN_HUGE_ROWS")) return std::strtol(text, nullptr, 10);
  return kSanitized ? 100000 : 1000000;
}

struct Tally {
  long header = 0, solved = 0, invalid = 0, other = 0;
};

/// Streams `rows` reachable targets (row `bad` is "0,abc,310") into armkin ik --csv -.
testing::CliRun stream(long rows, long bad, Tally& tally) {
  long next = 0;
  auto chunk = [&](std::string& out) {
    if (next >= rows) return false;
    out.clear();
    for (int k = 0; k < 4096 && next < rows; ++k, ++next) {
      if (next == bad) {
        out += "0,abc,310\n";
        continue;
      }
      // Every target lies between 400 and 520 mm from the shoulder: inside the workspace.
      out += std::to_string(next % 200 - 100);
      out += ',';
      out += std::to_string(400 + next % 97);
      out += ',';
      out += std::to_string(300 + next % 89);
      out += '\n';
    }
    return true;
  };
  auto line = [&](const std::string& text) {
    if (text.rfind("status", 0) == 0)
      ++tally.header;
    else if (text.rfind("solved,", 0) == 0)
      ++tally.solved;
    else if (text.rfind("invalid_input,", 0) == 0)
      ++tally.invalid;
    else
      ++tally.other;
  };
  return testing::run_cli_streaming({"ik", "--csv", "-"}, chunk, line);
}

TEST(HugeInput, MillionRowCsvStreamsInBoundedMemoryAndKeepsEveryGoodRow) {
  const long rows = rows_wanted();
  const long bad = rows / 2 + 17;
  Tally small_tally;
  const testing::CliRun small = stream(1000, 500, small_tally);
  ASSERT_EQ(small.code, 2) << small.err;
  Tally tally;
  const testing::CliRun big = stream(rows, bad, tally);
  EXPECT_EQ(big.code, 2);  // one bad row: exit 2, everything else answered
  EXPECT_EQ(tally.header, 1);
  EXPECT_EQ(tally.solved, rows - 1);
  EXPECT_EQ(tally.invalid, 1);
  EXPECT_EQ(tally.other, 0);
  EXPECT_EQ(big.out_lines, rows + 1);
  // The bad row is named by its line, and the summary counts every row.
  EXPECT_NE(big.err.find("<stdin>: line " + std::to_string(bad + 1) +
                         ", column 'y': expected a number, got 'abc'"),
            std::string::npos)
      << big.err;
  EXPECT_NE(big.err.find(std::to_string(rows) + " rows: 1 invalid_input, " +
                         std::to_string(rows - 1) + " solved"),
            std::string::npos)
      << big.err;
  // Memory does not grow with the row count: a million rows need no more than a thousand do,
  // give or take 8 MiB (allocator noise). ASan's quarantine holds freed blocks, so not there.
  RecordProperty("max_rss_kb_1000_rows", static_cast<int>(small.max_rss_kb));
  RecordProperty("max_rss_kb", static_cast<int>(big.max_rss_kb));
  if (!kSanitized) {
    EXPECT_LT(big.max_rss_kb - small.max_rss_kb, 8 * 1024)
        << rows << " rows: " << big.max_rss_kb << " KiB, 1000 rows: " << small.max_rss_kb << " KiB";
  }
}

TEST(HugeInput, OverlongLineIsABadRowNotAMemoryHog) {
  // In the library: the long line becomes one record with an error; the lines around it read on.
  std::istringstream in("1,2,3\n" + std::string(3 * kCsvMaxLineBytes, '7') + "\n4,5,6\n" +
                        std::string(kCsvMaxLineBytes, '8'));
  CsvReader reader(in);
  CsvRecord r;
  ASSERT_TRUE(reader.next(r));
  EXPECT_EQ(r.line, 1);
  EXPECT_TRUE(r.error.empty());
  ASSERT_TRUE(reader.next(r));
  EXPECT_EQ(r.line, 2);
  EXPECT_EQ(r.error, "the line is longer than 1048576 bytes: not read");
  ASSERT_TRUE(reader.next(r));
  EXPECT_EQ(r.line, 3);
  EXPECT_EQ(r.cells, (std::vector<std::string>{"4", "5", "6"}));
  ASSERT_TRUE(reader.next(r));  // exactly the limit, no newline: still read
  EXPECT_EQ(r.line, 4);
  EXPECT_TRUE(r.error.empty());
  EXPECT_EQ(r.cells.front().size(), kCsvMaxLineBytes);
  EXPECT_FALSE(reader.next(r));

  // Through the command: 64 MiB without a newline, then a good row.
  const long line_bytes = 64L << 20;
  long sent = 0;
  bool tail_sent = false;
  Tally tally;
  auto chunk = [&](std::string& out) {
    if (sent < line_bytes) {
      out.assign(1 << 16, '9');
      sent += 1 << 16;
      return true;
    }
    if (tail_sent) return false;
    out = "\n0,450,310\n";
    tail_sent = true;
    return true;
  };
  auto line = [&](const std::string& text) {
    if (text.rfind("solved,", 0) == 0)
      ++tally.solved;
    else if (text.rfind("invalid_input,", 0) == 0)
      ++tally.invalid;
  };
  // A run of one row first: the peak it reports is the baseline (a forked child's peak counts the
  // pages of the test process it was forked from, 400 MB when every test runs in one process).
  bool one_sent = false;
  auto one_row = [&](std::string& out) {
    if (one_sent) return false;
    out = "0,450,310\n";
    one_sent = true;
    return true;
  };
  const testing::CliRun base =
      testing::run_cli_streaming({"ik", "--csv", "-"}, one_row, [](const std::string&) {});
  ASSERT_EQ(base.code, 0) << base.err;
  const testing::CliRun r2 = testing::run_cli_streaming({"ik", "--csv", "-"}, chunk, line);
  EXPECT_EQ(r2.code, 2);
  EXPECT_EQ(tally.invalid, 1);
  EXPECT_EQ(tally.solved, 1);
  EXPECT_NE(r2.err.find("<stdin>: line 1, the line is longer than 1048576 bytes: not read"),
            std::string::npos)
      << r2.err.substr(0, 400);
  if (!kSanitized) {
    EXPECT_LT(r2.max_rss_kb - base.max_rss_kb, 32 * 1024);  // far below the 64 MiB it was sent
  }
}

// A URDF chain of 20000 links (4 MB) loads in seconds: choosing the default tip and listing the
// leaves walk the tree once, not once per link (which took minutes; the ctest timeout catches it).
TEST(HugeInput, LongUrdfChainLoadsInLinearishTime) {
  const int n = kSanitized ? 5000 : 20000;
  std::string xml = "<robot name=\"long\"><link name=\"l0\"/>\n";
  for (int i = 1; i <= n; ++i) {
    const std::string s = std::to_string(i), p = std::to_string(i - 1);
    xml += "<link name=\"l" + s + "\"/><joint name=\"j" + s +
           "\" type=\"revolute\"><parent link=\"l" + p + "\"/><child link=\"l" + s +
           "\"/><origin xyz=\"0 0 0.01\"/><axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" "
           "effort=\"1\" velocity=\"1\"/></joint>\n";
  }
  xml += "</robot>\n";
  const UrdfTree tree = inspect_urdf_string(xml, "long.urdf");
  EXPECT_EQ(tree.leaf_links(), std::vector<std::string>{"l" + std::to_string(n)});
  const Model model = load_urdf_string(xml, {}, "long.urdf");
  EXPECT_EQ(model.dof(), n);
  EXPECT_EQ(model.frames().back().name, "l" + std::to_string(n));
}

}  // namespace
}  // namespace armkin
