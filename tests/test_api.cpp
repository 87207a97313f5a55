// The viewer's JSON API (cli/api.hpp) called directly, fuzzed with malformed requests, and served
// for real by a spawned `armkin serve --port 0` (status codes, assets, path traversal, SIGTERM).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "api.hpp"
#include "armkin/error.hpp"
#include "armkin/ik/random.hpp"
#include "armkin/robots/rrp.hpp"
#include "json_request.hpp"
#include "robot_catalog.hpp"
#include "robot_options.hpp"
#include "serve_process.hpp"

// Last: httplib.h pulls in <resolv.h>, whose macro _res breaks Eigen headers parsed after it.
#include <httplib.h>

namespace armkin::cli {
namespace {

using nlohmann::json;
constexpr double kDeg = std::numbers::pi / 180.0;

ViewerApi make_api(const std::vector<std::string>& params = {}, Units units = {}) {
  RobotOptions options;
  options.params = params;
  return ViewerApi(make_robot_setup(options, units), units);
}

json body_of(const ApiResponse& r) {
  return json::parse(r.body);
}

/// The error sentence of a response that must be an error with `status`.
std::string expect_error(const ApiResponse& r, int status) {
  EXPECT_EQ(r.status, status) << r.body;
  const json body = body_of(r);
  EXPECT_TRUE(body.contains("error")) << r.body;
  EXPECT_EQ(body.value("status", 0), status);
  return body.value("error", std::string());
}

TEST(ViewerApi, ModelDescribesJointsFramesAndUnits) {
  const ViewerApi api = make_api();
  const ApiResponse r = api.model();
  ASSERT_EQ(r.status, 200) << r.body;
  const json m = body_of(r);
  EXPECT_EQ(m["name"], "rrp");
  EXPECT_EQ(m["units"]["length"], "mm");
  EXPECT_EQ(m["units"]["angle"], "deg");
  ASSERT_EQ(m["dof"], 3);
  ASSERT_EQ(m["joints"].size(), 3u);
  EXPECT_EQ(m["joints"][0]["name"], "theta1");
  EXPECT_EQ(m["joints"][2]["type"], "prismatic");
  EXPECT_EQ(m["joints"][2]["unit"], "mm");
  EXPECT_DOUBLE_EQ(m["joints"][1]["limits"][1].get<double>(), 90.0);
  EXPECT_DOUBLE_EQ(m["joints"][2]["range"][1].get<double>(), 300.0);
  EXPECT_EQ(m["frames"].size(), 4u);
  EXPECT_EQ(m["tool_frame"], "tool");
  EXPECT_TRUE(m["ik"]["available"].get<bool>());
  // The farthest frame origin: the tool at full extension straight up, L1 + L2 + d_max = 910 mm;
  // sampled configurations come close to it.
  const double reach = m["reach"].get<double>();
  EXPECT_GT(reach, 850.0);
  EXPECT_LE(reach, 910.0 + 1e-9);
}

TEST(ViewerApi, FkMatchesTheClosedFormAndListsEveryFrame) {
  const ViewerApi api = make_api();
  const ApiResponse r = api.fk(R"({"q": [130, 10, 20]})");
  ASSERT_EQ(r.status, 200) << r.body;
  const json fk = body_of(r);
  const Eigen::Vector3d p = rrp_tool_position({}, Eigen::Vector3d(130 * kDeg, 10 * kDeg, 0.020));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(fk["position"][i].get<double>(), 1e3 * p[i], 1e-9);
  EXPECT_NEAR(fk["rpy"][2].get<double>(), 130.0, 1e-9);  // the boom turns with theta1
  EXPECT_TRUE(fk["within_limits"].get<bool>());
  ASSERT_EQ(fk["frames"].size(), 4u);
  EXPECT_EQ(fk["frames"][3]["name"], "tool");
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(fk["frames"][3]["position"][i].get<double>(), fk["position"][i].get<double>(),
                1e-12);
  }
  ASSERT_EQ(fk["joint_axes"].size(), 3u);
  const json& shoulder = fk["joint_axes"][1];
  EXPECT_EQ(shoulder["name"], "theta2");
  EXPECT_NEAR(shoulder["anchor"][2].get<double>(), 310.0, 1e-9);  // at height L1
  // The shoulder axis is the turret's x axis: horizontal, turned by theta1.
  EXPECT_NEAR(shoulder["axis"][0].get<double>(), std::cos(130 * kDeg), 1e-12);
  EXPECT_NEAR(shoulder["axis"][1].get<double>(), std::sin(130 * kDeg), 1e-12);
  EXPECT_NEAR(fk["joint_axes"][2]["value"].get<double>(), 20.0, 1e-9);
}

TEST(ViewerApi, FkOutsideTheLimitsIsComputedAndSaysSo) {
  const ViewerApi api = make_api();
  const json fk = body_of(api.fk(R"({"q": [0, 120, 400]})"));
  EXPECT_FALSE(fk["within_limits"].get<bool>());
  ASSERT_EQ(fk["limit_violations"].size(), 2u);
  EXPECT_EQ(fk["limit_violations"][0]["joint"], "theta2");
  EXPECT_EQ(fk["limit_violations"][1]["joint"], "d");
}

TEST(ViewerApi, FkInMetresAndRadians) {
  const ViewerApi api = make_api({}, Units{LengthUnit::m, AngleUnit::rad});
  const json fk = body_of(api.fk(R"({"q": [0, 0, 0.1]})"));
  EXPECT_NEAR(fk["position"][1].get<double>(), 0.4, 1e-12);
  EXPECT_NEAR(fk["position"][2].get<double>(), 0.31, 1e-12);
  EXPECT_EQ(fk["units"]["length"], "m");
}

TEST(ViewerApi, BadFkRequestsGet400WithAMessage) {
  const ViewerApi api = make_api();
  EXPECT_NE(expect_error(api.fk(""), 400).find("empty"), std::string::npos);
  EXPECT_NE(expect_error(api.fk("{\"q\": [1, 2"), 400).find("not valid JSON"), std::string::npos);
  EXPECT_NE(expect_error(api.fk("[1, 2, 3]"), 400).find("expected a JSON object"),
            std::string::npos);
  EXPECT_NE(expect_error(api.fk("{}"), 400).find("missing key 'q'"), std::string::npos);
  EXPECT_NE(expect_error(api.fk(R"({"q": [1, 2]})"), 400).find("3 numbers"), std::string::npos);
  EXPECT_NE(expect_error(api.fk(R"({"q": "1 2 3"})"), 400).find("3 numbers"), std::string::npos);
  EXPECT_NE(expect_error(api.fk(R"({"q": [1, "2", 3]})"), 400).find("q[1] (theta2 [deg])"),
            std::string::npos);
  EXPECT_NE(expect_error(api.fk(R"({"q": [1, null, 3]})"), 400).find("expected a number"),
            std::string::npos);
  EXPECT_NE(expect_error(api.fk(R"({"q": [1e999, 0, 0]})"), 400).find("overflow"),
            std::string::npos);
  EXPECT_NE(expect_error(api.fk(R"({"q": [0, 0, 0], "x": 1})"), 400).find("unknown key 'x'"),
            std::string::npos);
  const std::string deep = std::string(100, '[') + std::string(100, ']');
  EXPECT_NE(expect_error(api.fk(deep), 400).find("nests"), std::string::npos);
  const std::string big =
      R"({"q": [0, 0, 0], "pad": ")" + std::string(kApiMaxBodyBytes, ' ') + "\"}";
  EXPECT_NE(expect_error(api.fk(big), 400).find("at most"), std::string::npos);
}

TEST(JsonRequest, NestingDepthCountsOutsideStringsOnly) {
  EXPECT_EQ(json_nesting_depth("1"), 0);
  EXPECT_EQ(json_nesting_depth(R"([[1], [2, [3]]])"), 3);
  EXPECT_EQ(json_nesting_depth(R"({"a": "[[[[{{"})"), 1);
  EXPECT_EQ(json_nesting_depth(R"({"a": "\"[[", "b": [1]})"), 2);
  // A long bad value is echoed shortened, not whole.
  try {
    json_finite_number(json(std::string(1000, 'x')), "q[0]");
    FAIL() << "no Error";
  } catch (const Error& e) {
    EXPECT_LT(std::string(e.what()).size(), 100u) << e.what();
  }
}

TEST(ViewerApi, IkSolvesAndTheSolutionReachesTheTarget) {
  const ViewerApi api = make_api();
  const json ik = body_of(api.ik(R"({"target": [68.4, 12.0, 703.9]})"));
  ASSERT_EQ(ik["status"], "solved");
  EXPECT_TRUE(ik["ok"].get<bool>());
  ASSERT_EQ(ik["preferred"], 0);
  ASSERT_GE(ik["solutions"].size(), 1u);
  const json& best = ik["solutions"][0];
  EXPECT_TRUE(best["valid"].get<bool>());
  const json fk = body_of(api.fk(json{{"q", best["q"]}}.dump()));
  EXPECT_NEAR(fk["position"][0].get<double>(), 68.4, 1e-9);
  EXPECT_NEAR(fk["position"][1].get<double>(), 12.0, 1e-9);
  EXPECT_NEAR(fk["position"][2].get<double>(), 703.9, 1e-9);
  EXPECT_NE(ik["summary"].get<std::string>().find("Solved"), std::string::npos);
}

TEST(ViewerApi, IkSaysUnreachableSingularAndOutsideLimitsInWords) {
  const ViewerApi api = make_api();
  const json far = body_of(api.ik(R"({"target": [2000, 0, 0]})"));
  EXPECT_EQ(far["status"], "unreachable");
  EXPECT_FALSE(far["ok"].get<bool>());
  EXPECT_TRUE(far["preferred"].is_null());
  EXPECT_GT(far["distance_outside"].get<double>(), 1000.0);
  EXPECT_NE(far["summary"].get<std::string>().find("Unreachable"), std::string::npos);

  const json axis = body_of(api.ik(R"({"target": [0, 0, 800]})"));  // on the base axis
  EXPECT_EQ(axis["status"], "singular");
  EXPECT_EQ(axis["preferred"], 0);
  EXPECT_TRUE(axis["solutions"][0]["singular"].get<bool>());  // theta1 is free on the axis
  EXPECT_NE(axis["summary"].get<std::string>().find("singular"), std::string::npos);

  const ViewerApi tight = make_api({"theta2_max=10"});
  const json limited = body_of(tight.ik(R"({"target": [68.4, 12.0, 703.9]})"));
  EXPECT_EQ(limited["status"], "outside_limits");
  EXPECT_TRUE(limited["preferred"].is_null());
  ASSERT_GE(limited["solutions"].size(), 1u);
  EXPECT_FALSE(limited["solutions"][0]["valid"].get<bool>());
  // Which joint lies outside, and by how much (80.0015 deg against theta2 <= 10 deg).
  EXPECT_EQ(limited["solutions"][0]["outside_limits"]["joint"], "theta2");
  EXPECT_NEAR(limited["solutions"][0]["outside_limits"]["by"].get<double>(), 70.0015, 1e-4);
  EXPECT_NE(limited["summary"].get<std::string>().find("limits"), std::string::npos);
}

TEST(ViewerApi, IkSeedAndBadRequests) {
  const ViewerApi api = make_api();
  // On the base axis theta1 is free: it takes the seed's value.
  const json seeded = body_of(api.ik(R"({"target": [0, 0, 800], "seed": [42, 0, 0]})"));
  EXPECT_NEAR(seeded["solutions"][0]["q"][0].get<double>(), 42.0, 1e-9);
  EXPECT_NE(expect_error(api.ik(R"({"target": [1, 2]})"), 400).find("3 numbers"),
            std::string::npos);
  EXPECT_NE(expect_error(api.ik(R"({"seed": [0, 0, 0]})"), 400).find("missing key 'target'"),
            std::string::npos);
  EXPECT_NE(expect_error(api.ik(R"({"target": [0, 0, 800], "seed": [1]})"), 400).find("seed"),
            std::string::npos);
  EXPECT_NE(expect_error(api.ik(R"({"target": [true, 0, 0]})"), 400).find("target[0] (x [mm])"),
            std::string::npos);
}

TEST(ViewerApi, IkWithoutASolverIs501) {
  RobotSetup setup;
  setup.model = make_rrp_model();
  setup.tool_frame = setup.model.tool_frame();
  const bool solver = setup.has_ik();
  const ViewerApi api(std::move(setup), Units{});
  const ApiResponse r = api.ik(R"({"target": [0, 300, 310]})");
  if (solver) {
    EXPECT_EQ(r.status, 200) << r.body;
  } else {
    EXPECT_NE(expect_error(r, 501).find("no IK solver"), std::string::npos);
    EXPECT_FALSE(body_of(api.model())["ik"]["available"].get<bool>());
  }
  // A malformed request is a 400 whether or not a solver exists.
  expect_error(api.ik("{"), 400);
}

/// The API over a URDF chain of data/robots.
ViewerApi make_urdf_api(const std::string& file, const std::string& tip, Units units = {}) {
  RobotOptions options;
  options.urdf = std::string(ARMKIN_SOURCE_DIR) + "/data/robots/" + file;
  options.tip = tip;
  return ViewerApi(make_robot_setup(options, units), units);
}

TEST(ViewerApi, IkSolvesAFullPoseGivenAsAQuaternionOrRpy) {
  for (const Units units : {Units{}, Units{LengthUnit::m, AngleUnit::rad}}) {
    const ViewerApi api = make_urdf_api("ur5.urdf", "tool0", units);
    const double deg = units.angle == AngleUnit::deg ? 1.0 : kDeg;
    const json q = {10 * deg, -40 * deg, 60 * deg, -30 * deg, 90 * deg, 20 * deg};
    const json goal = body_of(api.fk(json{{"q", q}}.dump()));
    for (const char* key : {"quaternion", "rpy"}) {
      const json request = {{"target", goal["position"]}, {key, goal[key]}};
      const json ik = body_of(api.ik(request.dump()));
      ASSERT_EQ(ik["status"], "solved") << key << ": " << ik.dump();
      EXPECT_EQ(ik["orientation"], "pose");
      const json reached = body_of(api.fk(json{{"q", ik["solutions"][0]["q"]}}.dump()));
      const double tol = units.length == LengthUnit::mm ? 1e-4 : 1e-7;
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(reached["position"][i].get<double>(), goal["position"][i].get<double>(), tol)
            << key;
        for (int j = 0; j < 3; ++j) {
          EXPECT_NEAR(reached["rotation"][i][j].get<double>(), goal["rotation"][i][j].get<double>(),
                      1e-6)
              << key;
        }
      }
      for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(ik["target_quaternion"][i].get<double>(), goal["quaternion"][i].get<double>(),
                    1e-9)
            << key;
      }
      EXPECT_NEAR(ik["target_rpy"][2].get<double>(), goal["rpy"][2].get<double>(), 1e-9) << key;
    }
    // Without an orientation the target is a position only, and the answer says so.
    const json position = body_of(api.ik(json{{"target", goal["position"]}}.dump()));
    EXPECT_EQ(position["orientation"], "position only");
    EXPECT_FALSE(position.contains("target_quaternion"));
  }
  const ViewerApi api = make_urdf_api("ur5.urdf", "tool0");
  EXPECT_CONTAINS(
      expect_error(api.ik(R"({"target": [400, 0, 300], "quaternion": [0, 0, 0, 0]})"), 400),
      "non-zero");
  EXPECT_CONTAINS(
      expect_error(api.ik(R"({"target": [400, 0, 300], "quaternion": [0, 0, 1]})"), 400),
      "quaternion");
  EXPECT_CONTAINS(
      expect_error(
          api.ik(R"({"target": [400, 0, 300], "quaternion": [0, 0, 0, 1], "rpy": [0, 0, 0]})"),
          400),
      "not both");
  EXPECT_CONTAINS(expect_error(api.ik(R"({"target": [400, 0, 300], "rpy": [0, "a", 0]})"), 400),
                  "pitch [deg]");
  // The RRP arm takes a pose too: its reachable orientations are solved.
  const ViewerApi rrp = make_api();
  const json pose = body_of(rrp.fk(R"({"q": [130, 10, 20]})"));
  const json solved = body_of(
      rrp.ik(json{{"target", pose["position"]}, {"quaternion", pose["quaternion"]}}.dump()));
  EXPECT_EQ(solved["status"], "solved") << solved.dump();
}

TEST(ViewerApi, AFailedSolveGivesItsClosestApproachApartInThePageUnits) {
  const ViewerApi api = make_urdf_api("ur5.urdf", "tool0");
  const json far = body_of(api.ik(R"({"target": [3000, 0, 0]})"));
  EXPECT_EQ(far["status"], "unreachable");
  EXPECT_TRUE(far["solutions"].empty());
  EXPECT_TRUE(far["preferred"].is_null());
  ASSERT_TRUE(far["closest_approach"].is_object()) << far.dump();
  EXPECT_GT(far["closest_approach"]["position_error"].get<double>(), 1000.0);
  const std::string message = far["message"];
  EXPECT_CONTAINS(message, " mm");
  EXPECT_FALSE(std::regex_search(message, std::regex(R"(\d m\b)"))) << message;
  EXPECT_CONTAINS(far["summary"].get<std::string>(), "mm outside");
  // In metres, the RRP arm's message (in mm from the solver) is in metres too.
  const ViewerApi si(make_robot_setup({}, Units{LengthUnit::m, AngleUnit::rad}),
                     Units{LengthUnit::m, AngleUnit::rad});
  const std::string rrp_message = body_of(si.ik(R"({"target": [2, 0, 0]})"))["message"];
  EXPECT_FALSE(std::regex_search(rrp_message, std::regex(R"(\d mm\b)"))) << rrp_message;
  EXPECT_CONTAINS(rrp_message, " m");
  // A solved target has no closest approach.
  EXPECT_TRUE(
      body_of(make_api().ik(R"({"target": [68.4, 12.0, 703.9]})"))["closest_approach"].is_null());
}

TEST(ViewerApi, FkDescribesTheSkeletonRenderDraws) {
  // puma560.dh: the DH offsets ride on fixed joints; each is a link of the skeleton.
  RobotOptions options;
  options.dh = std::string(ARMKIN_SOURCE_DIR) + "/data/robots/puma560.dh";
  const ViewerApi api(make_robot_setup(options, Units{}), Units{});
  const json fk = body_of(api.fk(R"({"q": [0, 0, 0, 0, 0, 0]})"));
  const json& segments = fk["skeleton"]["segments"];
  ASSERT_FALSE(segments.empty());
  // The upper arm, a2 = 431.8 mm, rides on the fixed joint joint2_a_alpha: it is a link.
  bool upper_arm = false;
  for (const json& s : segments) {
    EXPECT_EQ(s["from"].size(), 3u);
    EXPECT_TRUE(s["kind"] == "link" || s["kind"] == "rod");
    if (s["joint"] == "joint2_a_alpha") {
      const auto a = s["from"].get<std::vector<double>>(), b = s["to"].get<std::vector<double>>();
      upper_arm = std::abs(std::hypot(b[0] - a[0], b[1] - a[1], b[2] - a[2]) - 431.8) < 1e-9;
    }
  }
  EXPECT_TRUE(upper_arm) << segments.dump();
  // Every segment starts at its parent frame's origin or where the previous piece ended.
  std::map<std::string, std::vector<double>> origin;
  for (const json& f : fk["frames"]) origin[f["name"]] = f["position"].get<std::vector<double>>();
  for (const json& s : segments) {
    if (s["kind"] != "link") continue;
    const auto from = s["from"].get<std::vector<double>>();
    const auto& parent = origin[s["parent"]];
    EXPECT_NEAR(std::hypot(from[0] - parent[0], from[1] - parent[1], from[2] - parent[2]), 0.0,
                1e-9);
  }
}

TEST(ViewerApi, WorkspacePointsLieInTheWorkspaceAndRepeatWithTheSeed) {
  const ViewerApi api = make_api();
  const json a = body_of(api.workspace({{"samples", "200"}, {"seed", "7"}}));
  ASSERT_EQ(a["points"].size(), 200u);
  for (const json& p : a["points"]) {
    // Every tool position is L2 + d from the shoulder (0, 0, L1), d within [0, 300] mm.
    const double r = std::sqrt(std::pow(p[0].get<double>(), 2) + std::pow(p[1].get<double>(), 2) +
                               std::pow(p[2].get<double>() - 310.0, 2));
    EXPECT_GE(r, 300.0 - 1e-3);
    EXPECT_LE(r, 600.0 + 1e-3);
  }
  EXPECT_EQ(api.workspace({{"samples", "200"}, {"seed", "7"}}).body,
            api.workspace({{"samples", "200"}, {"seed", "7"}}).body);
  EXPECT_NE(api.workspace({{"samples", "200"}, {"seed", "8"}}).body,
            api.workspace({{"samples", "200"}, {"seed", "7"}}).body);
  EXPECT_EQ(body_of(api.workspace({}))["points"].size(),
            static_cast<size_t>(kApiDefaultWorkspaceSamples));
  expect_error(api.workspace({{"samples", "0"}}), 400);
  expect_error(api.workspace({{"samples", "20001"}}), 400);
  expect_error(api.workspace({{"samples", "12abc"}}), 400);
  expect_error(api.workspace({{"seed", "-1"}}), 400);
  EXPECT_NE(expect_error(api.workspace({{"n", "5"}}), 400).find("unknown query parameter 'n'"),
            std::string::npos);
}

TEST(ViewerApi, RoutesAnswer404And405) {
  const ViewerApi api = make_api();
  EXPECT_EQ(api.handle("GET", "/api/model", "", {}).status, 200);
  EXPECT_EQ(api.handle("HEAD", "/api/model", "", {}).status, 200);
  EXPECT_EQ(api.handle("POST", "/api/fk", R"({"q": [0, 0, 0]})", {}).status, 200);
  expect_error(api.handle("GET", "/api/nothing", "", {}), 404);
  EXPECT_NE(expect_error(api.handle("GET", "/api/fk", "", {}), 405).find("takes POST"),
            std::string::npos);
  expect_error(api.handle("DELETE", "/api/model", "", {}), 405);
}

/// Random edits of valid requests, and random bytes: every answer is 200 or 400 with JSON.
TEST(ViewerApi, FuzzedRequestsNeverCrashAndAlwaysAnswerJson) {
  const ViewerApi api = make_api();
  const std::vector<std::string> seeds = {R"({"q": [130, 10, 20]})",
                                          R"({"target": [68.4, 12.0, 703.9], "seed": [0, 0, 0]})",
                                          R"({"q": [-1e308, 1e-320, 0.5]})"};
  const std::string alphabet = "{}[]\",:0123456789.eE+-tfnul qtarget\\\x01\xff";
  const char* env_count = std::getenv("ARMKIN_TEST_COUNT");
  const int count = env_count ? std::max(1, std::atoi(env_count) / 20) : 5000;
  Xoshiro256 random(std::getenv("ARMKIN_TEST_SEED")
                        ? std::strtoull(std::getenv("ARMKIN_TEST_SEED"), nullptr, 10)
                        : 2024);
  auto pick = [&](size_t n) {
    return static_cast<size_t>(random.uniform01() * static_cast<double>(n));
  };
  for (int k = 0; k < count; ++k) {
    std::string body = seeds[pick(seeds.size())];
    const int edits = 1 + static_cast<int>(pick(6));
    for (int e = 0; e < edits; ++e) {
      const size_t at = pick(body.size() + 1);
      const char c = alphabet[pick(alphabet.size())];
      switch (pick(3)) {
        case 0:
          body.insert(at, 1, c);
          break;
        case 1:
          if (at < body.size()) body.erase(at, 1);
          break;
        default:
          if (at < body.size()) body[at] = c;
      }
    }
    for (const char* endpoint : {"/api/fk", "/api/ik"}) {
      const ApiResponse r = api.handle("POST", endpoint, body, {});
      ASSERT_TRUE(r.status == 200 || r.status == 400) << r.status << " for " << body;
      json parsed;
      ASSERT_NO_THROW(parsed = json::parse(r.body)) << r.body;
      if (r.status == 400) {
        ASSERT_TRUE(parsed["error"].is_string());
      }
      if (r.status == 200 && parsed.contains("position")) {
        for (const json& x : parsed["position"]) ASSERT_TRUE(x.is_number()) << r.body;
      }
    }
  }
}

// --- A real server -------------------------------------------------------------------------

TEST(ServeHttp, ServesThePageTheApiAndNothingElse) {
  ServeProcess server;
  ASSERT_GT(server.port(), 0) << "first line: '" << server.url()
                              << "'; stderr: " << server.stderr_text();
  httplib::Client client("127.0.0.1", server.port());
  client.set_read_timeout(10, 0);

  auto page = client.Get("/");
  ASSERT_TRUE(page) << httplib::to_string(page.error());
  EXPECT_EQ(page->status, 200);
  EXPECT_EQ(page->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_NE(page->body.find("armkin viewer"), std::string::npos);
  auto three = client.Get("/vendor/three/three.module.js");
  ASSERT_TRUE(three);
  EXPECT_EQ(three->status, 200);
  EXPECT_NE(three->get_header_value("Content-Type").find("javascript"), std::string::npos);

  auto model = client.Get("/api/model");
  ASSERT_TRUE(model);
  EXPECT_EQ(model->status, 200);
  EXPECT_EQ(model->get_header_value("Content-Type"), "application/json");
  EXPECT_EQ(json::parse(model->body)["name"], "rrp");

  auto fk = client.Post("/api/fk", R"({"q": [130, 10, 20]})", "application/json");
  ASSERT_TRUE(fk);
  EXPECT_EQ(fk->status, 200);
  EXPECT_NEAR(json::parse(fk->body)["position"][2].get<double>(),
              1e3 * rrp_tool_position({}, {130 * kDeg, 10 * kDeg, 0.02}).z(), 1e-9);
  auto bad = client.Post("/api/fk", "{\"q\": [", "application/json");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  EXPECT_TRUE(json::parse(bad->body)["error"].is_string());
  auto large = client.Post("/api/ik", std::string(100 * 1024, ' '), "application/json");
  ASSERT_TRUE(large);
  EXPECT_EQ(large->status, 400);
  auto huge = client.Post("/api/ik", std::string(2 * 1024 * 1024, ' '), "application/json");
  if (huge) {  // the server may also just close the connection
    EXPECT_EQ(huge->status, 413);
  }
  auto wrong_method = client.Get("/api/ik");
  ASSERT_TRUE(wrong_method);
  EXPECT_EQ(wrong_method->status, 405);
  auto post_page = client.Post("/index.html", "x", "text/plain");
  ASSERT_TRUE(post_page);
  EXPECT_EQ(post_page->status, 405);

  // Only the viewer's own files: nothing above or beside its folder.
  for (const char* path : {"/../CMakeLists.txt", "/%2e%2e/CMakeLists.txt", "/..%2fCMakeLists.txt",
                           "/vendor/../../CMakeLists.txt", "//etc/passwd", "/nothing.js"}) {
    httplib::Client raw("127.0.0.1", server.port());
    auto r = raw.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 404) << path;
    EXPECT_EQ(r->body.find("cmake_minimum_required"), std::string::npos) << path;
  }
  EXPECT_EQ(server.stop(SIGTERM), 0) << server.stderr_text();
  EXPECT_NE(server.stderr_text().find("stopped (SIGTERM)"), std::string::npos);
}

TEST(ServeHttp, CtrlCStopsItCleanly) {
  ServeProcess server;
  ASSERT_GT(server.port(), 0) << server.stderr_text();
  EXPECT_EQ(server.stop(SIGINT), 0) << server.stderr_text();
  EXPECT_NE(server.stderr_text().find("stopped (SIGINT)"), std::string::npos);
}

TEST(ServeHttp, ModelOptionsApplyAndBadOnesExit2) {
  ServeProcess server({"--length", "m", "--param", "L1=0.5"});
  ASSERT_GT(server.port(), 0) << server.stderr_text();
  httplib::Client client("127.0.0.1", server.port());
  auto fk = client.Post("/api/fk", R"({"q": [0, 0, 0]})", "application/json");
  ASSERT_TRUE(fk);
  EXPECT_NEAR(json::parse(fk->body)["position"][2].get<double>(), 0.5, 1e-12);
  EXPECT_EQ(server.stop(SIGTERM), 0);

  const std::string command =
      std::string("'") + ARMKIN_CLI + "' serve --port 0 --robot nosuch >/dev/null 2>&1";
  const int status = std::system(command.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string no_assets =
      std::string("'") + ARMKIN_CLI + "' serve --port 0 --assets /nonexistent >/dev/null 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(no_assets.c_str())), 2);
}

TEST(ServeHttp, ServesTheMeshesOfTheUrdfAndNoOtherFile) {
  const std::string ur5 = std::string(ARMKIN_SOURCE_DIR) + "/data/robots/ur5.urdf";
  ServeProcess server({"--urdf", ur5, "--tip", "tool0"});
  ASSERT_GT(server.port(), 0) << server.stderr_text();
  httplib::Client client("127.0.0.1", server.port());
  client.set_read_timeout(10, 0);
  auto model = client.Get("/api/model");
  ASSERT_TRUE(model);
  const json visuals = json::parse(model->body)["visuals"];
  ASSERT_EQ(visuals.size(), 7u);
  EXPECT_TRUE(json::parse(model->body)["visual_warnings"].empty());
  const std::string meshes = std::string(ARMKIN_SOURCE_DIR) + "/data/robots/meshes/";
  for (const json& v : visuals) {
    ASSERT_TRUE(v["url"].is_string()) << v.dump();
    auto mesh = client.Get("/" + v["url"].get<std::string>());
    ASSERT_TRUE(mesh);
    EXPECT_EQ(mesh->status, 200) << v["url"];
    std::string file = v["mesh"].get<std::string>();
    file = meshes + file.substr(std::string("package://").size());
    std::ifstream in(file, std::ios::binary);
    EXPECT_EQ(mesh->body, std::string(std::istreambuf_iterator<char>(in), {})) << file;
  }
  // Only the URLs of the mesh table, matched whole: no path reaches any other file.
  const std::string first = "/" + visuals[0]["url"].get<std::string>();
  for (const std::string& path :
       {std::string("/mesh/0/../../../CMakeLists.txt"),
        std::string("/mesh/%2e%2e/%2e%2e/CMakeLists.txt"),
        std::string("/mesh/0/..%2f..%2fur5.urdf"), std::string("/mesh/99/base.dae"),
        std::string("/mesh/0/"), std::string("/mesh/"), first + "/../../api/model", first + "x",
        std::string("/mesh/0/ur5.urdf"), std::string("/mesh//etc/passwd"),
        std::string("/mesh/-1/base.dae")}) {
    httplib::Client raw("127.0.0.1", server.port());
    auto r = raw.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 404) << path;
    EXPECT_EQ(r->body.find("<robot"), std::string::npos) << path;
  }
  auto post = client.Post(first, "x", "text/plain");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 405);
  EXPECT_EQ(server.stop(SIGTERM), 0) << server.stderr_text();

  // A mesh that is not found: one warning naming it; the server runs.
  ServeProcess scara({"--urdf", std::string(ARMKIN_SOURCE_DIR) + "/data/robots/scara_dtu.urdf"});
  ASSERT_GT(scara.port(), 0) << scara.stderr_text();
  EXPECT_EQ(scara.stop(SIGTERM), 0);
  const std::string err = scara.stderr_text();
  size_t count = 0;
  for (size_t at = err.find("meshs/base.dae' of link"); at != std::string::npos;
       at = err.find("meshs/base.dae' of link", at + 1))
    ++count;
  EXPECT_EQ(count, 1u) << err;
}

}  // namespace
TEST(ServeHttp, LogPrintsOneLinePerRequest) {
  for (const bool log : {true, false}) {
    ServeProcess server(log ? std::vector<std::string>{"--log"} : std::vector<std::string>{});
    ASSERT_GT(server.port(), 0) << server.stderr_text();
    httplib::Client client("127.0.0.1", server.port());
    ASSERT_TRUE(client.Get("/api/model"));
    ASSERT_TRUE(client.Post("/api/fk", R"({"q": [0, 0, 0]})", "application/json"));
    ASSERT_TRUE(client.Get("/nothing.js"));
    EXPECT_EQ(server.stop(SIGTERM), 0);
    const std::string err = server.stderr_text();
    for (const char* line :
         {"GET /api/model -> 200", "POST /api/fk -> 200", "GET /nothing.js -> 404"}) {
      EXPECT_EQ(err.find(line) != std::string::npos, log)
          << (log ? "--log" : "no --log") << ": " << err;
    }
  }
}

TEST(ServeHttp, PackagePathFindsTheMeshesOfACopiedUrdf) {
  // The UR5 URDF alone in a folder: its package:// meshes are found through --package-path only.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("armkin_package_path_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string data = std::string(ARMKIN_SOURCE_DIR) + "/data/robots/";
  std::filesystem::copy_file(data + "ur5.urdf", dir / "ur5.urdf",
                             std::filesystem::copy_options::overwrite_existing);
  const std::string urdf = (dir / "ur5.urdf").string();
  auto visuals_of = [&](ServeProcess& server, json& warnings) {
    httplib::Client client("127.0.0.1", server.port());
    auto model = client.Get("/api/model");
    EXPECT_TRUE(model);
    if (!model) return json::array();
    warnings = json::parse(model->body)["visual_warnings"];
    return json::parse(model->body)["visuals"];
  };
  if (std::getenv("ROS_PACKAGE_PATH") == nullptr) {
    ServeProcess alone({"--urdf", urdf, "--tip", "tool0"});
    ASSERT_GT(alone.port(), 0) << alone.stderr_text();
    json warnings;
    visuals_of(alone, warnings);
    EXPECT_FALSE(warnings.empty()) << "meshes found without --package-path";
    EXPECT_EQ(alone.stop(SIGTERM), 0);
  }
  ServeProcess server({"--urdf", urdf, "--tip", "tool0", "--package-path", data + "meshes"});
  ASSERT_GT(server.port(), 0) << server.stderr_text();
  json warnings;
  const json visuals = visuals_of(server, warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.dump();
  ASSERT_EQ(visuals.size(), 7u);
  httplib::Client client("127.0.0.1", server.port());
  auto mesh = client.Get("/" + visuals[0]["url"].get<std::string>());
  ASSERT_TRUE(mesh);
  EXPECT_EQ(mesh->status, 200);
  const std::string file =
      data + "meshes/" +
      visuals[0]["mesh"].get<std::string>().substr(std::string("package://").size());
  std::ifstream in(file, std::ios::binary);
  EXPECT_EQ(mesh->body, std::string(std::istreambuf_iterator<char>(in), {})) << file;
  EXPECT_EQ(server.stop(SIGTERM), 0);
  std::filesystem::remove_all(dir);
}

}  // namespace armkin::cli
