// Runs the built `armkin` binary (ARMKIN_CLI) and checks its outputs, messages and exit codes.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "armkin/data.hpp"
#include "armkin/ik/rrp.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/robots/registry.hpp"
#include "armkin/robots/rrp.hpp"
#include "cli_fixture.hpp"

namespace armkin {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kDeg = std::numbers::pi / 180.0;

using namespace testing_cli;
using Cli = CliTest;

/// The whitespace-separated tokens after `label` on the first line of `text` starting with it.
std::vector<std::string> row_tokens(const std::string& text, const std::string& label) {
  for (const std::string& line : lines_of(text)) {
    if (line.rfind(label, 0) != 0) continue;
    std::istringstream in(line.substr(label.size()));
    std::vector<std::string> tokens;
    for (std::string t; in >> t;) tokens.push_back(t);
    return tokens;
  }
  ADD_FAILURE() << "no row '" << label << "' in:\n" << text;
  return {};
}

std::vector<double> row_numbers(const std::string& text, const std::string& label) {
  std::vector<double> out;
  for (const std::string& t : row_tokens(text, label)) out.push_back(std::stod(t));
  return out;
}

/// Every token of a row has exactly `decimals` decimals.
void expect_decimals(const std::string& text, const std::string& label, int decimals) {
  const std::regex pattern("-?[0-9]+\\.[0-9]{" + std::to_string(decimals) + "}");
  for (const std::string& t : row_tokens(text, label)) {
    EXPECT_TRUE(std::regex_match(t, pattern)) << label << ": '" << t << "'";
  }
}

void expect_near_all(const std::vector<double>& got, const std::vector<double>& want, double tol,
                     const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (size_t i = 0; i < want.size(); ++i)
    EXPECT_NEAR(got[i], want[i], tol) << what << " [" << i << "]";
}

// The seed homework's printed tables (truncated or rounded by the seed).
const std::vector<double> kSeedX = {-241.4101, -122.1296, -516.8309};
const std::vector<double> kSeedY = {-202.5671, 211.5347, 0.0};
const std::vector<double> kSeedZ = {365.5674, 601.0969, 498.1111};
const std::vector<double> kSeedTheta1 = {-80.049, -130.003, -53.006, 130.000, 30.000, 90.000};
const std::vector<double> kSeedTheta2 = {80.001, 30.002, -44.018, 10.000, 50.000, 20.000};
const std::vector<double> kSeedD = {99.975, 149.975, 21.923, 20.000, 80.000, 250.000};

TEST_F(Cli, TableReproducesTheSeedTables) {
  const Outcome r = armkin("table");
  ASSERT_EQ(r.code, 0) << r.err;
  const size_t q2 = r.out.find("Question 2");
  ASSERT_NE(q2, std::string::npos);
  const std::string t1 = r.out.substr(0, q2);
  const std::string t2 = r.out.substr(q2);
  // Printed to 4 decimals, so within 1e-4 of the seed plus half a unit of the last place.
  expect_near_all(row_numbers(t1, "X (mm)"), kSeedX, 1.5e-4, "Q1 X");
  expect_near_all(row_numbers(t1, "Y (mm)"), kSeedY, 1.5e-4, "Q1 Y");
  expect_near_all(row_numbers(t1, "Z (mm)"), kSeedZ, 1.5e-4, "Q1 Z");
  for (const char* label : {"X (mm)", "Y (mm)", "Z (mm)"}) expect_decimals(t1, label, 4);
  EXPECT_EQ(row_tokens(t1, "Y (mm)").at(2), "0.0000");  // never "-0.0000"
  EXPECT_EQ(r.out.find("-0.000 "), std::string::npos);
  expect_near_all(row_numbers(t1, "theta1 (deg)"), {130, 30, 90}, 1e-9, "Q1 theta1");
  expect_near_all(row_numbers(t1, "d (mm)"), {20, 80, 250}, 1e-9, "Q1 d");

  expect_near_all(row_numbers(t2, "theta1 (deg)"), kSeedTheta1, 1.5e-3, "Q2 theta1");
  expect_near_all(row_numbers(t2, "theta2 (deg)"), kSeedTheta2, 1.5e-3, "Q2 theta2");
  expect_near_all(row_numbers(t2, "d (mm)"), kSeedD, 1.5e-3, "Q2 d");
  for (const char* label : {"theta1 (deg)", "theta2 (deg)", "d (mm)"})
    expect_decimals(t2, label, 3);
  // Inputs: the seed's three points, then Question 1's positions.
  std::vector<double> x = {68.4, 298.5, 184.9}, y = {12.0, -250.5, 139.3}, z = {703.9, 535.0, 86.3};
  x.insert(x.end(), kSeedX.begin(), kSeedX.end());
  y.insert(y.end(), kSeedY.begin(), kSeedY.end());
  z.insert(z.end(), kSeedZ.begin(), kSeedZ.end());
  expect_near_all(row_numbers(t2, "X (mm)"), x, 1.5e-4, "Q2 X");
  expect_near_all(row_numbers(t2, "Y (mm)"), y, 1.5e-4, "Q2 Y");
  expect_near_all(row_numbers(t2, "Z (mm)"), z, 1.5e-4, "Q2 Z");
  expect_near_all(row_numbers(t2, "FK X (mm)"), x, 1.5e-4, "Q2 FK X");
  expect_near_all(row_numbers(t2, "FK Z (mm)"), z, 1.5e-4, "Q2 FK Z");
  const auto residual = row_tokens(t2, "|FK(IK(p)) - p| (mm)");
  ASSERT_EQ(residual.size(), 6u);
  for (const std::string& t : residual) {
    EXPECT_TRUE(std::regex_match(t, std::regex("[0-9]\\.[0-9]{2}e[-+][0-9]{2}"))) << t;
    EXPECT_LT(std::stod(t), 1e-9);
  }
  EXPECT_EQ(row_tokens(t2, "status"), std::vector<std::string>(6, "solved"));
}

TEST_F(Cli, TableJsonHasBothTablesAtFullPrecision) {
  const Outcome r = armkin("table --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j.at("question1").size(), 3u);
  ASSERT_EQ(j.at("question2").size(), 6u);
  for (size_t i = 0; i < 3; ++i) {
    const auto& p = j["question1"][i]["position"];
    EXPECT_NEAR(p[0].get<double>(), kSeedX[i], 1e-4);
    EXPECT_NEAR(p[1].get<double>(), kSeedY[i], 1e-4);
    EXPECT_NEAR(p[2].get<double>(), kSeedZ[i], 1e-4);
  }
  for (size_t i = 0; i < 6; ++i) {
    const auto& c = j["question2"][i];
    EXPECT_EQ(c.at("status"), "solved");
    EXPECT_NEAR(c["joints"]["theta1"].get<double>(), kSeedTheta1[i], 1e-3);
    EXPECT_NEAR(c["joints"]["theta2"].get<double>(), kSeedTheta2[i], 1e-3);
    EXPECT_NEAR(c["joints"]["d"].get<double>(), kSeedD[i], 1e-3);
    EXPECT_LT(c.at("residual").get<double>(), 1e-9);
  }
  EXPECT_EQ(j["units"], (json{{"length", "mm"}, {"angle", "deg"}}));
}

TEST_F(Cli, TableHonoursParameterOverrides) {
  const Outcome r = armkin("table --param L1=400");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("parameters overridden by --param: L1 = 400 mm (default 310 mm)"),
            std::string::npos)
      << r.out;
  const std::string t1 = r.out.substr(0, r.out.find("Question 2"));
  std::vector<double> z = kSeedZ;
  for (double& v : z) v += 90.0;  // the shoulder is 90 mm higher
  expect_near_all(row_numbers(t1, "Z (mm)"), z, 1.5e-4, "Q1 Z with L1 = 400");
}

TEST_F(Cli, FkPrintsThePoseOfTheTool) {
  const Outcome r = armkin("fk 130 10 20");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  expect_near_all(row_numbers(r.out, "position (mm)"), {-241.4101, -202.5671, 365.5674}, 1e-4,
                  "position");
  expect_near_all(row_numbers(r.out, "rpy (deg)"), {10, 0, 130}, 1e-4, "rpy");
  const auto quat = row_numbers(r.out, "quaternion (x y z w)");
  ASSERT_EQ(quat.size(), 4u);
  EXPECT_GE(quat[3], 0.0);
  EXPECT_NEAR(std::hypot(std::hypot(quat[0], quat[1]), std::hypot(quat[2], quat[3])), 1.0, 1e-5);
  EXPECT_NE(r.out.find("pose of frame 'tool' in frame 'base'"), std::string::npos);
}

TEST_F(Cli, FkJsonMatchesTheLibrary) {
  const Outcome r = armkin("fk --json 130 10 20");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  for (const char* key : {"frame", "relative_to", "position", "rotation", "rpy", "quaternion",
                          "joints", "within_limits", "units"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["frame"], "tool");
  EXPECT_EQ(j["relative_to"], "base");
  EXPECT_EQ(j["within_limits"], true);
  EXPECT_EQ(j["joints"], (json{{"theta1", 130.0}, {"theta2", 10.0}, {"d", 20.0}}));
  const Eigen::Vector3d p =
      rrp_tool_position(RrpParameters{}, Eigen::Vector3d(130 * kDeg, 10 * kDeg, 0.020)) * 1e3;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(j["position"][i].get<double>(), p[i], 1e-9);
  // Rotation: turret yaw 130 deg then shoulder roll 10 deg; rows are nested arrays.
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(130 * kDeg, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(10 * kDeg, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  ASSERT_EQ(j["rotation"].size(), 3u);
  for (int r0 = 0; r0 < 3; ++r0) {
    ASSERT_EQ(j["rotation"][r0].size(), 3u);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(j["rotation"][r0][c].get<double>(), R(r0, c), 1e-12);
  }
  const Eigen::Quaterniond q(R);
  const double sign = q.w() < 0 ? -1.0 : 1.0;
  EXPECT_NEAR(j["quaternion"][0].get<double>(), sign * q.x(), 1e-12);
  EXPECT_NEAR(j["quaternion"][3].get<double>(), sign * q.w(), 1e-12);
  EXPECT_GE(j["quaternion"][3].get<double>(), 0.0);
}

TEST_F(Cli, UnitsSwitchGivesTheSamePose) {
  const Outcome mm = armkin("fk --json 130 10 20");
  const Outcome m = armkin("fk --json --length m --angle rad " + num(130 * kDeg) + " " +
                           num(10 * kDeg) + " 0.02");
  ASSERT_EQ(mm.code, 0);
  ASSERT_EQ(m.code, 0) << m.err;
  const json a = json::parse(mm.out), b = json::parse(m.out);
  EXPECT_EQ(b["units"], (json{{"length", "m"}, {"angle", "rad"}}));
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(b["position"][i].get<double>() * 1e3, a["position"][i].get<double>(), 1e-9);
    EXPECT_NEAR(b["rpy"][i].get<double>() / kDeg, a["rpy"][i].get<double>(), 1e-9);
  }
  EXPECT_NEAR(b["joints"]["d"].get<double>(), 0.02, 1e-15);
  const Outcome text = armkin("fk --length m --angle rad 0 0 0.1");
  expect_near_all(row_numbers(text.out, "position (m)"), {0, 0.4, 0.31}, 1e-7, "m position");
}

TEST_F(Cli, FkFromToGivesRelativePoses) {
  const Outcome r = armkin("fk --json --from turret --to tool 130 10 20");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["frame"], "tool");
  EXPECT_EQ(j["relative_to"], "turret");
  const Model model = make_rrp_model();
  Data data(model);
  forward_kinematics(model, data, Eigen::Vector3d(130 * kDeg, 10 * kDeg, 0.020));
  const Eigen::Isometry3d T =
      relative_pose(data, model.frame_index("turret"), model.frame_index("tool"));
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(j["position"][i].get<double>(), T.translation()[i] * 1e3, 1e-9);
  }
  EXPECT_NEAR(j["rpy"][0].get<double>(), 10.0, 1e-9);  // only the shoulder roll is left
  const Outcome back = armkin("fk --json --from tool --to base 130 10 20");
  ASSERT_EQ(back.code, 0) << back.err;
  const json k = json::parse(back.out);
  EXPECT_EQ(k["relative_to"], "tool");
  const Eigen::Isometry3d T_tool_base =
      relative_pose(data, model.frame_index("tool"), model.frame_index("base"));
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(k["position"][i].get<double>(), T_tool_base.translation()[i] * 1e3, 1e-9);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(k["rotation"][i][c].get<double>(), T_tool_base.linear()(i, c), 1e-12);
    }
  }
  const Outcome bad = armkin("fk --from nowhere 1 2 3");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--from"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("nowhere"), std::string::npos) << bad.err;
}

TEST_F(Cli, FkAllFramesListsEveryFrame) {
  const Outcome r = armkin("fk --all-frames --json 130 10 20");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["frames"].size(), 4u);
  EXPECT_EQ(j["frames"][2]["frame"], "shoulder");
  EXPECT_EQ(j["frames"][2]["parent"], "turret");
  EXPECT_NEAR(j["frames"][2]["position"][2].get<double>(), 310.0, 1e-9);
  const Outcome text = armkin("fk --all-frames 130 10 20");
  EXPECT_EQ(text.out.find("-0.0000"), std::string::npos) << text.out;  // printed as 0.0000
  expect_near_all(row_numbers(text.out, "tool      shoulder"),
                  {-241.4101, -202.5671, 365.5674, 10, 0, 130}, 1e-4, "tool row");
}

TEST_F(Cli, FkOutsideLimitsWarnsAndComputesAnyway) {
  const Outcome r = armkin("fk --json 130 10 400");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(
      r.err.find("warning: joint 'd' = 400.0000 mm is outside its limits [0.0000, 300.0000] mm"),
      std::string::npos)
      << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["within_limits"], false);
  EXPECT_EQ(j["joints"]["d"], 400.0);  // not clamped
  const Eigen::Vector3d p =
      rrp_tool_position(RrpParameters{}, Eigen::Vector3d(130 * kDeg, 10 * kDeg, 0.4)) * 1e3;
  EXPECT_NEAR(j["position"][0].get<double>(), p[0], 1e-9);
  EXPECT_EQ(j["limit_violations"][0]["joint"], "d");
}

TEST_F(Cli, BadJointInputExits2) {
  Outcome r = armkin("fk 1 2");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("expected 3 joint values"), std::string::npos) << r.err;
  r = armkin("fk 1 2 3 4");
  EXPECT_EQ(r.code, 2);
  r = armkin("fk 1 nan 3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("armkin: error: fk: joint 'theta2': expected a finite number"),
            std::string::npos)
      << r.err;
  r = armkin("fk 1 2 abc");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "");
  r = armkin("ik 1 inf 3");
  EXPECT_EQ(r.code, 2);
  r = armkin("fk");  // stdin is not a terminal and there is no --csv
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no joint values"), std::string::npos) << r.err;
}

TEST_F(Cli, UsageErrorsExit2) {
  Outcome r = armkin("fk --bogus 1 2 3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--bogus"), std::string::npos) << r.err;
  r = armkin("");
  EXPECT_EQ(r.code, 2);
  r = armkin("fk --length cm 1 2 3");
  EXPECT_EQ(r.code, 2);
  r = armkin("fk --robot nosuch 1 2 3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown robot 'nosuch'"), std::string::npos) << r.err;
  r = armkin("fk --param L9=3 1 2 3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no parameter 'L9'"), std::string::npos) << r.err;
  r = armkin("fk --param L1 1 2 3");
  EXPECT_EQ(r.code, 2);
  r = armkin("fk --csv x.csv 1 2 3");
  EXPECT_EQ(r.code, 2);
  r = armkin("ik --seed 1 2 3 4 5 6");  // --seed swallowed the target
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("put X Y Z before --seed"), std::string::npos) << r.err;
}

TEST_F(Cli, HelpAndVersion) {
  Outcome r = armkin("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out.rfind("armkin ", 0), 0u) << r.out;
  for (const char* sub : {"", "fk ", "ik ", "table ", "info "}) {
    r = armkin(std::string(sub) + "--help");
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("Exit codes: 0 success, 1 no solution"), std::string::npos) << sub;
    const char* expected = sub[0] ? "--length mm|m" : "Subcommands:";
    EXPECT_NE(r.out.find(expected), std::string::npos) << sub << r.out;
  }
}

TEST_F(Cli, ParamValuesAreReadInDisplayUnits) {
  const Outcome mm = armkin("fk --json --param L1=400 0 0 0");
  const Outcome m = armkin("fk --json --length m --param L1=0.4 0 0 0");
  ASSERT_EQ(mm.code, 0) << mm.err;
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_NEAR(json::parse(mm.out)["position"][2].get<double>(), 400.0, 1e-9);
  EXPECT_NEAR(json::parse(m.out)["position"][2].get<double>(), 0.4, 1e-12);
  const Outcome deg = armkin("fk --json --param theta2_max=10 0 20 0");  // angle in deg
  EXPECT_EQ(json::parse(deg.out)["within_limits"], false);
}

TEST_F(Cli, IkPrintsThePreferredSolutionAndStatus) {
  const Outcome r = armkin("ik 68.4 12.0 703.9");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("status: solved"), std::string::npos) << r.out;
  const std::smatch m = [&] {
    std::smatch match;
    std::regex_search(r.out, match,
                      std::regex("theta1 = (\\S+) deg, theta2 = (\\S+) deg, d = (\\S+) mm"));
    return match;
  }();
  ASSERT_EQ(m.size(), 4u) << r.out;
  EXPECT_NEAR(std::stod(m[1]), -80.049, 1e-3);
  EXPECT_NEAR(std::stod(m[2]), 80.001, 1e-3);
  EXPECT_NEAR(std::stod(m[3]), 99.975, 1e-3);
}

TEST_F(Cli, IkJsonMatchesTheLibraryInBothUnitSystems) {
  const Outcome r = armkin("ik --json --all 298.5 -250.5 535");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  for (const char* key : {"status", "message", "target", "solutions", "units"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["status"], "solved");
  const IkResult lib = RrpIk(RrpParameters{}).solve(Eigen::Vector3d(0.2985, -0.2505, 0.535));
  ASSERT_EQ(j["solutions"].size(), lib.solutions.size());
  for (size_t k = 0; k < lib.solutions.size(); ++k) {
    const auto& s = j["solutions"][k];
    EXPECT_EQ(s["valid"], lib.solutions[k].valid);
    EXPECT_EQ(s["singular"], lib.solutions[k].singular);
    EXPECT_EQ(s.contains("outside_limits"), !lib.solutions[k].valid);
    EXPECT_NEAR(s["joints"]["theta1"].get<double>(), lib.solutions[k].q[0] / kDeg, 1e-9);
    EXPECT_NEAR(s["q"][2].get<double>(), lib.solutions[k].q[2] * 1e3, 1e-9);
    EXPECT_LT(s["position_error"].get<double>(), 1e-9);
  }
  const Outcome rad = armkin("ik --json --length m --angle rad 0.2985 -0.2505 0.535");
  const json k = json::parse(rad.out);
  ASSERT_EQ(k["solutions"].size(), 1u);  // without --all: the preferred solution only
  EXPECT_NEAR(k["solutions"][0]["joints"]["theta1"].get<double>(), lib.solutions[0].q[0], 1e-12);
  EXPECT_NEAR(k["solutions"][0]["joints"]["d"].get<double>(), lib.solutions[0].q[2], 1e-12);
}

TEST_F(Cli, IkSolutionsSayWhichJointIsOutsideItsLimitsAndWhichAreSingular) {
  // Built-in RRP with theta2 <= 10 deg: the solution needs theta2 = 80.0015 deg.
  Outcome r = armkin("ik --all --param theta2_max=10 68.4 12.0 703.9");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.out.find("outside limits: theta2 by 70.0015 deg"), std::string::npos) << r.out;
  r = armkin("ik --param theta2_max=10 68.4 12.0 703.9");
  EXPECT_NE(r.out.find("(outside limits: theta2 by 70.0015 deg)"), std::string::npos) << r.out;
  // UR5 (URDF and DH) with the wrist straight (q5 = 0): q4 and q6 share one axis, so the closed
  // form gives q4 the seed's value and says so.
  const std::string robots = std::string(ARMKIN_SOURCE_DIR) + "/data/robots/";
  for (const std::string& model : {"--urdf " + quoted(robots + "ur5.urdf") + " --tip tool0",
                                   "--dh " + quoted(robots + "ur5.dh")}) {
    SCOPED_TRACE(model);
    const json pose = json::parse(armkin("fk --json " + model + " 10 -70 80 20 0 30").out);
    std::string target;
    for (const auto& v : pose["position"]) target += fmt::format(" {}", v.get<double>());
    for (const auto& v : pose["quaternion"]) target += fmt::format(" {}", v.get<double>());
    r = armkin("ik --all --json " + model + target);
    ASSERT_EQ(r.code, 0) << r.err;
    const json j = json::parse(r.out);
    int singular = 0;
    for (const auto& s : j["solutions"]) {
      singular += s["singular"].get<bool>() ? 1 : 0;
      EXPECT_EQ(s.contains("outside_limits"), !s["valid"].get<bool>());
    }
    EXPECT_GT(singular, 0) << r.out;
    const Outcome text = armkin("ik --all " + model + target);
    EXPECT_NE(text.out.find("valid, singular (a free joint"), std::string::npos) << text.out;
  }
}

TEST_F(Cli, IkUnreachableSaysByHowMuchAndExits1) {
  const Outcome r = armkin("ik 0 0 2000");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("status: unreachable: the target lies 1090.0000 mm outside the workspace"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("message: target is 1090 mm beyond the outer sphere"), std::string::npos)
      << r.out;
  const Outcome j = armkin("ik --json --length m 0 0 2");
  EXPECT_EQ(j.code, 1);
  const json k = json::parse(j.out);
  EXPECT_EQ(k["status"], "unreachable");
  EXPECT_TRUE(k["solutions"].empty());
  EXPECT_NEAR(k["distance_outside"].get<double>(), 1.09, 1e-12);
}

TEST_F(Cli, IkSingularNamesTheFreeJointAndUsesTheSeed) {
  Outcome r = armkin("ik 0 0 900");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("singular"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("theta1 is free"), std::string::npos) << r.out;
  r = armkin("ik --json 0 0 900 --seed 45 0 0");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["status"], "singular");
  EXPECT_NEAR(j["solutions"][0]["joints"]["theta1"].get<double>(), 45.0, 1e-9);
  EXPECT_NEAR(j["solutions"][0]["joints"]["d"].get<double>(), 290.0, 1e-9);
  r = armkin("ik --json 0 0 900 --seed=-30,0,0");
  EXPECT_NEAR(json::parse(r.out)["solutions"][0]["joints"]["theta1"].get<double>(), -30.0, 1e-9);
}

TEST_F(Cli, IkWithoutASolverExits2) {
  // No joint moves the base frame: no solver can serve it as the tool.
  const Outcome r = armkin("ik --tip base 100 0 100");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no IK solver"), std::string::npos) << r.err;
}

TEST_F(Cli, FkBatchKeepsGoodRowsAroundABadOne) {
  const std::string file = write("q.csv",
                                 "# configurations\n"
                                 "d,theta1,theta2\n"
                                 "20,130,10\n"
                                 "\n"
                                 "80,30,abc\n"
                                 "250,90,20\n"
                                 "1,2\n");
  const Outcome r = armkin("fk --csv " + quoted(file));
  EXPECT_EQ(r.code, 2);
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 5u) << r.out;
  EXPECT_EQ(lines[0], "x,y,z,qx,qy,qz,qw,status");
  auto cells = split(lines[1], ',');
  ASSERT_EQ(cells.size(), 8u);
  EXPECT_NEAR(std::stod(cells[0]), -241.4101, 1e-4);
  EXPECT_NEAR(std::stod(cells[2]), 365.5674, 1e-4);
  EXPECT_GE(std::stod(cells[6]), 0.0);
  EXPECT_EQ(cells[7], "ok");
  EXPECT_EQ(lines[2], ",,,,,,,invalid_input");
  cells = split(lines[3], ',');
  EXPECT_NEAR(std::stod(cells[0]), -516.8309, 1e-4);
  EXPECT_EQ(lines[4], ",,,,,,,invalid_input");
  EXPECT_NE(r.err.find("q.csv: line 5, column 'theta2': expected a number, got 'abc'"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("q.csv: line 7: expected 3 cells as in the header, got 2"),
            std::string::npos)
      << r.err;
}

TEST_F(Cli, FkBatchWithoutHeaderIsPositionalAndFlagsLimits) {
  const Outcome r = armkin("fk --csv - --length m --angle rad", "0,0,0\n0,0,0.5\n");
  EXPECT_EQ(r.code, 0) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[1], "0,0.3,0.31,0,0,0,1,ok");
  EXPECT_EQ(lines[2], "0,0.8,0.31,0,0,0,1,outside_limits");
  EXPECT_NE(r.err.find("<stdin>: line 2: joint 'd' = 0.5000000 m is outside its limits"),
            std::string::npos)
      << r.err;
}

TEST_F(Cli, BatchUnknownColumnIsAnErrorNamingIt) {
  const Outcome r = armkin("ik --csv -", "x,y,zz\n1,2,3\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("<stdin>: line 1: unknown column 'zz'"), std::string::npos) << r.err;
}

TEST_F(Cli, IkBatchUnreachableRowExits1) {
  const Outcome r = armkin("ik --csv -", "x,y,z\n68.4,12,703.9\n0,0,2000\n0,0,900\n");
  EXPECT_EQ(r.code, 1) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 4u) << r.out;
  EXPECT_EQ(lines[0], "status,theta1,theta2,d");
  const auto cells = split(lines[1], ',');
  ASSERT_EQ(cells.size(), 4u);
  EXPECT_EQ(cells[0], "solved");
  EXPECT_NEAR(std::stod(cells[1]), -80.049, 1e-3);
  EXPECT_EQ(lines[2], "unreachable,,,");
  EXPECT_EQ(lines[3].rfind("singular,", 0), 0u);
}

TEST_F(Cli, IkBatchBadRowWinsOverUnreachable) {
  const Outcome r = armkin("ik --csv -", "1,2\n0,0,2000\n68.4,12,703.9\n");
  EXPECT_EQ(r.code, 2);
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[1], "invalid_input,,,");
  EXPECT_EQ(lines[2], "unreachable,,,");
  EXPECT_NE(r.err.find("line 1: expected 3 or 7 cells (x, y, z, qx, qy, qz, qw), got 2"),
            std::string::npos)
      << r.err;
}

TEST_F(Cli, IkBatchAllWritesOneRowPerValidSolution) {
  // Wide theta2 limits give two valid branches for a point off the axis.
  const Outcome r = armkin("ik --csv - --all --param theta2_min=-180 --param theta2_max=180",
                           "300,200,500\n0,0,2000\n");
  EXPECT_EQ(r.code, 1) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_GE(lines.size(), 4u) << r.out;
  EXPECT_EQ(lines[0], "status,solution,theta1,theta2,d");
  EXPECT_EQ(lines[1].rfind("solved,0,", 0), 0u) << lines[1];
  EXPECT_EQ(lines[2].rfind("solved,1,", 0), 0u) << lines[2];
  EXPECT_EQ(lines.back(), "unreachable,,,,");
}

TEST_F(Cli, FkBatchPipedIntoIkBatchReturnsTheJoints) {
  const std::string file = write("q.csv",
                                 "theta1,theta2,d\n"
                                 "130,10,20\n"
                                 "30,50,80\n"
                                 "-45,-30,150\n");
  const Outcome r = shell(cli() + " fk --csv " + quoted(file) + " | " + cli() + " ik --csv -");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 4u) << r.out;
  EXPECT_EQ(lines[0], "status,theta1,theta2,d");
  const std::vector<std::vector<double>> want = {{130, 10, 20}, {30, 50, 80}, {-45, -30, 150}};
  for (size_t i = 0; i < want.size(); ++i) {
    const auto cells = split(lines[i + 1], ',');
    ASSERT_EQ(cells.size(), 4u);
    EXPECT_EQ(cells[0], "solved");
    for (size_t k = 0; k < 3; ++k) EXPECT_NEAR(std::stod(cells[k + 1]), want[i][k], 1e-9);
  }
  // And back again: ik's output (status column and all) feeds fk.
  const Outcome back = shell(cli() + " fk --csv " + quoted(file) + " | " + cli() +
                             " ik --csv - | " + cli() + " fk --csv -");
  ASSERT_EQ(back.code, 0) << back.err;
  EXPECT_NEAR(std::stod(split(lines_of(back.out).at(1), ',').at(0)), -241.4101, 1e-4);
}

TEST_F(Cli, InfoDescribesTheModel) {
  const Outcome r = armkin("info --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["name"], "rrp");
  EXPECT_EQ(j["dof"], (json{"theta1", "theta2", "d"}));
  ASSERT_EQ(j["joints"].size(), 3u);
  EXPECT_EQ(j["joints"][2]["type"], "prismatic");
  EXPECT_EQ(j["joints"][2]["parent"], "shoulder");
  EXPECT_EQ(j["joints"][2]["limits"], (json{0.0, 300.0}));
  EXPECT_EQ(j["joints"][1]["origin_xyz"], (json{0.0, 0.0, 310.0}));
  EXPECT_EQ(j["frames"][1]["parent"], "base");
  EXPECT_EQ(j["closed_form_ik"], true);
  bool found = false;
  for (const auto& p : j["parameters"]) {
    if (p["name"] == "L2") {
      found = true;
      EXPECT_EQ(p["value"], 300.0);
      EXPECT_EQ(p["unit"], "mm");
    }
  }
  EXPECT_TRUE(found);
  const Outcome text = armkin("info --length m --angle rad");
  EXPECT_NE(text.out.find("limits [-3.141593, 3.141593] rad"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("closed-form IK: yes"), std::string::npos);
}

TEST_F(Cli, InteractivePromptAsksForEachJoint) {
  if (std::system("command -v script > /dev/null 2>&1") != 0) GTEST_SKIP() << "no `script`";
  // `script` runs armkin on a pseudo-terminal, so stdin is a tty. "abc" is refused and asked
  // again; the empty answer keeps the default (0 mm for d).
  const Outcome r = shell("script -qec " + quoted(std::string(ARMKIN_CLI) + " fk") + " /dev/null",
                          "130\nabc\n10\n\n");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("theta1 (revolute, deg, limits [-180.0000, 180.0000] deg)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("d (prismatic, mm, limits [0.0000, 300.0000] mm)"), std::string::npos);
  EXPECT_NE(r.out.find("expected a number, got 'abc'; try again"), std::string::npos);
  const Eigen::Vector3d p =
      rrp_tool_position(RrpParameters{}, Eigen::Vector3d(130 * kDeg, 10 * kDeg, 0.0)) * 1e3;
  expect_near_all(row_numbers(r.out, "position (mm)"), {p.x(), p.y(), p.z()}, 1e-4, "position");
}

}  // namespace
}  // namespace armkin
