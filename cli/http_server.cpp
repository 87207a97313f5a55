// HttpServer: cpp-httplib's request parsing and routing over armkin's own connection loop, so that
// every read has a deadline, a byte budget and a stop check (the library's own loop has none).
#include "http_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <limits>

namespace armkin::cli {

namespace {

using Clock = std::chrono::steady_clock;

/// Slice of every wait: how soon a stop is noticed.
constexpr std::chrono::milliseconds kStopCheck{100};

/// Set by a handler that leaves the request body unread: the connection closes after the answer.
thread_local bool t_close_after_response = false;

/// The address and port of a socket's end as `query` (getpeername, getsockname) reports it.
template <typename Query>
void socket_address(socket_t sock, Query query, std::string& ip, int& port) {
  sockaddr_storage addr{};
  socklen_t len = sizeof(addr);
  ip.clear();
  port = 0;
  if (query(sock, reinterpret_cast<sockaddr*>(&addr), &len) != 0) return;
  char text[INET6_ADDRSTRLEN] = {};
  if (addr.ss_family == AF_INET) {
    const auto* in4 = reinterpret_cast<const sockaddr_in*>(&addr);
    ::inet_ntop(AF_INET, &in4->sin_addr, text, sizeof(text));
    port = ntohs(in4->sin_port);
  } else if (addr.ss_family == AF_INET6) {
    const auto* in6 = reinterpret_cast<const sockaddr_in6*>(&addr);
    ::inet_ntop(AF_INET6, &in6->sin6_addr, text, sizeof(text));
    port = ntohs(in6->sin6_port);
  }
  ip = text;
}

/// One accepted connection as httplib's Stream: buffered reads bounded by the current request's
/// deadline, idle time and byte budget; writes gathered and sent in one go per response.
class ConnectionStream final : public httplib::Stream {
 public:
  ConnectionStream(socket_t sock, const HttpLimits& limits, const HttpServer& server)
      : sock_(sock), limits_(limits), server_(server) {}

  /// Starts a request: its deadline and byte budget.
  void begin_request() {
    deadline_ = Clock::now() + limits_.request_time;
    budget_ = limits_.max_request_bytes;
  }
  bool has_buffered_input() const { return in_begin_ < in_end_; }
  /// Whether a read failed (deadline, idle, byte budget, peer gone): the connection must close,
  /// whatever httplib answered.
  bool failed() const { return failed_; }

  /// Waits up to `idle` for the first byte of the next request; false when the connection
  /// closed, stayed idle or the server stops.
  bool wait_for_request(std::chrono::milliseconds idle) {
    if (has_buffered_input()) return true;
    return wait(POLLIN, Clock::now() + idle, Clock::now() + idle);
  }

  /// Sends what write() gathered; false when the peer does not take it within the write time.
  bool flush() {
    const auto deadline = Clock::now() + limits_.write_time;
    size_t sent = 0;
    while (sent < out_.size()) {
      const ssize_t n = ::send(sock_, out_.data() + sent, out_.size() - sent, MSG_NOSIGNAL);
      if (n > 0) {
        sent += static_cast<size_t>(n);
      } else if (n < 0 && errno == EINTR) {
        continue;
      } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
        if (!wait(POLLOUT, deadline, deadline)) return false;
      } else {
        return false;
      }
    }
    out_.clear();
    return true;
  }

  bool is_readable() const override {
    return has_buffered_input() || wait(POLLIN, deadline_, Clock::now() + limits_.read_idle);
  }
  bool is_writable() const override { return true; }  // writes are gathered; flush() waits

  ssize_t read(char* ptr, size_t size) override {
    if (!has_buffered_input() && !fill()) {
      failed_ = true;
      return -1;
    }
    const size_t n = std::min(size, in_end_ - in_begin_);
    std::copy_n(in_ + in_begin_, n, ptr);
    in_begin_ += n;
    return static_cast<ssize_t>(n);
  }

  ssize_t write(const char* ptr, size_t size) override {
    out_.append(ptr, size);
    if (out_.size() >= kFlushBytes && !flush()) return -1;
    return static_cast<ssize_t>(size);
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    socket_address(sock_, ::getpeername, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    socket_address(sock_, ::getsockname, ip, port);
  }
  socket_t socket() const override { return sock_; }

 private:
  static constexpr size_t kFlushBytes = 256 * 1024;

  /// Reads more input into the empty buffer within the request's limits; false when it cannot.
  bool fill() {
    if (!out_.empty() && !flush()) return false;  // e.g. "100 Continue" before the body
    if (budget_ == 0) return false;               // the request is larger than any we take
    if (!wait(POLLIN, deadline_, Clock::now() + limits_.read_idle)) return false;
    {
      const size_t want = std::min(sizeof(in_), budget_);
      ssize_t n = 0;
      do {
        n = ::recv(sock_, in_, want, 0);
      } while (n < 0 && errno == EINTR);
      if (n <= 0) return false;
      in_begin_ = 0;
      in_end_ = static_cast<size_t>(n);
      budget_ -= static_cast<size_t>(n);
    }
    return true;
  }

  /// Polls for `events` until `deadline` or `idle_deadline`, in slices that check for a stop.
  bool wait(short events, Clock::time_point deadline, Clock::time_point idle_deadline) const {
    const auto end = std::min(deadline, idle_deadline);
    for (;;) {
      if (server_.stopping()) return false;
      const auto now = Clock::now();
      if (now >= end) return false;
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - now);
      pollfd fd{sock_, events, 0};
      const int ready = ::poll(&fd, 1, static_cast<int>(std::min(left, kStopCheck).count() + 1));
      if (ready > 0) return (fd.revents & (events | POLLHUP | POLLERR)) != 0;
      if (ready < 0 && errno != EINTR) return false;
    }
  }

  socket_t sock_;
  const HttpLimits& limits_;
  const HttpServer& server_;
  Clock::time_point deadline_{};
  size_t budget_ = 0;
  bool failed_ = false;
  char in_[4096] = {};
  size_t in_begin_ = 0;
  size_t in_end_ = 0;
  std::string out_;
};

/// SO_REUSEADDR (a restart right after a stop binds again) but not SO_REUSEPORT, which would let
/// a second server share the port.
void listen_socket_options(socket_t sock) {
  const int yes = 1;
  ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
}

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

/// The host part of a Host header value ("[::1]:8080" -> "::1", "Name:80" -> "name").
std::string host_name(const std::string& header) {
  if (!header.empty() && header.front() == '[') {
    const size_t close = header.find(']');
    return close == std::string::npos ? std::string() : lower(header.substr(1, close - 1));
  }
  return lower(header.substr(0, header.find(':')));
}

bool is_ip_literal(const std::string& name) {
  unsigned char buffer[sizeof(in6_addr)];
  return ::inet_pton(AF_INET, name.c_str(), buffer) == 1 ||
         ::inet_pton(AF_INET6, name.c_str(), buffer) == 1;
}

}  // namespace

bool HostPolicy::allows(const httplib::Request& req) const {
  const std::string host = req.get_header_value("Host");
  if (req.has_header("Host") && host.empty()) return false;  // "Host:" with no name
  return allows(host, req.get_header_value("Origin"));
}

bool HostPolicy::allows(const std::string& host_header, const std::string& origin_header) const {
  if (!host_header.empty()) {
    const std::string name = host_name(host_header);
    const bool known = name == "localhost" || is_ip_literal(name) ||
                       name == host_name(bound_host) ||
                       std::any_of(extra_hosts.begin(), extra_hosts.end(),
                                   [&](const std::string& h) { return host_name(h) == name; });
    if (name.empty() || !known) return false;
  }
  if (origin_header.empty()) return true;
  const std::string origin = lower(origin_header);
  if (!host_header.empty() && origin == "http://" + lower(host_header)) return true;
  return std::any_of(extra_origins.begin(), extra_origins.end(),
                     [&](const std::string& o) { return lower(o) == origin; });
}

HttpServer::HttpServer(HttpLimits limits) : limits_(limits) {
  set_socket_options(listen_socket_options);
  // Bodies are read by route_all's reader, which stops at max_body_bytes whatever the encoding;
  // httplib's own limit would read (skip) an oversized Content-Length body to its end first.
  set_payload_max_length(std::numeric_limits<size_t>::max());
  set_keep_alive_timeout(
      std::chrono::duration_cast<std::chrono::seconds>(limits_.keep_alive_idle).count());
  set_keep_alive_max_count(limits_.keep_alive_requests);  // as our loop: the Keep-Alive header
  const size_t workers = limits_.workers;
  new_task_queue = [workers] { return new httplib::ThreadPool(workers); };
}

int HttpServer::bind(const std::string& host, int port) {
  const int bound = port == 0 ? bind_to_any_port(host) : (bind_to_port(host, port) ? port : -1);
  if (bound <= 0) return -1;
  // httplib listens with a backlog of 5; listening again on the bound socket raises it.
  ::listen(svr_sock_, limits_.backlog);
  return bound;
}

std::string HttpServer::bound_address() const {
  std::string ip;
  int port = 0;
  socket_address(svr_sock_, ::getsockname, ip, port);
  return ip;
}

void HttpServer::shutdown() {
  stopping_ = true;
  stop();
}

bool HttpServer::process_and_close_socket(socket_t sock) {
  const int yes = 1;
  ::setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof(yes));
  ::fcntl(sock, F_SETFL, ::fcntl(sock, F_GETFL, 0) | O_NONBLOCK);  // every wait is a poll
  {
    ConnectionStream stream(sock, limits_, *this);
    for (size_t served = 0; served < limits_.keep_alive_requests; ++served) {
      if (!stream.wait_for_request(served == 0 ? limits_.read_idle : limits_.keep_alive_idle)) {
        break;
      }
      stream.begin_request();
      t_close_after_response = false;
      bool closed = false;
      const bool last = served + 1 == limits_.keep_alive_requests;
      const bool ok = process_request(stream, last, closed, nullptr);
      if (!stream.flush() || !ok || closed || stream.failed() || t_close_after_response) break;
    }
  }
  // A lingering close: what the client still sends (an unread body) is drained for a moment, so
  // that closing does not reset the connection before the client has read the answer.
  ::shutdown(sock, SHUT_WR);
  const auto linger_end = Clock::now() + std::chrono::milliseconds(200);
  size_t drained = 0;
  char sink[4096];
  while (!stopping_ && drained < 256 * 1024 && Clock::now() < linger_end) {
    pollfd fd{sock, POLLIN, 0};
    if (::poll(&fd, 1, static_cast<int>(kStopCheck.count())) <= 0) continue;
    const ssize_t n = ::recv(sock, sink, sizeof sink, 0);
    if (n <= 0) break;
    drained += static_cast<size_t>(n);
  }
  ::close(sock);
  return true;
}

void close_connection_after_response() {
  t_close_after_response = true;
}

void HttpServer::route_all(BodyHandler handler) {
  const auto without_body = [handler](const httplib::Request& req, httplib::Response& res) {
    handler(req, std::string(), res);
  };
  const size_t max_body = limits_.max_body_bytes;
  const auto with_body = [handler, max_body](const httplib::Request& req, httplib::Response& res,
                                             const httplib::ContentReader& read_body) {
    std::string body;
    bool too_large = false;
    read_body([&](const char* data, size_t size) {
      if (size > max_body - body.size()) {
        too_large = true;
        return false;  // stop reading: the rest of the body stays unread
      }
      body.append(data, size);
      return true;
    });
    if (too_large) {
      res.status = 413;
      close_connection_after_response();
      return;
    }
    handler(req, body, res);
  };
  Get(".*", without_body);
  Options(".*", without_body);
  Post(".*", with_body);
  Put(".*", with_body);
  Patch(".*", with_body);
  Delete(".*", with_body);
}

}  // namespace armkin::cli
