// Huge input: a million-row CSV with one bad row, generated on the fly and piped into
// `armkin ik --csv -`, streams through in bounded memory and keeps every good row.
// ARMKIN_HUGE_ROWS overrides the row count (e.g. 10000000 for the 1e7 check of docs/bad-input.md).
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "cli_run.hpp"

namespace armkin {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;  // ASan: slower, and its allocator keeps freed memory a while
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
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
    if (text.rfind("status", 0) == 0) ++tally.header;
    else if (text.rfind("solved,", 0) == 0) ++tally.solved;
    else if (text.rfind("invalid_input,", 0) == 0) ++tally.invalid;
    else ++tally.other;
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
        << rows << " rows: " << big.max_rss_kb << " KiB, 1000 rows: " << small.max_rss_kb
        << " KiB";
  }
}

}  // namespace
}  // namespace armkin
