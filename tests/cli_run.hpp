#pragma once
// Running the built armkin binary (ARMKIN_CLI) from a test: exit code, stdout, stderr and the peak
// memory of the run; stdin from a string or streamed from a generator (for inputs of millions of
// rows that are never held in memory).
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace armkin::testing {

/// What one run of armkin gave.
struct CliRun {
  int code = -1;        ///< exit status; -1 when it did not exit normally (a signal)
  std::string out;      ///< stdout (only its line count when streaming, see run_streaming)
  std::string err;      ///< stderr
  long max_rss_kb = 0;  ///< peak resident memory of the armkin process, KiB (getrusage)
  long out_lines = 0;   ///< lines written to stdout
};

/// Runs `armkin args...` (no shell) with `stdin_text` as its input and waits for it.
CliRun run_cli(const std::vector<std::string>& args, const std::string& stdin_text = "");

/// Runs `armkin args...` with stdin fed by `next_chunk` (called until it returns false; it fills
/// the string with the next bytes). stdout is read as it comes and handed line by line to
/// `on_line` (not kept); stderr is kept.
CliRun run_cli_streaming(const std::vector<std::string>& args,
                         const std::function<bool(std::string&)>& next_chunk,
                         const std::function<void(const std::string&)>& on_line);

/// A fresh folder under the system's temporary directory, removed by the destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  /// Path of `name` inside the folder.
  std::string path(const std::string& name) const;
  /// Writes `text` to `name` and returns its path.
  std::string write(const std::string& name, const std::string& text) const;

 private:
  std::filesystem::path dir_;
};

}  // namespace armkin::testing
