// The trajectory player's API (GET and POST /api/trajectory, cli/api_trajectory.cpp) in-process:
// a planned trajectory equals `armkin trajectory` with the same options on the RRP built-in, a
// DH file and the UR5 URDF (its speed limits); a served log is the file's samples with the tool
// path of its x,y,z; bad requests get a 400 naming what is wrong; the sample cap holds. Then
// `armkin serve --trajectory` serves its file over HTTP.
#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "api.hpp"
#include "armkin/error.hpp"
#include "cli_fixture.hpp"
#include "joint_plan.hpp"
#include "robot_options.hpp"
#include "serve_process.hpp"
#include "trajectory_log.hpp"

// Last: httplib.h pulls in <resolv.h>, whose macro _res breaks Eigen headers parsed after it.
#include <httplib.h>

namespace armkin::cli {
namespace {

using nlohmann::json;
using testing_cli::CliTest;
using testing_cli::lines_of;
using testing_cli::split;
using ApiTrajectory = CliTest;

const std::string kData = std::string(ARMKIN_SOURCE_DIR) + "/data/robots/";

/// The API over the model of `options`, with its speed limits, as `armkin serve` makes it.
ViewerApi make_api(const RobotOptions& options, Units units = {}) {
  ViewerApi api(make_robot_setup(options, units), units);
  api.set_model_speed_limits(model_speed_limits(options, api.setup().model));
  return api;
}

json ok_body(const ApiResponse& r) {
  EXPECT_EQ(r.status, 200) << r.body;
  return json::parse(r.body);
}

std::string error_of(const ApiResponse& r) {
  EXPECT_EQ(r.status, 400) << r.body;
  return json::parse(r.body).value("error", std::string());
}

/// The rows of numbers of a trajectory CSV (the header dropped, the status cell too).
std::vector<std::vector<double>> rows_of(const std::string& csv) {
  std::vector<std::vector<double>> rows;
  const auto lines = lines_of(csv);
  for (size_t k = 1; k < lines.size(); ++k) {
    std::vector<double> row;
    const auto cells = split(lines[k], ',');
    for (size_t c = 0; c + 1 < cells.size(); ++c) row.push_back(std::stod(cells[c]));
    rows.push_back(row);
  }
  return rows;
}

/// The trajectory JSON equals the CSV rows: times, joints, speeds, accelerations (to the JSON's
/// rounding) and the tool path (its x,y,z).
void expect_same_samples(const json& traj, const std::vector<std::vector<double>>& rows, int dof,
                         const std::string& what) {
  ASSERT_EQ(traj["samples"].get<size_t>(), rows.size()) << what;
  ASSERT_EQ(traj["joints"].size(), static_cast<size_t>(dof)) << what;
  EXPECT_NEAR(traj["duration"].get<double>(), rows.back()[0], 1e-12) << what;
  for (size_t k = 0; k < rows.size(); ++k) {
    EXPECT_NEAR(traj["t"][k].get<double>(), rows[k][0], 1e-9) << what << " sample " << k;
    for (int i = 0; i < dof; ++i) {
      const auto j = static_cast<size_t>(i);
      EXPECT_NEAR(traj["q"][j][k].get<double>(), rows[k][1 + j], 1e-6) << what << " q" << i;
      EXPECT_NEAR(traj["qd"][j][k].get<double>(), rows[k][1 + dof + j], 1e-6) << what;
      EXPECT_NEAR(traj["qdd"][j][k].get<double>(), rows[k][1 + 2 * dof + j], 1e-6) << what;
    }
    for (size_t a = 0; a < 3; ++a) {
      EXPECT_NEAR(traj["path"][k][a].get<double>(), rows[k][1 + 3 * dof + a], 1e-3) << what;
    }
  }
}

TEST_F(ApiTrajectory, APlannedTrajectoryIsTheCommandsOnThreeModels) {
  struct Case {
    std::string name;
    RobotOptions robot;
    std::string cli_model;
    std::string body;
    std::string cli_options;
    int dof;
  };
  RobotOptions rrp, puma, ur5;
  puma.dh = kData + "puma560.dh";
  ur5.urdf = kData + "ur5.urdf";
  ur5.tip = "tool0";
  const std::vector<Case> cases = {
      {"rrp", rrp, "", R"({"to": [[0, 0, 0], [90, 30, 100], [-45, -20, 20]]})",
       "--to 0,0,0 --to 90,30,100 --to -45,-20,20", 3},
      {"rrp trapezoid", rrp, "",
       R"({"start": [10, 0, 0], "to": [[90, 30, 100]], "profile": "trapezoid", "rate": 40,
           "vel": [30, 20, 200], "acc": 100})",
       "--start 10,0,0 --to 90,30,100 --profile trapezoid --rate 40 --vel 30,20,200 --acc 100", 3},
      {"puma560.dh quintic", puma, "--dh " + testing_cli::quoted(puma.dh),
       R"({"to": [[0, 0, 0, 0, 0, 0], [40, 30, -60, 20, 40, 60]], "profile": "quintic",
           "duration": 2.5, "rate": 50, "jerk": 500})",
       "--to 0,0,0,0,0,0 --to 40,30,-60,20,40,60 --profile quintic --duration 2.5 --rate 50 "
       "--jerk 500",
       6},
      {"ur5.urdf", ur5, "--urdf " + testing_cli::quoted(ur5.urdf) + " --tip tool0",
       R"({"to": [[0, -90, 90, -90, -90, 0], [60, -60, 60, -30, -60, 40]], "rate": 50})",
       "--to 0,-90,90,-90,-90,0 --to 60,-60,60,-30,-60,40 --rate 50", 6},
  };
  for (const Case& c : cases) {
    const ViewerApi api = make_api(c.robot);
    const json traj = ok_body(api.plan_trajectory(c.body))["trajectory"];
    const testing_cli::Outcome cli = armkin("trajectory " + c.cli_model + " " + c.cli_options);
    ASSERT_EQ(cli.code, 0) << cli.err;
    expect_same_samples(traj, rows_of(cli.out), c.dof, c.name);
    EXPECT_EQ(traj["source"], "request");
    EXPECT_EQ(traj["frame"],
              api.setup().model.frames()[static_cast<size_t>(api.setup().tool_frame)].name);
  }
  // The limits drawn: the joint limits, and the speed limits planned with (the UR5's from its
  // URDF: 3.15 rad/s; given ones; else 1 rad/s), with acceleration limits.
  const json ur5_traj = ok_body(make_api(ur5).plan_trajectory(cases[3].body))["trajectory"];
  EXPECT_NEAR(ur5_traj["joints"][0]["velocity_limit"].get<double>(), 3.15 * 180 / std::numbers::pi,
              1e-9);
  EXPECT_NEAR(ur5_traj["joints"][2]["limits"][1].get<double>(), 180.0, 1e-9);
  const json given = ok_body(make_api(rrp).plan_trajectory(cases[1].body))["trajectory"];
  EXPECT_NEAR(given["joints"][1]["velocity_limit"].get<double>(), 20.0, 1e-9);
  EXPECT_NEAR(given["joints"][0]["acceleration_limit"].get<double>(), 100.0, 1e-9);
  EXPECT_EQ(given["joints"][2]["unit"], "mm");
}

TEST_F(ApiTrajectory, TheServedLogIsTheFilesSamplesAndItsToolPath) {
  const ViewerApi none = make_api({});
  EXPECT_TRUE(ok_body(none.trajectory())["trajectory"].is_null());
  EXPECT_TRUE(ok_body(none.handle("GET", "/api/trajectory", "", {}))["trajectory"].is_null());

  RobotOptions ur5;
  ur5.urdf = kData + "ur5.urdf";
  ur5.tip = "tool0";
  const testing_cli::Outcome cli = armkin("trajectory --urdf " + testing_cli::quoted(ur5.urdf) +
                                          " --tip tool0 --to 0,-90,90,-90,-90,0 --to "
                                          "60,-60,60,-30,-60,40 --rate 30");
  ASSERT_EQ(cli.code, 0) << cli.err;
  ViewerApi api = make_api(ur5);
  api.set_trajectory(read_trajectory_log(write("ur5.csv", cli.out), api.setup().model));
  const json traj = ok_body(api.handle("GET", "/api/trajectory", "", {}))["trajectory"];
  expect_same_samples(traj, rows_of(cli.out), 6, "served ur5");
  EXPECT_EQ(traj["source"], path("ur5.csv"));
  EXPECT_TRUE(traj["joints"][0]["acceleration_limit"].is_null());  // unknown for a file
  EXPECT_NEAR(traj["joints"][0]["velocity_limit"].get<double>(), 3.15 * 180 / std::numbers::pi,
              1e-9);

  // In metres and radians, the file made in those units.
  const Units si{LengthUnit::m, AngleUnit::rad};
  const testing_cli::Outcome si_cli =
      armkin("trajectory --length m --angle rad --to 0,0,0 --to 1,0.5,0.2");
  ASSERT_EQ(si_cli.code, 0) << si_cli.err;
  ViewerApi si_api = make_api({}, si);
  si_api.set_trajectory(read_trajectory_log(write("si.csv", si_cli.out), si_api.setup().model));
  expect_same_samples(ok_body(si_api.trajectory())["trajectory"], rows_of(si_cli.out), 3, "si");
}

TEST_F(ApiTrajectory, BadRequestsGet400AndTheSampleCapHolds) {
  const ViewerApi api = make_api({});
  EXPECT_NE(
      error_of(api.plan_trajectory("{}")).find("no waypoints: expected {\"to\": [[theta1 [deg]"),
      std::string::npos);
  EXPECT_NE(error_of(api.plan_trajectory(R"({"to": [[0, 0]]})"))
                .find("'to[0]' must be an array of 3 numbers"),
            std::string::npos);
  EXPECT_NE(error_of(api.plan_trajectory(R"({"to": [[0, 0, "a"]]})"))
                .find("to[0][2] (d [mm]): expected a number"),
            std::string::npos);
  EXPECT_NE(
      error_of(api.plan_trajectory(R"({"to": 5})")).find("'to' must be an array of waypoints"),
      std::string::npos);
  EXPECT_NE(error_of(api.plan_trajectory(R"({"to": [[0, 0, 0], [0, 120, 0]]})"))
                .find("waypoint 1: joint 'theta2' = 120.0000 deg is outside its limits"),
            std::string::npos);
  EXPECT_NE(error_of(api.plan_trajectory(R"({"to": [[0, 0, 0]], "profile": "cubic"})"))
                .find("expected quintic, trapezoid or jerk"),
            std::string::npos);
  EXPECT_NE(error_of(api.plan_trajectory(R"({"to": [[0, 0, 0]], "vel": [1, 2]})"))
                .find("'vel': expected 1 value or 3"),
            std::string::npos);
  EXPECT_NE(error_of(api.plan_trajectory(R"({"to": [[0, 0, 0]], "acc": -1})"))
                .find("'acc' of joint 'theta1' is -1, expected a value > 0"),
            std::string::npos);
  EXPECT_NE(
      error_of(api.plan_trajectory(R"({"to": [[0, 0, 0]], "rate": 0})")).find("'rate' is 0 Hz"),
      std::string::npos);
  EXPECT_NE(error_of(api.plan_trajectory(R"({"to": [[0, 0, 0]], "speed": 1})"))
                .find("unknown key 'speed'"),
            std::string::npos);
  // 4.5 s at 1 MHz would be 4.5 million samples: refused before any is made.
  const std::string huge = error_of(
      api.plan_trajectory(R"({"to": [[0, 0, 0], [90, 30, 100], [-45, -20, 20]], "rate": 1e6})"));
  EXPECT_NE(huge.find("more than the 20000 the viewer plays: lower 'rate'"), std::string::npos)
      << huge;
  const json at_cap =
      ok_body(api.plan_trajectory(R"({"to": [[0, 0, 0], [90, 30, 100]], "rate": 10000})"));
  EXPECT_LE(at_cap["trajectory"]["samples"].get<size_t>(), kApiMaxTrajectorySamples);
  EXPECT_GT(at_cap["trajectory"]["samples"].get<size_t>(), 18000u);
  // The routes: GET and POST only.
  const ApiResponse put = api.handle("PUT", "/api/trajectory", "", {});
  EXPECT_EQ(put.status, 405);
  EXPECT_NE(put.body.find("takes GET or POST"), std::string::npos);
  EXPECT_EQ(api.handle("POST", "/api/trajectory", R"({"to": [[0, 0, 0]]})", {}).status, 200);
}

/// No null where a number belongs in a planned trajectory (a null stands for a NaN).
void expect_no_null(const json& value, const std::string& where) {
  if (value.is_array()) {
    for (const json& item : value) expect_no_null(item, where);
  } else {
    EXPECT_FALSE(value.is_null()) << where;
  }
}

TEST_F(ApiTrajectory, FuzzedPlanRequestsAlwaysAnswer200Or400WithJson) {
  const ViewerApi api = make_api({});
  std::mt19937 random(7);  // 400 bodies, ~0.2 s; raise the count to fuzz longer
  const std::vector<std::string> keys = {"to",  "start", "rate", "profile", "duration",
                                         "vel", "acc",   "jerk", "speed"};
  const std::vector<std::string> values = {"[[0, 0, 0], [90, 30, 100]]",
                                           "[[0, 0, 0]]",
                                           "[[1e308, 0, 0]]",
                                           "[[0, 0, 0], [0, 0, 0]]",
                                           "[[-180, -90, 0], [180, 90, 300]]",
                                           "[[0, 0]]",
                                           "[]",
                                           "[[]]",
                                           "[0, 0, 0]",
                                           "[10, 5, 50]",
                                           "0",
                                           "-1",
                                           "1e-300",
                                           "1e308",
                                           "50",
                                           "100",
                                           "2.5",
                                           "\"jerk\"",
                                           "\"trapezoid\"",
                                           "\"quintic\"",
                                           "\"x\"",
                                           "null",
                                           "true",
                                           "{}",
                                           "[1, 2]",
                                           "[[[0]]]",
                                           "\"1\""};
  int planned = 0;
  for (int n = 0; n < 400; ++n) {
    std::string body = "{\"to\": " + values[random() % 5];
    if (random() % 4 == 0) body = "{";
    const int count = static_cast<int>(random() % 5);
    for (int k = 0; k < count; ++k) {
      if (body.size() > 1) body += ", ";
      body += "\"" + keys[random() % keys.size()] + "\": " + values[random() % values.size()];
    }
    body += "}";
    const ApiResponse r = api.plan_trajectory(body);
    ASSERT_TRUE(r.status == 200 || r.status == 400) << body << " -> " << r.body;
    const json answer = json::parse(r.body);
    if (r.status == 400) {
      EXPECT_FALSE(answer.value("error", std::string()).empty()) << body;
      continue;
    }
    ++planned;
    const json& traj = answer["trajectory"];
    EXPECT_LE(traj["samples"].get<size_t>(), kApiMaxTrajectorySamples) << body;
    for (const char* key : {"t", "q", "qd", "qdd", "path"}) expect_no_null(traj[key], body);
  }
  EXPECT_GT(planned, 40);  // the valid plans checked, among the refusals
}

TEST_F(ApiTrajectory, TheReaderKeepsAStopRowOutAndRefusesBadRowsByLine) {
  const ViewerApi api = make_api({});
  const Model& model = api.setup().model;
  // A Cartesian trajectory that stops: its last row has empty cells.
  const testing_cli::Outcome stopped =
      armkin("trajectory --cartesian --start 0,0,0 --to 0,3000,310");
  ASSERT_EQ(stopped.code, 1);
  const TrajectoryLog log = read_trajectory_log(write("stopped.csv", stopped.out), model);
  EXPECT_EQ(log.rows_without_values, 1);
  EXPECT_EQ(log.size(), lines_of(stopped.out).size() - 2);
  EXPECT_EQ(log.joints, (std::vector<std::string>{"theta1", "theta2", "d"}));
  // The cap: the sample after the last allowed is refused with its line.
  try {
    read_trajectory_log(write("stopped2.csv", stopped.out), model, 3);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("stopped2.csv: line 5: more than 3 samples"),
              std::string::npos)
        << e.what();
  }
}

TEST(ServeTrajectory, ServesItsFileOverHttp) {
  const std::string csv = (std::filesystem::temp_directory_path() /
                           ("armkin_serve_trajectory_" + std::to_string(::getpid()) + ".csv"))
                              .string();
  {
    std::ofstream out(csv);
    out << "t,theta1,theta2,d,theta1_vel,theta2_vel,d_vel,theta1_acc,theta2_acc,d_acc,x,y,z,qx,qy,"
           "qz,qw,status\n0,0,0,0,0,0,0,0,0,0,0,300,310,0,0,0,1,ok\n"
           "0.5,90,0,100,0,0,0,0,0,0,-400,0,310,0,0,0.7071067811865476,0.7071067811865476,ok\n";
  }
  ServeProcess server({"--trajectory", csv});
  ASSERT_GT(server.port(), 0) << server.stderr_text();
  httplib::Client client("127.0.0.1", server.port());
  client.set_read_timeout(10, 0);
  auto r = client.Get("/api/trajectory");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const json traj = json::parse(r->body)["trajectory"];
  EXPECT_EQ(traj["samples"], 2);
  EXPECT_NEAR(traj["duration"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(traj["path"][1][0].get<double>(), -400.0, 1e-3);  // FK of theta1 = 90, d = 100
  EXPECT_NEAR(traj["path"][1][1].get<double>(), 0.0, 1e-3);
  auto planned =
      client.Post("/api/trajectory", R"({"to": [[0, 0, 0], [10, 0, 0]]})", "application/json");
  ASSERT_TRUE(planned);
  EXPECT_EQ(planned->status, 200) << planned->body;
  EXPECT_EQ(server.stop(SIGTERM), 0);
  EXPECT_NE(server.stderr_text().find("playing " + csv + ": 2 samples, 0.500 s"), std::string::npos)
      << server.stderr_text();
  std::filesystem::remove(csv);
}

}  // namespace
}  // namespace armkin::cli
