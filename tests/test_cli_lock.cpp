// --lock JOINT=VALUE on the command line (info, ik, ik --all, ik --csv) and the viewer API's
// "lock": the locked iiwa and an SRS DH arm name the intersecting-shoulder family, the Panda with
// joint 7 locked the same family read from the tip, every solution
// keeps the locked value, and every bad lock is exit 2 (a 400 for the API) with its message.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "api.hpp"
#include "cli_fixture.hpp"
#include "robot_catalog.hpp"
#include "robot_options.hpp"

namespace armkin {
namespace {

using namespace testing_cli;
using nlohmann::json;
using CliLock = CliTest;

const std::string kIiwa = std::string(ARMKIN_SOURCE_DIR) + "/data/robots/iiwa14.urdf";
const std::string kIiwaOptions = "--urdf " + quoted(kIiwa);
/// The pose of q = 10, 30, 20, -60, 15, 40, 5 deg (mm, quaternion x y z w).
const std::string kPose =
    "634.2628468868746 294.76173808990484 663.2294470487233 0.1579269500811154 "
    "0.3726756170747652 0.27515702987278373 0.8720439047362282";

std::string solver_line(const std::string& out) {
  for (const std::string& line : lines_of(out)) {
    if (line.rfind("IK solver: ", 0) == 0) return line;
  }
  return "";
}

TEST_F(CliLock, InfoNamesTheFamilyOfTheLockedChain) {
  Outcome r = armkin("info " + kIiwaOptions + " --lock iiwa_joint_3=0.3 --angle rad");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(solver_line(r.out), "IK solver: analytic (spherical wrist, intersecting shoulder)");
  EXPECT_NE(r.out.find("locked joints (IK): iiwa_joint_3 = 0.300000 rad"), std::string::npos);
  r = armkin("info " + kIiwaOptions + " --lock iiwa_joint_3=0");  // axes 2 and 3 parallel
  EXPECT_EQ(solver_line(r.out), "IK solver: analytic (spherical wrist)");
  r = armkin("info " + kIiwaOptions);
  EXPECT_NE(solver_line(r.out).find("numerical"), std::string::npos);
  r = armkin("info --json " + kIiwaOptions + " --lock iiwa_joint_3=-45");
  ASSERT_EQ(r.code, 0) << r.err;
  const json info = json::parse(r.out);
  EXPECT_EQ(info["ik_method"], "analytic");
  EXPECT_EQ(info["ik_solver"], "analytic (spherical wrist, intersecting shoulder)");
  EXPECT_EQ(info["ik_locks"], json({{"iiwa_joint_3", -45.0}}));
  // A DH model: the same family; its elbow locked instead has none, and says why.
  const std::string dh = write("srs7.dh", testing::kSrsDh);
  r = armkin("info --dh " + quoted(dh) + " --lock joint3=20");
  EXPECT_EQ(solver_line(r.out), "IK solver: analytic (spherical wrist, intersecting shoulder)");
  r = armkin("info --dh " + quoted(dh) + " --lock joint4=20");
  EXPECT_NE(solver_line(r.out).find("spherical wrist, intersecting shoulder: axis 3 passes "
                                    "through the shoulder point"),
            std::string::npos)
      << r.out;
}

TEST_F(CliLock, IkAllAndCsvKeepTheLockedValue) {
  Outcome r = armkin("ik --json --all " + kIiwaOptions + " --lock iiwa_joint_3=20 " + kPose);
  ASSERT_EQ(r.code, 0) << r.err;
  const json answer = json::parse(r.out);
  EXPECT_EQ(answer["solver"], "analytic (spherical wrist, intersecting shoulder)");
  ASSERT_EQ(answer["solutions"].size(), 8u);
  bool generating = false;
  for (const json& s : answer["solutions"]) {
    EXPECT_EQ(s["q"][2].get<double>(), 20.0);
    const std::vector<double> q = s["q"].get<std::vector<double>>();
    const std::vector<double> want = {10, 30, 20, -60, 15, 40, 5};
    double d = 0.0;
    for (std::size_t j = 0; j < 7; ++j) d = std::max(d, std::abs(q[j] - want[j]));
    generating = generating || d < 1e-9;
  }
  EXPECT_TRUE(generating);
  // A batch: each row's solutions keep 20 deg; the preferred one is the generating q.
  std::string csv = "x,y,z,qx,qy,qz,qw\n" + kPose + "\n";
  for (char& c : csv) c = c == ' ' ? ',' : c;
  const std::string file = write("targets.csv", csv);
  r = armkin("ik " + kIiwaOptions + " --lock iiwa_joint_3=20 --csv " + quoted(file) + " --all");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = lines_of(r.out);
  ASSERT_EQ(rows.size(), 4u) << r.out;  // header and the 3 valid solutions
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_EQ(split(rows[i], ',')[4], "20") << rows[i];
  r = armkin("ik " + kIiwaOptions + " --lock iiwa_joint_3=20 --csv " + quoted(file));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(split(lines_of(r.out).at(1), ',')[0], "solved");
  EXPECT_EQ(split(lines_of(r.out).at(1), ',')[3], "20");
}

const std::string kPanda = std::string(ARMKIN_SOURCE_DIR) + "/data/robots/panda.urdf";
const std::string kPandaOptions = "--urdf " + quoted(kPanda);
const char* const kFromTheTip =
    "analytic (spherical wrist, intersecting shoulder, read from the tip)";

TEST_F(CliLock, PandaJoint7LockedIsAClosedFormReadFromTheTip) {
  // The pose (mm, quaternion x y z w) of q (deg) by `armkin fk --json`.
  auto pose_of = [&](const std::string& q) {
    const Outcome fk = armkin("fk --json " + kPandaOptions + " " + q);
    EXPECT_EQ(fk.code, 0) << fk.err;
    const json pose_json = json::parse(fk.out);
    std::string pose;
    for (const json& v : pose_json["position"]) pose += fmt::format("{:.17g} ", v.get<double>());
    for (const json& v : pose_json["quaternion"]) pose += fmt::format("{:.17g} ", v.get<double>());
    return pose;
  };
  Outcome r = armkin("info " + kPandaOptions + " --lock panda_joint7=0");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(solver_line(r.out), std::string("IK solver: ") + kFromTheTip);
  r = armkin("info --json " + kPandaOptions + " --lock panda_joint7=160");
  EXPECT_EQ(json::parse(r.out)["ik_solver"], kFromTheTip);
  EXPECT_EQ(json::parse(r.out)["ik_method"], "analytic");
  // The iiwa 7's rounded URDF misses by 1.1e-6 m read from the tip too: the reason says both.
  r = armkin("info --urdf " + quoted(std::string(ARMKIN_SOURCE_DIR) + "/data/robots/iiwa7.urdf") +
             " --lock joint_7=20");
  EXPECT_NE(solver_line(r.out).find("no closed form: no closed-form family, read from the base: "
                                    "spherical wrist: axes 4, 5, 6 miss a common point by 0.2 m"),
            std::string::npos)
      << r.out;
  EXPECT_NE(solver_line(r.out).find("; nor read from the tip: spherical wrist: axes 3, 2, 1 miss "
                                    "a common point by 1.098e-06 m (> 1e-06 m)"),
            std::string::npos)
      << r.out;
  // ik --all at a lock value of 0 and one near the limit (166 deg): every branch, the generating
  // q among them, the locked value in place, outside-limit ones naming the joint.
  for (const char* q7 : {"0", "160"}) {
    const std::string q = std::string("20 -40 30 -100 25 80 ") + q7;
    const std::string pose = pose_of(q);
    r = armkin("ik --json --all " + kPandaOptions + " --lock panda_joint7=" + q7 + " " + pose);
    ASSERT_EQ(r.code, 0) << r.err;
    const json answer = json::parse(r.out);
    EXPECT_EQ(answer["solver"], kFromTheTip);
    EXPECT_EQ(answer["status"], "solved");
    EXPECT_EQ(answer["iterations"], 0);
    ASSERT_EQ(answer["solutions"].size(), 8u) << q7;
    bool generating = false;
    for (const json& s : answer["solutions"]) {
      EXPECT_EQ(s["q"][6].get<double>(), std::stod(q7));
      const std::vector<double> got = s["q"].get<std::vector<double>>();
      const std::vector<double> want = {20, -40, 30, -100, 25, 80, std::stod(q7)};
      double d = 0.0;
      for (std::size_t j = 0; j < 7; ++j) d = std::max(d, std::abs(got[j] - want[j]));
      generating = generating || d < 1e-6;
      EXPECT_LT(s["position_error"].get<double>(), 1e-7);  // mm
      if (!s["valid"].get<bool>()) {
        EXPECT_EQ(s["outside_limits"]["joint"].get<std::string>().rfind("panda_joint", 0), 0u);
      }
    }
    EXPECT_TRUE(generating) << q7;
    // The CSV batch with --all: every row keeps the locked value.
    std::string csv = "x,y,z,qx,qy,qz,qw\n" + pose + "\n";
    for (char& c : csv) c = c == ' ' ? ',' : c;
    for (std::size_t at; (at = csv.find(",\n")) != std::string::npos;) csv.erase(at, 1);
    const std::string file = write("panda.csv", csv);
    r = armkin("ik " + kPandaOptions + " --lock panda_joint7=" + q7 + " --csv " + quoted(file) +
               " --all");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto rows = lines_of(r.out);
    ASSERT_GE(rows.size(), 3u) << r.out;  // the header and the valid solutions
    for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_EQ(split(rows[i], ',')[8], q7) << rows[i];
  }
}

TEST_F(CliLock, EveryBadLockIsExit2WithItsMessage) {
  const std::pair<std::string, std::string> cases[] = {
      {"--lock iiwa_jiont_3=20",
       "--lock iiwa_jiont_3=20: lock: unknown joint 'iiwa_jiont_3' in model 'iiwa14': expected "
       "one of iiwa_joint_1, iiwa_joint_2, iiwa_joint_3, iiwa_joint_4, iiwa_joint_5, "
       "iiwa_joint_6, iiwa_joint_7 (did you mean 'iiwa_joint_3'?)"},
      {"--lock tool0_joint=1", "--lock tool0_joint=1: lock tool0_joint: the joint is fixed"},
      {"--lock iiwa_joint_3=200",
       "lock iiwa_joint_3: value 3.490658503988659 rad lies outside its limits [-2.96705972839, "
       "2.96705972839] rad"},
      {"--lock iiwa_joint_3", "--lock: expected JOINT=VALUE, got 'iiwa_joint_3'"},
      {"--lock iiwa_joint_3=abc", "--lock iiwa_joint_3=abc: expected a number, got 'abc'"},
      {"--lock iiwa_joint_3=inf", "--lock iiwa_joint_3=inf: expected a finite number, got 'inf'"},
      {"--lock iiwa_joint_3=1 --lock iiwa_joint_3=2",
       "lock iiwa_joint_3: the joint is locked twice"},
      {"--lock iiwa_joint_1=0 --lock iiwa_joint_2=0 --lock iiwa_joint_3=0 --lock iiwa_joint_4=0 "
       "--lock iiwa_joint_5=0 --lock iiwa_joint_6=0 --lock iiwa_joint_7=0",
       "lock: locking 7 of the 7 joints of model 'iiwa14' leaves no moving joint"},
  };
  for (const auto& [lock, message] : cases) {
    for (const std::string command : {"info", "ik --all"}) {
      const std::string target = command == "info" ? "" : " 600 0 600";
      const Outcome r = armkin(command + " " + kIiwaOptions + " " + lock + target);
      EXPECT_EQ(r.code, 2) << command << lock;
      EXPECT_NE(r.err.find(message), std::string::npos) << command << lock << "\n" << r.err;
    }
  }
}

TEST(ApiLock, TheRequestLockHoldsTheJointAndBadOnesAre400) {
  using namespace armkin::cli;
  const Units deg{LengthUnit::mm, AngleUnit::deg};
  RobotOptions options;
  options.urdf = kIiwa;
  const ViewerApi api(make_robot_setup(options, deg), deg);
  const std::string target =
      R"("target": [634.2628468868746, 294.76173808990484, 663.2294470487233], "quaternion": )"
      R"([0.1579269500811154, 0.3726756170747652, 0.27515702987278373, 0.8720439047362282])";
  ApiResponse r = api.ik("{" + target + R"(, "all": true, "lock": {"iiwa_joint_3": 20}})");
  ASSERT_EQ(r.status, 200) << r.body;
  const json answer = json::parse(r.body);
  EXPECT_EQ(answer["solver"], "analytic (spherical wrist, intersecting shoulder)");
  ASSERT_EQ(answer["solutions"].size(), 8u);
  for (const json& s : answer["solutions"]) EXPECT_EQ(s["q"][2].get<double>(), 20.0);
  // Without "lock" the same API solves every joint (numerically).
  r = api.ik("{" + target + "}");
  EXPECT_NE(json::parse(r.body)["solver"].get<std::string>().find("numerical"), std::string::npos);
  // `serve --lock`: the server's setup holds the lock for every request.
  options.locks = {"iiwa_joint_3=20"};
  const ViewerApi served(make_robot_setup(options, deg), deg);
  r = served.ik("{" + target + R"(, "all": true})");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(json::parse(r.body)["solver"], "analytic (spherical wrist, intersecting shoulder)");
  EXPECT_EQ(json::parse(r.body)["solutions"].size(), 8u);
  const std::pair<std::string, std::string> bad[] = {
      {R"([20])", "ik: key 'lock': expected an object {\"joint\": value}, got [20]"},
      {R"({"iiwa_joint_3": "x"})", "ik: lock 'iiwa_joint_3': expected a number, got \"x\""},
      {R"({"iiwa_jiont_3": 1})", "(did you mean 'iiwa_joint_3'?)"},
      {R"({"iiwa_joint_3": 500})", "lock iiwa_joint_3: value 8.72664625997164"},
  };
  // The Panda with joint 7 locked: the closed form read from the tip, every branch.
  RobotOptions panda;
  panda.urdf = kPanda;
  const ViewerApi panda_api(make_robot_setup(panda, deg), deg);
  r = panda_api.ik(
      R"({"target": [85.21727584749173, 378.04581258355904, 669.625615157172], "quaternion": )"
      R"([-0.6434220448787504, -0.7541521652169034, -0.12365668571321012, 0.04440279204203401], )"
      R"("all": true, "lock": {"panda_joint7": 0}})");
  ASSERT_EQ(r.status, 200) << r.body;
  const json from_tip = json::parse(r.body);
  EXPECT_EQ(from_tip["solver"], kFromTheTip);
  ASSERT_EQ(from_tip["solutions"].size(), 8u);
  const std::vector<double> want = {20, -40, 30, -100, 25, 80, 0};  // the pose's q, deg
  bool generating = false;
  for (const json& s : from_tip["solutions"]) {
    EXPECT_EQ(s["q"][6].get<double>(), 0.0);
    const std::vector<double> got = s["q"].get<std::vector<double>>();
    double d = 0.0;
    for (std::size_t j = 0; j < 7; ++j) d = std::max(d, std::abs(got[j] - want[j]));
    generating = generating || d < 1e-6;
  }
  EXPECT_TRUE(generating);
  for (const auto& [lock, message] : bad) {
    r = api.ik("{" + target + R"(, "lock": )" + lock + "}");
    EXPECT_EQ(r.status, 400) << lock << ": " << r.body;
    EXPECT_NE(json::parse(r.body)["error"].get<std::string>().find(message), std::string::npos)
        << r.body;
  }
}

}  // namespace
}  // namespace armkin
