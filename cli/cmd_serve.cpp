// armkin serve: the web viewer. Serves the page (built from viewer/) and the JSON API of api.hpp
// on a local address until SIGINT (Ctrl-C) or SIGTERM.
#include <fmt/format.h>
#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "api.hpp"
#include "armkin/error.hpp"
#include "armkin/message_text.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "http_server.hpp"
#include "joint_plan.hpp"
#include "output.hpp"
#include "trajectory_log.hpp"
#include "viewer_assets.hpp"

namespace armkin::cli {

namespace {

namespace fs = std::filesystem;

struct ServeOptions {
  UnitOptions units;
  RobotOptions robot;
  std::string host = "127.0.0.1";
  int port = 8080;
  std::string assets;
  std::vector<std::string>
      package_path;  ///< --package-path folders, searched before ROS_PACKAGE_PATH
  bool log = false;
  std::vector<std::string> allow_hosts;    ///< --allow-host
  std::vector<std::string> allow_origins;  ///< --allow-origin
  std::string trajectory;                  ///< --trajectory: a CSV of armkin trajectory to play
};

bool is_loopback(const std::string& host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

fs::path find_assets(const ServeOptions& o) {
  if (!o.assets.empty()) return o.assets;
  const std::vector<fs::path> dirs = default_asset_dirs(executable_path());
  std::error_code ec;
  for (const fs::path& dir : dirs) {
    if (fs::is_regular_file(dir / "index.html", ec)) return dir;
  }
  std::string tried;
  for (const fs::path& dir : dirs) tried += (tried.empty() ? "" : ", ") + dir.string();
  throw Error(fmt::format(
      "serve: the viewer page was not found (looked in {}): build armkin with "
      "`cmake --build` (it copies viewer/ next to the binary) or pass "
      "--assets DIR",
      tried.empty() ? std::string("no folder: the executable's path is unknown") : tried));
}

/// Blocks SIGINT and SIGTERM in this thread and every thread it starts, restoring the old mask
/// when destroyed; a dedicated thread takes them with sigtimedwait.
class BlockedStopSignals {
 public:
  BlockedStopSignals() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGINT);
    sigaddset(&set_, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set_, &old_);
  }
  ~BlockedStopSignals() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  BlockedStopSignals(const BlockedStopSignals&) = delete;
  BlockedStopSignals& operator=(const BlockedStopSignals&) = delete;

  /// Waits up to `ms` milliseconds for one of the signals; its number, or 0.
  int wait(long ms) const {
    const timespec timeout{ms / 1000, (ms % 1000) * 1000000L};
    const int signal = sigtimedwait(&set_, nullptr, &timeout);
    return signal > 0 ? signal : 0;
  }

 private:
  sigset_t set_{};
  sigset_t old_{};
};

/// The URDF visuals of the served robot and their meshes; none for a built-in or DH model.
ViewerVisuals load_visuals(const ServeOptions& o, const Model& model) {
  if (o.robot.urdf.empty()) return {};
  const char* ros = std::getenv("ROS_PACKAGE_PATH");
  ViewerVisuals visuals = load_viewer_visuals(
      o.robot.urdf, model, mesh_search_path(o.package_path, ros ? ros : "", o.robot.urdf));
  for (const std::string& w : visuals.warnings) warn(w);
  return visuals;
}

/// The content of a mesh file, read when asked for (it may be large); empty if it is gone.
std::optional<std::string> read_mesh(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

HttpServer::BodyHandler make_handler(const ViewerApi& api, std::mutex& api_mutex,
                                     const ViewerAssets& assets) {
  return [&api, &api_mutex, &assets](const httplib::Request& req, const std::string& body,
                                     httplib::Response& res) {
    if (req.path.rfind("/api/", 0) == 0) {
      ApiQuery query;
      for (const auto& [name, value] : req.params) query[name] = value;
      ApiResponse response;
      {
        std::lock_guard<std::mutex> lock(api_mutex);
        response = api.handle(req.method, req.path, body, query);
      }
      res.status = response.status;
      res.set_header("Cache-Control", "no-store");
      res.set_content(response.body, "application/json");
      return;
    }
    if (req.method != "GET" && req.method != "HEAD") {
      res.status = 405;
      res.set_header("Allow", "GET, HEAD");
      res.set_content(fmt::format("{} is not served: the viewer's pages take GET\n", req.method),
                      "text/plain; charset=utf-8");
      return;
    }
    if (req.path.rfind("/mesh/", 0) == 0) {  // only the URLs of the mesh table, matched whole
      const fs::path* file = api.visuals().find(req.path);
      const std::optional<std::string> content = file ? read_mesh(*file) : std::nullopt;
      if (!content) {
        res.status = 404;
        res.set_content("not found: no such mesh of this robot\n", "text/plain; charset=utf-8");
        return;
      }
      res.set_header("Cache-Control", "no-cache");
      res.set_content(*content, "application/octet-stream");
      return;
    }
    const Asset* asset = assets.find(req.path);
    if (asset == nullptr) {
      res.status = 404;
      res.set_content("not found: armkin serve serves only its own viewer page and /api/\n",
                      "text/plain; charset=utf-8");
      return;
    }
    res.set_header("Cache-Control", "no-cache");
    res.set_content(asset->content, asset->mime_type.c_str());
  };
}

int run_serve(const ServeOptions& o) {
  const Units units = o.units.resolve();
  RobotSetup setup = make_robot_setup(o.robot, units);
  const ViewerAssets assets = ViewerAssets::load(find_assets(o));
  std::optional<TrajectoryLog> trajectory;
  if (!o.trajectory.empty()) {
    try {
      trajectory = read_trajectory_log(o.trajectory, setup.model, kApiMaxTrajectorySamples);
    } catch (const Error& e) {
      throw Error(fmt::format("serve: --trajectory: {}", e.what()));
    }
  }
  ViewerVisuals visuals = load_visuals(o, setup.model);
  Eigen::VectorXd speed_limits = model_speed_limits(o.robot, setup.model);
  ViewerApi served(std::move(setup), units, std::move(visuals));
  served.set_model_speed_limits(std::move(speed_limits));
  if (trajectory) served.set_trajectory(std::move(*trajectory));
  const ViewerApi& api = served;
  std::mutex api_mutex;
  if (!is_loopback(o.host)) {
    warn(
        fmt::format("serving on {}: anyone who can reach this machine on that address can use "
                    "the viewer and its API (there is no authentication); the default, "
                    "127.0.0.1, serves this machine only",
                    o.host));
  }

  signal(SIGPIPE, SIG_IGN);               // a browser closing a connection must not end the server
  const BlockedStopSignals stop_signals;  // before the server starts its threads

  HttpServer server;
  const HostPolicy host_policy{o.host, o.allow_hosts, o.allow_origins};
  server.set_pre_routing_handler(
      [host_policy](const httplib::Request& req, httplib::Response& res) {
        const std::string host = req.get_header_value("Host");
        const std::string origin = req.get_header_value("Origin");
        if (host_policy.allows(req)) return httplib::Server::HandlerResponse::Unhandled;
        res.status = 403;
        close_connection_after_response();  // its body, if any, stays unread
        res.set_content(
            api_error(403, fmt::format("refused: Host '{}' and Origin '{}' are not this server's "
                                       "(a loopback name, an IP address or the bound address; "
                                       "--allow-host and --allow-origin allow more)",
                                       printable(host), printable(origin)))
                .body,
            "application/json");
        return httplib::Server::HandlerResponse::Handled;
      });
  // An idle browser connection is dropped after 1 s (HttpLimits::keep_alive_idle).
  server.set_default_headers({{"X-Content-Type-Options", "nosniff"}});
  server.route_all(make_handler(api, api_mutex, assets));
  server.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr error) {
        std::string what = "unknown";
        try {
          if (error) std::rethrow_exception(error);
        } catch (const std::exception& e) {
          what = e.what();
        } catch (...) {
        }
        const ApiResponse response = api_error(500, "internal error: " + what);
        res.status = 500;
        res.set_content(response.body, "application/json");
      });
  const size_t max_body = server.limits().max_body_bytes;
  server.set_error_handler([max_body](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return;
    const std::string message =
        res.status == 413 ? fmt::format("the request body is larger than {} bytes", max_body)
                          : fmt::format("HTTP error {}", res.status);
    res.set_content(api_error(res.status, message).body, "application/json");
  });
  if (o.log) {
    server.set_logger([](const httplib::Request& req, const httplib::Response& res) {
      note(fmt::format("{} {} -> {}", req.method, req.path, res.status));
    });
  }

  const int port = server.bind(o.host, o.port);
  if (port <= 0) {
    throw Error(o.port == 0
                    ? fmt::format("serve: cannot listen on '{}' (any port): not an address of "
                                  "this machine",
                                  o.host)
                    : fmt::format("serve: cannot listen on '{}' port {}: the port is in use (by "
                                  "another server?) or the address is not this machine's; "
                                  "--port 0 picks a free port",
                                  o.host, o.port));
  }
  // The address actually bound ("--host ''" or a name resolve to one), as a URL host.
  const std::string bound = server.bound_address();
  const std::string host = bound.find(':') != std::string::npos ? "[" + bound + "]" : bound;
  print_line(fmt::format("http://{}:{}/", host, port));
  std::fflush(stdout);
  const Model& model = api.setup().model;
  note(fmt::format("serving the viewer of model '{}' ({} joints; IK: {}) from {}; Ctrl-C stops",
                   model.name(), model.dof(), api.setup().ik_solver_name(), assets.dir().string()));
  if (!o.trajectory.empty()) {
    const TrajectoryLog& log = *api.served_trajectory();
    note(fmt::format(
        "playing {}: {} samples, {:.3f} s{}", log.name, log.size(), log.t.back() - log.t.front(),
        log.rows_without_values > 0
            ? fmt::format(" ({} row(s) without values left out)", log.rows_without_values)
            : ""));
  }

  std::atomic<bool> listening_done{false};
  std::atomic<int> stop_signal{0};
  std::thread waiter([&] {
    while (!listening_done) {
      const int s = stop_signals.wait(200);
      if (s != 0) stop_signal = s;
      // stop() only acts once the server runs, so repeat it until listen returns.
      if (stop_signal != 0) server.shutdown();
    }
  });
  const bool listened = server.listen_after_bind();
  listening_done = true;
  waiter.join();
  if (stop_signal != 0) {
    note(fmt::format("stopped ({})", stop_signal == SIGINT ? "SIGINT" : "SIGTERM"));
    return kExitOk;
  }
  if (!listened)
    throw Error(fmt::format("serve: the server on {}:{} stopped with an error", host, port));
  return kExitOk;
}

}  // namespace

Subcommand add_serve_command(CLI::App& parent) {
  auto o = std::make_shared<ServeOptions>();
  CLI::App* app = parent.add_subcommand(
      "serve", "Web viewer: the robot in 3D with live FK, IK, recording and workspace");
  app->add_option("--host", o->host,
                  "address to listen on (default 127.0.0.1: this machine only; another address "
                  "lets other machines in, with a warning)")
      ->type_name("ADDRESS");
  app->add_option("--port", o->port, "port to listen on (default 8080; 0 picks a free port)")
      ->check(CLI::Range(0, 65535).description(""))
      ->type_name("PORT");
  app->add_option("--assets", o->assets,
                  "folder of the built viewer page (default: viewer/ next to the armkin binary)")
      ->type_name("DIR");
  app->add_option("--package-path", o->package_path,
                  "folder to look up package://NAME/... meshes in (NAME/... below it); repeatable, "
                  "searched before ROS_PACKAGE_PATH and the URDF's meshes/ folder")
      ->type_name("DIR");
  app->add_flag("--log", o->log, "print one line per request on stderr");
  app->add_option("--allow-host", o->allow_hosts,
                  "another host name that requests may name in their Host header (besides "
                  "localhost, IP addresses and --host); repeatable")
      ->type_name("NAME");
  app->add_option("--allow-origin", o->allow_origins,
                  "another origin (http://NAME:PORT) whose pages may call the API; repeatable")
      ->type_name("ORIGIN");
  app->add_option("--trajectory", o->trajectory,
                  "a trajectory CSV (as armkin trajectory writes it, in the --length/--angle "
                  "units, for the same model) for the page to play; read and checked before "
                  "serving")
      ->type_name("FILE");
  add_unit_options(*app, o->units);
  add_robot_options(*app, o->robot);
  add_lock_option(*app, o->robot);
  app->footer(
      "Prints the viewer's address (http://HOST:PORT/) as the first line of stdout, then serves\n"
      "until Ctrl-C (SIGINT) or SIGTERM, and exits 0. The page calls a JSON API: GET /api/model,\n"
      "POST /api/fk, POST /api/ik, GET /api/workspace, GET and POST /api/trajectory\n"
      "(docs/viewer.md). Every value in it is in the --length and --angle units.\n"
      "The page's player plays the --trajectory file, or one it plans from waypoints: play,\n"
      "pause, a time slider, the tool path in 3D and plots of the joints with their limits.\n"
      "Example: armkin trajectory --to 0,0,0 --to 90,30,100 > traj.csv && armkin serve\n"
      "--trajectory traj.csv\n" +
      help_footer());
  return {app, [o] { return run_serve(*o); }};
}

}  // namespace armkin::cli
