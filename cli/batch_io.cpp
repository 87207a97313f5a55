#include "batch_io.hpp"

#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <system_error>

#include "output.hpp"

namespace armkin::cli {

std::size_t batch_block_rows(const CsvInput& input) {
  return input.file == nullptr && isatty(STDIN_FILENO) ? 1 : kBatchBlockRows;
}

std::size_t read_csv_block(NumericCsvReader& reader, std::vector<NumericRow>& rows,
                           const CsvInput& input) {
  std::size_t k = 0;
  while (k < rows.size() && read_csv_row(reader, rows[k], input)) ++k;
  return k;
}

namespace {
/// Most threads --threads takes (a guard against a typo starting thousands of threads).
constexpr int kMaxThreads = 1024;
}  // namespace

void add_threads_option(CLI::App& app, int& threads) {
  app.add_option("--threads", threads,
                 "batch: threads that solve the rows (default 0: every core; 1: this thread "
                 "only); the output is the same for any count")
      ->type_name("N")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            int n = -1;
            const char* end = text.data() + text.size();
            const auto [ptr, ec] = std::from_chars(text.data(), end, n);
            if (ec == std::errc() && ptr == end && n >= 0 && n <= kMaxThreads) return "";
            return fmt::format("expected a thread count from 0 (every core) to {}, got '{}'",
                               kMaxThreads, text);
          },
          "", "thread count"));
}

std::string batch_help_text() {
  return fmt::format(
      "A batch streams: rows are read, solved on --threads threads and printed in blocks of {}\n"
      "rows, in input order and the same for any thread count, so memory stays bounded for any\n"
      "input. When stderr is a terminal, a progress line there shows the rows done, rows/s and,\n"
      "for a regular file, the share read and the time left; it is cleared at the end. Nothing\n"
      "is shown when stderr is not a terminal.\n",
      kBatchBlockRows);
}

BatchOptions batch_options(int threads) {
  BatchOptions options;
  options.threads = threads;
  return options;
}

namespace {

/// "12 s", "3 min 05 s", "2 h 07 min".
std::string duration_text(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  if (s < 60) return fmt::format("{} s", s);
  if (s < 3600) return fmt::format("{} min {:02} s", s / 60, s % 60);
  return fmt::format("{} h {:02} min", s / 3600, (s % 3600) / 60);
}

/// 950, 12.3k, 4.56M.
std::string count_text(double value) {
  if (value < 1e4) return fmt::format("{:.0f}", value);
  if (value < 1e6) return fmt::format("{:.1f}k", value / 1e3);
  return fmt::format("{:.2f}M", value / 1e6);
}

}  // namespace

BatchProgress::BatchProgress(const CsvInput& input, std::string command)
    : input_(input), command_(std::move(command)) {
  const bool typed = input.file == nullptr && isatty(STDIN_FILENO);
  enabled_ = isatty(STDERR_FILENO) && !typed;
  if (!enabled_) return;
  if (const char* text = std::getenv("ARMKIN_PROGRESS_INTERVAL")) {
    char* end = nullptr;
    const double value = std::strtod(text, &end);
    if (end != text && std::isfinite(value) && value >= 0.0) interval_s_ = value;
  }
  struct stat st {};
  const bool regular = input.file != nullptr ? ::stat(input.name.c_str(), &st) == 0
                                             : ::fstat(STDIN_FILENO, &st) == 0;
  if (regular && S_ISREG(st.st_mode) && st.st_size > 0) total_bytes_ = st.st_size;
  start_ = last_ = std::chrono::steady_clock::now();
}

BatchProgress::~BatchProgress() {
  finish();
}

std::int64_t BatchProgress::bytes_read() const {
  if (total_bytes_ < 0) return -1;
  if (input_.file != nullptr) {
    const std::streampos at = input_.file->tellg();
    return at < 0 ? total_bytes_ : static_cast<std::int64_t>(at);
  }
  // stdin redirected from a file: the descriptor's offset (ahead by what the stream buffered).
  const off_t at = ::lseek(STDIN_FILENO, 0, SEEK_CUR);
  return at < 0 ? -1 : static_cast<std::int64_t>(at);
}

void BatchProgress::update(long rows) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_).count() < interval_s_) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  std::string text = fmt::format("{}: {} rows", command_, rows);
  if (elapsed > 0.0)
    text += fmt::format(", {} rows/s", count_text(static_cast<double>(rows) / elapsed));
  const std::int64_t done = bytes_read();
  if (done > 0 && total_bytes_ > 0) {
    const double share =
        std::min(1.0, static_cast<double>(done) / static_cast<double>(total_bytes_));
    text += fmt::format(", {:.0f}%", 100.0 * share);
    if (share > 0.0)
      text += fmt::format(", ETA {}", duration_text(elapsed * (1.0 - share) / share));
  }
  std::fflush(stdout);
  set_status_line(text);
}

void BatchProgress::finish() {
  if (enabled_) clear_status_line();
}

}  // namespace armkin::cli
