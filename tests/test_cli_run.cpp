// The helper of cli_run.hpp (fork, exec, pipes, wait4), and a test of the helper itself.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <fstream>
#include <system_error>

#include "cli_run.hpp"

namespace armkin::testing {

namespace {

void check(bool ok, const char* what) {
  if (!ok) throw std::system_error(errno, std::generic_category(), what);
}

/// argv for execv: ARMKIN_CLI then `args`.
std::vector<char*> argv_of(const std::vector<std::string>& args, std::string& program) {
  program = ARMKIN_CLI;
  std::vector<char*> argv{program.data()};
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  return argv;
}

/// Writes as much of `pending` as the pipe takes now; false once the reader has gone.
bool write_some(int fd, std::string& pending) {
  const ssize_t n = ::write(fd, pending.data(), pending.size());
  if (n < 0) return errno == EAGAIN || errno == EINTR;
  pending.erase(0, static_cast<size_t>(n));
  return true;
}

CliRun run(const std::vector<std::string>& args,
           const std::function<bool(std::string&)>& next_chunk,
           const std::function<void(const std::string&)>& on_line, bool keep_out) {
  // A reader that goes away must not kill the test with SIGPIPE.
  static const bool ignored = [] { return ::signal(SIGPIPE, SIG_IGN) != SIG_ERR; }();
  (void)ignored;
  int in[2], out[2], err[2];
  check(::pipe(in) == 0 && ::pipe(out) == 0 && ::pipe(err) == 0, "pipe");
  std::string program;
  std::vector<char*> argv = argv_of(args, program);
  const pid_t pid = ::fork();
  check(pid >= 0, "fork");
  if (pid == 0) {
    ::dup2(in[0], 0);
    ::dup2(out[1], 1);
    ::dup2(err[1], 2);
    for (int fd : {in[0], in[1], out[0], out[1], err[0], err[1]}) ::close(fd);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(in[0]);
  ::close(out[1]);
  ::close(err[1]);
  for (int fd : {in[1], out[0], err[0]}) ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);

  CliRun r;
  std::string pending, line_buffer;
  bool input_open = true, out_open = true, err_open = true;
  char buffer[1 << 16];
  while (out_open || err_open) {
    if (input_open && pending.empty() && !next_chunk(pending)) {
      ::close(in[1]);
      input_open = false;
    }
    pollfd fds[3];
    nfds_t n = 0;
    if (out_open) fds[n++] = {out[0], POLLIN, 0};
    if (err_open) fds[n++] = {err[0], POLLIN, 0};
    if (input_open) fds[n++] = {in[1], POLLOUT, 0};
    if (::poll(fds, n, -1) < 0) {
      check(errno == EINTR, "poll");
      continue;
    }
    for (nfds_t k = 0; k < n; ++k) {
      if (fds[k].revents == 0) continue;
      if (fds[k].fd == in[1]) {
        if (!write_some(in[1], pending)) {  // armkin closed its input: stop feeding it
          ::close(in[1]);
          input_open = false;
        }
        continue;
      }
      const ssize_t got = ::read(fds[k].fd, buffer, sizeof buffer);
      if (got < 0 && (errno == EAGAIN || errno == EINTR)) continue;
      if (got <= 0) {
        ::close(fds[k].fd);
        (fds[k].fd == out[0] ? out_open : err_open) = false;
        continue;
      }
      const std::string_view chunk(buffer, static_cast<size_t>(got));
      if (fds[k].fd == err[0]) {
        r.err.append(chunk);
        continue;
      }
      if (keep_out) r.out.append(chunk);
      for (char c : chunk) {
        if (c != '\n') {
          line_buffer += c;
          continue;
        }
        ++r.out_lines;
        if (on_line) on_line(line_buffer);
        line_buffer.clear();
      }
    }
  }
  if (input_open) ::close(in[1]);
  int status = 0;
  rusage usage{};
  check(::wait4(pid, &status, 0, &usage) == pid, "wait4");
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.max_rss_kb = usage.ru_maxrss;
  return r;
}

}  // namespace

CliRun run_cli(const std::vector<std::string>& args, const std::string& stdin_text) {
  bool sent = false;
  return run(
      args,
      [&](std::string& chunk) {
        if (sent) return false;
        chunk = stdin_text;
        sent = true;
        return !chunk.empty();
      },
      nullptr, true);
}

CliRun run_cli_streaming(const std::vector<std::string>& args,
                         const std::function<bool(std::string&)>& next_chunk,
                         const std::function<void(const std::string&)>& on_line) {
  return run(args, next_chunk, on_line, false);
}

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  dir_ = std::filesystem::temp_directory_path() /
         ("armkin_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  std::filesystem::create_directories(dir_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

std::string TempDir::path(const std::string& name) const {
  return (dir_ / name).string();
}

std::string TempDir::write(const std::string& name, const std::string& text) const {
  std::ofstream(path(name), std::ios::binary) << text;
  return path(name);
}

namespace {

TEST(CliRun, CapturesCodeOutputErrorsAndMemory) {
  const CliRun ok = run_cli({"fk", "0", "0", "0"});
  EXPECT_EQ(ok.code, 0);
  EXPECT_NE(ok.out.find("pose of frame 'tool'"), std::string::npos) << ok.out;
  EXPECT_GT(ok.out_lines, 3);
  EXPECT_GT(ok.max_rss_kb, 0);
  const CliRun bad = run_cli({"fk", "1"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("expected 3 joint values"), std::string::npos) << bad.err;
  // stdin reaches the program.
  const CliRun piped = run_cli({"ik", "--csv", "-"}, "0,450,310\n");
  EXPECT_EQ(piped.code, 0) << piped.err;
  EXPECT_EQ(piped.out_lines, 2) << piped.out;
}

}  // namespace
}  // namespace armkin::testing
