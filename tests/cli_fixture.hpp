#pragma once
// Test fixture that runs the built `armkin` binary (ARMKIN_CLI) in a temporary folder.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace armkin::testing_cli {

namespace fs = std::filesystem;

struct Outcome {
  int code = -1;
  std::string out;
  std::string err;
};

inline std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::string quoted(const std::string& s) {
  return "'" + s + "'";
}

/// A double as text that reads back exactly.
inline std::string num(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

/// Each test gets its own temporary folder; armkin() runs the CLI with arguments.
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    dir_ = fs::temp_directory_path() /
           ("armkin_cli_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name)) << text;
    return path(name);
  }

  /// Runs a shell command line; `{cli}` is not expanded, use cli() to build it.
  Outcome shell(const std::string& command, const std::string& stdin_text = "") const {
    const std::string in = stdin_text.empty() ? "/dev/null" : write("stdin.txt", stdin_text);
    const std::string full = "( " + command + " ) < " + quoted(in) + " > " +
                             quoted(path("stdout.txt")) + " 2> " + quoted(path("stderr.txt"));
    const int status = std::system(full.c_str());
    Outcome r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(path("stdout.txt"));
    r.err = slurp(path("stderr.txt"));
    return r;
  }

  static std::string cli() { return quoted(ARMKIN_CLI); }

  /// Runs `armkin ARGS`.
  Outcome armkin(const std::string& args, const std::string& stdin_text = "") const {
    Outcome r = shell(cli() + " " + args, stdin_text);
    EXPECT_EQ(r.out.find("nan"), std::string::npos) << "stdout of `" << args << "`:\n" << r.out;
    return r;
  }

  fs::path dir_;
};

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

inline std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, sep)) cells.push_back(cell);
  if (!line.empty() && line.back() == sep) cells.emplace_back();
  return cells;
}

/// The numbers of one CSV line; a cell that is not a number (a status) reads as NaN.
inline std::vector<double> numbers_of(const std::string& line) {
  std::vector<double> values;
  for (const auto& cell : split(line, ',')) {
    char* end = nullptr;
    const double x = std::strtod(cell.c_str(), &end);
    values.push_back(cell.empty() || *end != '\0' ? NAN : x);
  }
  return values;
}

}  // namespace armkin::testing_cli
