#pragma once
// What fk --csv and ik --csv share: reading rows in blocks, --threads, and the progress line.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "armkin/io/csv.hpp"
#include "armkin/parallel.hpp"
#include "common.hpp"

namespace armkin::cli {

/// Rows a batch reads, solves (on every thread) and prints at a time: memory stays bounded for
/// any input length.
inline constexpr std::size_t kBatchBlockRows = 4096;

/// How fk --csv and ik --csv spread the formatting of a block's rows over threads: at least 256
/// rows a thread (a row takes ~1 us to format; a thread ~20 us to start).
inline constexpr ParallelGrain kFormatGrain{256, 1};

/// Rows per block for `input`: 1 when it is a terminal (each typed row is answered at once),
/// else kBatchBlockRows.
std::size_t batch_block_rows(const CsvInput& input);

/// Reads up to rows.size() data rows into rows[0, k) and returns k; k < rows.size() only at the
/// end of the input. A bad header throws Error naming the input (as read_csv_row).
std::size_t read_csv_block(NumericCsvReader& reader, std::vector<NumericRow>& rows,
                           const CsvInput& input);

/// Adds --threads N to a batch subcommand (0, the default: every core; 1: no worker thread).
void add_threads_option(CLI::App& app, int& threads);

/// Lines for the --help footer of a batch command: streaming, --threads, the progress line.
std::string batch_help_text();

/// BatchOptions for --threads.
BatchOptions batch_options(int threads);

/// Progress of a batch on stderr, only when stderr is a terminal and the input is not typed on
/// one: rows done, rows per second and, when the input is a regular file (a path, or stdin
/// redirected from one), the share read and the time left. Redrawn in place at most every 0.25 s
/// (ARMKIN_PROGRESS_INTERVAL seconds when set), cleared at the end; silent otherwise.
class BatchProgress {
 public:
  BatchProgress(const CsvInput& input, std::string command);
  ~BatchProgress();
  BatchProgress(const BatchProgress&) = delete;
  BatchProgress& operator=(const BatchProgress&) = delete;

  /// `rows` rows are done; redraws when the interval has passed.
  void update(long rows);
  /// Clears the line (also done by the destructor).
  void finish();
  bool enabled() const { return enabled_; }

 private:
  /// Bytes of the input read so far, or -1 when unknown.
  std::int64_t bytes_read() const;

  const CsvInput& input_;
  std::string command_;
  bool enabled_ = false;
  std::int64_t total_bytes_ = -1;  ///< size of a regular file, else -1
  double interval_s_ = 0.25;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace armkin::cli
