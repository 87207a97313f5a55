#pragma once
// The HTTP server of `armkin serve`: cpp-httplib's Server with its connection handling replaced
// so that hostile or slow clients cannot hold it (limits in docs/viewer.md, "Limits").
#include <atomic>
#include <chrono>
#include <functional>
#include <string>
#include <vector>

// Last among includes: httplib.h pulls in <resolv.h>, whose macro _res breaks Eigen headers.
#include <httplib.h>

namespace armkin::cli {

/// Limits of one HTTP server; the defaults are the ones docs/viewer.md documents.
struct HttpLimits {
  size_t workers = 32;  ///< connections served at once (more wait in the queue)
  int backlog = 512;    ///< listen backlog (connections not yet accepted)
  size_t max_request_bytes =
      1024 * 1024 + 64 * 1024;                   ///< headers + body of one request, any encoding
  size_t max_body_bytes = 1024 * 1024;           ///< body of one request (413 beyond)
  std::chrono::milliseconds request_time{5000};  ///< whole request, first byte to last: then closed
  std::chrono::milliseconds read_idle{2000};     ///< no byte for this long inside a request: closed
  std::chrono::milliseconds keep_alive_idle{1000};  ///< idle kept-alive connection: closed
  std::chrono::milliseconds write_time{5000};       ///< a response not taken within this: closed
  size_t keep_alive_requests = 1000;                ///< requests per connection
};

/// Which Host and Origin headers a server accepts (DNS rebinding and cross-site requests).
struct HostPolicy {
  std::string bound_host;                  ///< the address bound (allowed as a Host name)
  std::vector<std::string> extra_hosts;    ///< --allow-host: more names a Host header may carry
  std::vector<std::string> extra_origins;  ///< --allow-origin: more origins ("http://name:port")

  /// Whether a request with these Host and Origin headers (empty: absent) is served. Host must be
  /// a loopback name, an IP literal, the bound address or an allowed name; Origin, when present,
  /// must be the request's own origin (http://HOST) or an allowed one.
  bool allows(const std::string& host_header, const std::string& origin_header) const;
  /// As above for a request's headers; a Host header without a name is refused.
  bool allows(const httplib::Request& req) const;
};

/// cpp-httplib's Server with its own connection loop: TCP_NODELAY and one write per response,
/// every read bounded by a per-request deadline and byte budget, a stop within ~0.1 s whatever
/// the clients do, and no SO_REUSEPORT (a port in use is an error).
class HttpServer : public httplib::Server {
 public:
  explicit HttpServer(HttpLimits limits = {});

  /// Binds `host`:`port` (0: any free port); the bound port, or -1 when the address cannot be
  /// bound (a port in use, an address not of this machine).
  int bind(const std::string& host, int port);

  /// Stops listening and ends every connection within about 0.1 s, whatever the clients do
  /// (httplib's stop() alone waits for each connection's own timeouts). Safe from any thread.
  void shutdown();
  /// Whether shutdown() was called.
  bool stopping() const { return stopping_; }

  /// The IP address bound (e.g. "127.0.0.1", "::1"), empty before bind().
  std::string bound_address() const;

  const HttpLimits& limits() const { return limits_; }

  /// A handler of a request whose body (empty for GET, HEAD, OPTIONS) was read within the limit.
  using BodyHandler =
      std::function<void(const httplib::Request&, const std::string& body, httplib::Response&)>;
  /// Routes every method and path to `handler`. A body over max_body_bytes, in any transfer
  /// encoding (chunked included), is answered 413 without reading the rest; the connection closes.
  void route_all(BodyHandler handler);

 private:
  bool process_and_close_socket(socket_t sock) override;

  HttpLimits limits_;
  std::atomic<bool> stopping_{false};
};

/// Called from a handler: the connection closes once this response is sent (the request's body,
/// or part of it, was left unread).
void close_connection_after_response();

}  // namespace armkin::cli
