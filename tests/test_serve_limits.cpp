// `armkin serve` under hostile and heavy use, over loopback: a port in use, Host and Origin
// checks, chunked bodies over the limit, slow clients, pipelining, a prompt stop, and a short
// load test of keep-alive and fresh connections (every answer checked). Each test runs in a few
// seconds; ARMKIN_SERVE_LOAD_SECONDS raises the load test's duration.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "armkin/robots/rrp.hpp"
#include "cli_run.hpp"
#include "http_server.hpp"
#include "serve_process.hpp"

namespace armkin::cli {
namespace {

using nlohmann::json;
using testing::TempDir;
using Clock = std::chrono::steady_clock;

/// A raw TCP connection to 127.0.0.1:port, for requests httplib's client would not send.
class RawClient {
 public:
  explicit RawClient(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0;
    const int yes = 1;
    ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof(yes));
  }
  ~RawClient() { ::close(fd_); }
  RawClient(const RawClient&) = delete;
  RawClient& operator=(const RawClient&) = delete;

  bool connected() const { return connected_; }
  /// Sends all of `data`; false when the server closed the connection or stopped reading
  /// (nothing taken for `timeout_ms`).
  bool send_all(const std::string& data, int timeout_ms = 2000) {
    size_t sent = 0;
    while (sent < data.size()) {
      pollfd p{fd_, POLLOUT, 0};
      if (::poll(&p, 1, timeout_ms) <= 0 || (p.revents & (POLLERR | POLLHUP)) != 0) return false;
      const ssize_t n = ::send(fd_, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) return false;
      sent += static_cast<size_t>(n);
    }
    return true;
  }
  /// What arrives within `timeout_ms` (until the server closes, or `until` appears `count` times).
  std::string receive(int timeout_ms, const std::string& until = "", int count = 1) {
    std::string got;
    const auto end = Clock::now() + std::chrono::milliseconds(timeout_ms);
    while (Clock::now() < end) {
      if (!until.empty() && occurrences(got, until) >= count) break;
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now());
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count()) + 1) <= 0) break;
      char buffer[4096];
      const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
      if (n <= 0) break;
      got.append(buffer, static_cast<size_t>(n));
    }
    return got;
  }
  /// Whether the server closed the connection within `timeout_ms` (reading and dropping data).
  bool closed_within(int timeout_ms) {
    const auto end = Clock::now() + std::chrono::milliseconds(timeout_ms);
    while (Clock::now() < end) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 50) > 0) {
        char buffer[4096];
        if (::recv(fd_, buffer, sizeof buffer, 0) <= 0) return true;
      }
    }
    return false;
  }

  static int occurrences(const std::string& text, const std::string& what) {
    int n = 0;
    for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  }

 private:
  int fd_ = -1;
  bool connected_ = false;
};

std::string slurp_file(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string status_line(const std::string& response) {
  return response.substr(0, response.find("\r\n"));
}

std::string fk_request(int port, const std::string& extra_headers = "") {
  const std::string body = R"({"q": [130, 10, 20]})";
  return "POST /api/fk HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
         "\r\nContent-Type: application/json\r\n" + extra_headers +
         "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
}

/// The z (mm) that /api/fk must answer for q = (130 deg, 10 deg, 20 mm) on the default RRP arm.
double expected_fk_z_mm() {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  return 1e3 * rrp_tool_position({}, {130 * kDeg, 10 * kDeg, 0.02}).z();
}

bool fk_answer_is_right(const std::string& body) {
  try {
    return std::abs(json::parse(body)["position"][2].get<double>() - expected_fk_z_mm()) < 1e-9;
  } catch (const std::exception&) {
    return false;
  }
}

TEST(ServeLimits, APortInUseIsAnErrorAndExit2) {
  ServeProcess first;
  ASSERT_GT(first.port(), 0) << first.stderr_text();
  TempDir dir;
  const std::string err = dir.path("second.err");
  // `timeout` ends a second server that (wrongly) shares the port: exit 124, not 2.
  const std::string command = "timeout 10 '" + std::string(ARMKIN_CLI) + "' serve --port " +
                              std::to_string(first.port()) + " >/dev/null 2>'" + err + "'";
  const int status = std::system(command.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string message = slurp_file(err);
  EXPECT_NE(message.find("port " + std::to_string(first.port()) + ": the port is in use"),
            std::string::npos)
      << message;
  // The first one still serves, alone.
  httplib::Client client("127.0.0.1", first.port());
  auto model = client.Get("/api/model");
  ASSERT_TRUE(model);
  EXPECT_EQ(model->status, 200);
  EXPECT_EQ(first.stop(SIGTERM), 0);
}

TEST(ServeLimits, HostAndOriginOfAnotherSiteGet403) {
  ServeProcess server({"--allow-host", "armkin.test", "--allow-origin", "http://viewer.test:9"});
  ASSERT_GT(server.port(), 0) << server.stderr_text();
  const std::string port = std::to_string(server.port());
  const auto answer = [&](const std::string& host, const std::string& origin) {
    RawClient raw(server.port());
    const std::string body = R"({"q": [130, 10, 20]})";
    std::string request = "POST /api/fk HTTP/1.1\r\nHost: " + host +
                          "\r\nContent-Type: text/plain\r\nConnection: close\r\n";
    if (!origin.empty()) request += "Origin: " + origin + "\r\n";
    request += "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
    EXPECT_TRUE(raw.send_all(request));
    return raw.receive(5000);
  };
  // DNS rebinding: a page of evil.example.com that resolves to 127.0.0.1.
  const std::string rebound = answer("evil.example.com:" + port, "");
  EXPECT_EQ(status_line(rebound), "HTTP/1.1 403 Forbidden") << rebound;
  EXPECT_NE(rebound.find("evil.example.com"), std::string::npos);
  // A cross-origin text/plain POST (no preflight) from another site is refused, not processed.
  const std::string cross = answer("127.0.0.1:" + port, "http://evil.example.com");
  EXPECT_EQ(status_line(cross), "HTTP/1.1 403 Forbidden") << cross;
  EXPECT_EQ(cross.find("position"), std::string::npos);
  // Another port of this machine is another origin too.
  EXPECT_EQ(status_line(answer("127.0.0.1:" + port, "http://127.0.0.1:1")),
            "HTTP/1.1 403 Forbidden");
  // This server's own names and origin, and what the options allow.
  for (const auto& [host, origin] : std::vector<std::pair<std::string, std::string>>{
           {"127.0.0.1:" + port, ""},
           {"localhost:" + port, "http://localhost:" + port},
           {"127.0.0.1:" + port, "http://127.0.0.1:" + port},
           {"[::1]:" + port, ""},
           {"armkin.test:" + port, ""},
           {"ARMKIN.test", "http://viewer.test:9"}}) {
    const std::string ok = answer(host, origin);
    EXPECT_EQ(status_line(ok), "HTTP/1.1 200 OK") << host << " " << origin << "\n" << ok;
  }
  EXPECT_EQ(server.stop(SIGTERM), 0);
}

TEST(ServeLimits, HostPolicyRules) {
  const HostPolicy policy{"0.0.0.0", {"robot.lan"}, {"https://tool.lan"}};
  EXPECT_TRUE(policy.allows("", ""));  // HTTP/1.0 without Host: not a browser
  EXPECT_TRUE(policy.allows("192.168.1.20:8080", "http://192.168.1.20:8080"));
  EXPECT_TRUE(policy.allows("robot.lan:8080", "https://tool.lan"));
  EXPECT_FALSE(policy.allows("robot.lan.evil.com", ""));
  EXPECT_FALSE(policy.allows("localhost.evil.com:8080", ""));
  EXPECT_FALSE(policy.allows("192.168.1.20:8080", "null"));
  EXPECT_FALSE(policy.allows("192.168.1.20:8080", "http://192.168.1.20:8081"));
  EXPECT_FALSE(policy.allows("[::1", ""));
}

TEST(ServeLimits, ChunkedBodiesAreBoundedLikeOthers) {
  ServeProcess server;
  ASSERT_GT(server.port(), 0) << server.stderr_text();
  RawClient raw(server.port());
  ASSERT_TRUE(raw.connected());
  ASSERT_TRUE(
      raw.send_all("POST /api/ik HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: "
                   "application/json\r\nTransfer-Encoding: chunked\r\n\r\n"));
  // Up to 1024 chunks of 64 KiB (64 MiB): the server answers 413 and stops reading after 1 MiB
  // (what the sockets' buffers hold aside, the sends then fail).
  const std::string chunk = "10000\r\n" + std::string(0x10000, ' ') + "\r\n";
  int sent = 0;
  while (sent < 1024 && raw.send_all(chunk, 1000)) ++sent;
  const std::string response = raw.receive(5000, "\r\n\r\n");
  EXPECT_EQ(status_line(response), "HTTP/1.1 413 Payload Too Large") << response;
  EXPECT_LT(sent, 1024) << "the server read 64 MiB of a chunked body";
  EXPECT_TRUE(raw.closed_within(3000));
  // It still serves.
  httplib::Client client("127.0.0.1", server.port());
  auto fk = client.Post("/api/fk", R"({"q": [130, 10, 20]})", "application/json");
  ASSERT_TRUE(fk);
  EXPECT_TRUE(fk_answer_is_right(fk->body)) << fk->body;
  EXPECT_EQ(server.stop(SIGTERM), 0);
}

TEST(ServeLimits, PipelinedRequestsAreAnsweredInOrder) {
  ServeProcess server;
  ASSERT_GT(server.port(), 0) << server.stderr_text();
  RawClient raw(server.port());
  const std::string three = fk_request(server.port()) + fk_request(server.port()) +
                            "GET /api/model HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  ASSERT_TRUE(raw.send_all(three));
  const std::string responses = raw.receive(5000, "HTTP/1.1 200 OK", 3);
  EXPECT_EQ(RawClient::occurrences(responses, "HTTP/1.1 200 OK"), 3) << responses;
  EXPECT_EQ(RawClient::occurrences(responses, "\"relative_to\""), 2) << responses;  // two fk
  EXPECT_EQ(server.stop(SIGTERM), 0);
}

TEST(ServeLimits, EightSlowClientsDoNotStallOthersAndAStopIsPrompt) {
  ServeProcess server;
  ASSERT_GT(server.port(), 0) << server.stderr_text();
  // Eight clients that send a request one byte at a time, and never finish it.
  std::vector<std::unique_ptr<RawClient>> slow;
  for (int i = 0; i < 8; ++i) {
    slow.push_back(std::make_unique<RawClient>(server.port()));
    ASSERT_TRUE(slow.back()->connected());
  }
  std::atomic<bool> done{false};
  std::thread dribble([&] {
    const std::string request = fk_request(server.port());
    for (size_t i = 0; i < request.size() - 1 && !done; ++i) {
      for (auto& client : slow) client->send_all(request.substr(i, 1), 100);
      std::this_thread::sleep_for(std::chrono::milliseconds(150));
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  // Meanwhile a normal client is served, on fresh and kept-alive connections.
  httplib::Client client("127.0.0.1", server.port());
  client.set_keep_alive(true);
  client.set_read_timeout(3, 0);
  for (int i = 0; i < 10; ++i) {
    auto fk = client.Post("/api/fk", R"({"q": [130, 10, 20]})", "application/json");
    ASSERT_TRUE(fk) << "request " << i << ": " << httplib::to_string(fk.error());
    EXPECT_TRUE(fk_answer_is_right(fk->body));
    httplib::Client fresh("127.0.0.1", server.port());
    fresh.set_read_timeout(3, 0);
    auto model = fresh.Get("/api/model");
    ASSERT_TRUE(model) << "request " << i;
    EXPECT_EQ(model->status, 200);
  }
  // SIGTERM with the slow clients still connected: the server is gone within a second.
  const auto before = Clock::now();
  EXPECT_EQ(server.stop(SIGTERM), 0) << server.stderr_text();
  const auto took = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - before);
  EXPECT_LT(took.count(), 1000) << "the server took " << took.count() << " ms to stop";
  done = true;
  dribble.join();
}

TEST(ServeLimits, ASlowRequestIsCutOffAtItsDeadline) {
  ServeProcess server;
  ASSERT_GT(server.port(), 0) << server.stderr_text();
  RawClient raw(server.port());
  ASSERT_TRUE(raw.send_all("GET /api/model HTTP/1.1\r\n"));
  // One byte every 400 ms keeps every single read within its idle limit (2 s); the whole request
  // has 5 s (HttpLimits::request_time), then the connection is closed.
  const auto start = Clock::now();
  bool closed = false;
  while (!closed && Clock::now() - start < std::chrono::seconds(9)) {
    raw.send_all("X", 100);
    closed = raw.closed_within(400);
  }
  EXPECT_TRUE(closed);
  const auto took = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start);
  EXPECT_LT(took.count(), 7000);
  EXPECT_EQ(server.stop(SIGTERM), 0);
}

TEST(ServeLimits, LoadOfEightClientsEveryAnswerChecked) {
  ServeProcess server;
  ASSERT_GT(server.port(), 0) << server.stderr_text();
  const char* env = std::getenv("ARMKIN_SERVE_LOAD_SECONDS");
  const double seconds = env != nullptr ? std::atof(env) : 1.5;
  std::atomic<int> answered{0}, wrong{0};
  std::vector<std::thread> clients;
  const auto end = Clock::now() + std::chrono::milliseconds(static_cast<int>(seconds * 1000));
  for (int c = 0; c < 8; ++c) {
    clients.emplace_back([&, c] {
      const bool keep_alive = c % 2 == 0;  // half keep their connection, half open one each time
      httplib::Client kept("127.0.0.1", server.port());
      kept.set_keep_alive(true);
      while (Clock::now() < end) {
        httplib::Client fresh("127.0.0.1", server.port());
        httplib::Client& client = keep_alive ? kept : fresh;
        client.set_read_timeout(5, 0);
        auto fk = client.Post("/api/fk", R"({"q": [130, 10, 20]})", "application/json");
        if (fk && fk->status == 200 && fk_answer_is_right(fk->body)) {
          ++answered;
        } else {
          ++wrong;
        }
      }
    });
  }
  for (auto& t : clients) t.join();
  EXPECT_EQ(wrong.load(), 0);
  EXPECT_GT(answered.load(), 8);
  std::printf("load: %d answers in %.1f s by 8 clients (4 kept-alive, 4 fresh connections)\n",
              answered.load(), seconds);
  EXPECT_EQ(server.stop(SIGTERM), 0);
}

TEST(ServeLimits, AnEmptyHostPrintsTheAddressItBound) {
  TempDir dir;
  const std::string out = dir.path("out");
  // The server is stopped by `timeout` after it printed its line.
  const std::string command = "timeout -s TERM 3 '" + std::string(ARMKIN_CLI) +
                              "' serve --host '' --port 0 >'" + out + "' 2>/dev/null";
  (void)std::system(command.c_str());
  const std::string line = slurp_file(out);
  EXPECT_EQ(line.rfind("http://:", 0), std::string::npos) << line;
  EXPECT_TRUE(line.rfind("http://[", 0) == 0 || line.rfind("http://1", 0) == 0) << line;
}

}  // namespace
}  // namespace armkin::cli
