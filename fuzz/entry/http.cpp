// Fuzz target "http": a driver of armkin serve's HTTP layer (cli/http_server.hpp). One server runs
// in-process on a loopback port; each input becomes up to four requests on one connection
// (pipelined), with Content-Length right, wrong or huge, chunked bodies with good, bad and huge
// chunk sizes, Expect: 100-continue, hostile Host and Origin headers, sent in pieces with short
// pauses (a slow client). Checks that every answer is an HTTP/1.1 status line with an expected
// code and that the server answers a normal request at once afterwards (nothing stalls it).
#include <arpa/inet.h>
#include <fmt/format.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "../fuzz_input.hpp"
#include "../fuzz_targets.hpp"
#include "http_server.hpp"

namespace armkin::fuzz {

namespace {

/// The server, started on first use and left running for the fuzzing process's life.
class Harness {
 public:
  Harness() {
    cli::HttpLimits limits;
    limits.request_time = std::chrono::milliseconds(400);  // short, so slow inputs stay cheap
    limits.read_idle = std::chrono::milliseconds(200);
    limits.max_body_bytes = 4096;
    limits.max_request_bytes = 8192 + 4096;
    server_ = std::make_unique<cli::HttpServer>(limits);
    const cli::HostPolicy policy{"127.0.0.1", {}, {}};
    server_->set_pre_routing_handler([policy](const httplib::Request& req, httplib::Response& res) {
      if (policy.allows(req)) {
        return httplib::Server::HandlerResponse::Unhandled;
      }
      res.status = 403;
      cli::close_connection_after_response();
      return httplib::Server::HandlerResponse::Handled;
    });
    server_->route_all(
        [](const httplib::Request& req, const std::string& body, httplib::Response& res) {
          res.set_content(fmt::format("{} {} {}", req.method, req.path, body.size()), "text/plain");
        });
    port_ = server_->bind("127.0.0.1", 0);
    expect(port_ > 0, "the fuzz server cannot bind a loopback port");
    thread_ = std::thread([this] { server_->listen_after_bind(); });
    for (int i = 0; i < 200 && !server_->is_running(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  ~Harness() {
    server_->shutdown();
    thread_.join();
  }
  int port() const { return port_; }

 private:
  std::unique_ptr<cli::HttpServer> server_;
  std::thread thread_;
  int port_ = 0;
};

int connect_to(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

void send_bytes(int fd, const std::string& data) {
  size_t sent = 0;
  while (sent < data.size()) {
    pollfd p{fd, POLLOUT, 0};
    if (::poll(&p, 1, 500) <= 0) return;
    const ssize_t n = ::send(fd, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) return;
    sent += static_cast<size_t>(n);
  }
}

/// What the server sends until it closes or is silent for `idle_ms`.
std::string receive(int fd, int idle_ms) {
  std::string got;
  for (;;) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, idle_ms) <= 0) break;
    char buffer[4096];
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n <= 0) break;
    got.append(buffer, static_cast<size_t>(n));
  }
  return got;
}

std::string generated_request(FuzzInput& in) {
  static constexpr const char* kMethods[] = {"GET", "POST", "PUT", "DELETE", "OPTIONS", "BREW", ""};
  static constexpr const char* kHosts[] = {
      "127.0.0.1", "localhost:1", "evil.example.com",
      "",          "[::1]:80",    "127.0.0.1\r\nHost: evil.example.com"};
  static constexpr const char* kOrigins[] = {"", "http://127.0.0.1", "http://evil.example.com",
                                             "null"};
  std::string request = kMethods[in.integer(0, 6)];
  request +=
      in.flag() ? " /api/fk" : " /" + std::string(static_cast<size_t>(in.integer(0, 40)), 'a');
  request += in.integer(0, 7) == 0 ? " HTTP/1.0\r\n" : " HTTP/1.1\r\n";
  if (const int h = in.integer(0, 6); h < 6) request += fmt::format("Host: {}\r\n", kHosts[h]);
  if (const int o = in.integer(0, 3); o > 0) request += fmt::format("Origin: {}\r\n", kOrigins[o]);
  if (in.integer(0, 5) == 0) request += "Expect: 100-continue\r\n";
  const int body_size = in.integer(0, 6000);
  const std::string body(static_cast<size_t>(body_size), 'x');
  switch (in.integer(0, 3)) {
    case 0:  // no body
      return request + "\r\n";
    case 1: {  // Content-Length: right, short, long or huge
      static constexpr const char* kLengths[] = {"", "0", "99999999999999999999", "-1"};
      const int which = in.integer(0, 3);
      request += fmt::format("Content-Length: {}\r\n\r\n",
                             which == 0 ? std::to_string(body.size()) : kLengths[which]);
      return request + body;
    }
    case 2: {  // chunked, in chunks of a fuzzed size, sometimes with a bad or huge size line
      request += "Transfer-Encoding: chunked\r\n\r\n";
      const size_t chunk = static_cast<size_t>(in.integer(1, 2048));
      for (size_t at = 0; at < body.size(); at += chunk) {
        const size_t n = std::min(chunk, body.size() - at);
        switch (in.integer(0, 7)) {
          case 0:
            request += "zz\r\n";
            break;
          case 1:
            request += "ffffffffffffffffff\r\n";
            break;
          default:
            request += fmt::format("{:x}\r\n", n);
            break;
        }
        request += body.substr(at, n) + "\r\n";
      }
      return request + (in.flag() ? "0\r\n\r\n" : "");
    }
    default:  // raw fuzz bytes after the headers
      request += "\r\n";
      for (int i = in.integer(0, 64); i > 0; --i) request += static_cast<char>(in.byte());
      return request;
  }
}

}  // namespace

void fuzz_http(const std::uint8_t* data, std::size_t size) {
  static Harness harness;
  FuzzInput in(data, size);
  const int fd = connect_to(harness.port());
  expect(fd >= 0, "cannot connect to the fuzz server");
  std::string all;
  for (int r = in.integer(1, 4); r > 0; --r) all += generated_request(in);
  // Sent in pieces, a few of them after a pause of some milliseconds (at most kPauses, so that
  // one input costs tens of milliseconds, not seconds: tiny pieces of a long body would otherwise
  // pause thousands of times).
  constexpr int kPauses = 4;
  const size_t piece = static_cast<size_t>(in.integer(1, 4096));
  int pauses = 0;
  for (size_t at = 0; at < all.size(); at += piece) {
    send_bytes(fd, all.substr(at, piece));
    if (pauses < kPauses && in.integer(0, 7) == 0) {
      ++pauses;
      std::this_thread::sleep_for(std::chrono::milliseconds(in.integer(1, 20)));
    }
  }
  const std::string answer = receive(fd, 50);
  ::close(fd);
  // Every answer starts with a status line of a code the server gives.
  for (size_t at = answer.find("HTTP/1."); at != std::string::npos;
       at = answer.find("HTTP/1.", at + 1)) {
    if (answer.size() < at + 12) break;  // cut off by the 50 ms idle wait: nothing to judge
    const std::string code = answer.substr(at + 9, 3);
    expect(code == "200" || code == "100" || code == "400" || code == "403" || code == "404" ||
               code == "405" || code == "413" || code == "414" || code == "500" || code == "501",
           fmt::format("unexpected status '{}' in '{}'", code, answer.substr(at, 80)));
  }
  // The server still answers a normal request at once.
  const int check = connect_to(harness.port());
  expect(check >= 0, "the server stopped accepting");
  send_bytes(check, "GET /ok HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
  const std::string ok = receive(check, 2000);
  ::close(check);
  expect(ok.rfind("HTTP/1.1 200", 0) == 0,
         fmt::format("a normal request got '{}'", ok.substr(0, 80)));
}

}  // namespace armkin::fuzz
