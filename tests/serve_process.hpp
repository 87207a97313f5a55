#pragma once
// `armkin serve` in a child process, for the HTTP tests (test_api.cpp, test_serve_limits.cpp).
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace armkin::cli {

/// `armkin serve --port 0` (and `extra`) in a child process; the URL from its first line of
/// stdout, the port when it is http://127.0.0.1:PORT/.
class ServeProcess {
 public:
  explicit ServeProcess(const std::vector<std::string>& extra = {}) {
    err_path_ = std::filesystem::temp_directory_path() /
                ("armkin_serve_test_" + std::to_string(::getpid()) + "_" +
                 std::to_string(counter_++) + ".err");
    // Everything the child needs is made before fork: it only redirects and execs.
    std::vector<std::string> args = {ARMKIN_CLI, "serve", "--port", "0"};
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int err = ::open(err_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    int out[2];
    if (err < 0 || ::pipe(out) != 0)
      throw std::runtime_error("cannot make the pipe or stderr file");
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(out[1], STDOUT_FILENO);
      ::dup2(err, STDERR_FILENO);
      ::close(out[0]);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    ::close(err);
    ::close(out[1]);
    std::string line;
    char c = 0;
    while (::read(out[0], &c, 1) == 1 && c != '\n') line += c;
    ::close(out[0]);
    url_ = line;
    const size_t colon = line.rfind(':');
    if (line.rfind("http://127.0.0.1:", 0) == 0 && colon != std::string::npos) {
      port_ = std::atoi(line.c_str() + colon + 1);
    }
  }
  ~ServeProcess() {
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    std::error_code ec;
    std::filesystem::remove(err_path_, ec);
  }
  ServeProcess(const ServeProcess&) = delete;
  ServeProcess& operator=(const ServeProcess&) = delete;

  const std::string& url() const { return url_; }
  int port() const { return port_; }
  std::string stderr_text() const {
    std::ifstream in(err_path_);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }

  /// Sends `signal` and waits up to 10 s; the exit code, or -1 if it did not exit normally.
  int stop(int signal) {
    ::kill(pid_, signal);
    for (int i = 0; i < 1000; ++i) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        reaped_ = true;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return -1;
  }

 private:
  static inline int counter_ = 0;
  pid_t pid_ = -1;
  bool reaped_ = false;
  int port_ = 0;
  std::string url_;
  std::filesystem::path err_path_;
};

}  // namespace armkin::cli
