// The hardening fixes through the command line (and the viewer's API where it takes the input):
// cyclic and deeply nested URDFs, overflowing DH tables, the default chain, byte-order marks,
// escaped echoes, quaternions at any scale, duplicate JSON keys, huge numbers in messages.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "api.hpp"
#include "cli_run.hpp"
#include "robot_options.hpp"

namespace armkin::cli {
namespace {

using testing::CliRun;
using testing::run_cli;
using testing::TempDir;

std::string robots(const std::string& file) {
  return std::string(ARMKIN_SOURCE_DIR) + "/data/robots/" + file;
}

#define EXPECT_HAS(text, part) \
  EXPECT_NE((text).find(part), std::string::npos) << "expected \"" << (part) << "\" in:\n" << (text)

TEST(CliHostile, ACyclicOrDeepUrdfIsAnErrorNotAHang) {
  TempDir dir;
  const std::string cycle = dir.write(
      "cycle.urdf",
      "<robot name=\"c\"><link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>"
      "<joint name=\"ab\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>"
      "<joint name=\"bc\" type=\"fixed\"><parent link=\"b\"/><child link=\"c\"/></joint>"
      "<joint name=\"cb\" type=\"fixed\"><parent link=\"c\"/><child link=\"b\"/></joint></robot>");
  CliRun r = run_cli({"info", "--urdf", cycle});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_HAS(r.err, "link 'b' is the child of two joints, 'ab' and 'cb'");
  std::string deep = "<robot name=\"d\"><link name=\"a\"/>";
  for (int i = 0; i < 40000; ++i) deep += "<x>";
  r = run_cli({"info", "--urdf", dir.write("deep.urdf", deep)});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_HAS(r.err, "XML elements nest more than 100 deep (the nesting limit)");
}

TEST(CliHostile, SingleArmUrdfsNeedNoTip) {
  for (const char* file :
       {"ur5.urdf", "ur10.urdf", "panda.urdf", "iiwa14.urdf", "jaco2_j2s7s300.urdf"}) {
    const CliRun r = run_cli({"info", "--urdf", robots(file)});
    EXPECT_EQ(r.code, 0) << file << "\n" << r.err;
  }
  const CliRun ur5 = run_cli({"fk", "--urdf", robots("ur5.urdf"), "0", "0", "0", "0", "0", "0"});
  EXPECT_EQ(ur5.code, 0) << ur5.err;
  EXPECT_HAS(ur5.out, "tool0");
  const CliRun pr2 = run_cli({"info", "--urdf", robots("pr2.urdf")});
  EXPECT_EQ(pr2.code, 2);
  EXPECT_HAS(pr2.err, "choose a tip with --tip");
}

TEST(CliHostile, AnOverflowingDhTableIsRefusedAtLoad) {
  TempDir dir;
  const std::string dh = dir.write(
      "huge.dh",
      "convention, standard\nangle_unit, rad\njoint, type, a, alpha, d, theta, lower, upper\n"
      "j1, R, 1e308, 0, 1e308, 0, -pi, pi\n"
      "j2, R, 1e308, 0, 1e308, 0, -pi, pi\n");
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"fk", "--dh", dh, "0", "0"},
        std::vector<std::string>{"ik", "--dh", dh, "1", "2", "3"}}) {
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.code, 2) << r.out << r.err;
    EXPECT_HAS(r.err, "joint 'j1'");
    EXPECT_HAS(r.err, "at most 1e+150 m");
    EXPECT_EQ(r.out.find("undefined"), std::string::npos) << r.out;
  }
  const CliRun csv = run_cli({"fk", "--dh", dh, "--csv", "-"}, "0,0\n");
  EXPECT_EQ(csv.code, 2);
  EXPECT_EQ(csv.out.find(",ok"), std::string::npos) << csv.out;
}

TEST(CliHostile, HugeTargetsPrintShortNumbers) {
  const CliRun r = run_cli({"ik", "1e308", "-1e308", "1e308"});
  EXPECT_EQ(r.code, 1) << r.err;
  const std::string all = r.out + r.err;
  EXPECT_EQ(all.find("00000000000000000000"), std::string::npos) << all;
  EXPECT_EQ(all.find("inf mm"), std::string::npos) << all;
  EXPECT_HAS(all, "e+308");
  const CliRun numeric = run_cli({"ik", "--robot", "ur5", "1e308", "-1e308", "1e308"});
  EXPECT_EQ(numeric.code, 1) << numeric.err;
  EXPECT_EQ((numeric.out + numeric.err).find("inf mm"), std::string::npos)
      << numeric.out << numeric.err;
  EXPECT_EQ((numeric.out + numeric.err).find("00000000000000000000"), std::string::npos);
}

TEST(CliHostile, ByteOrderMarksEscapesAndQuaternions) {
  const std::string bom = "\xEF\xBB\xBF";
  const CliRun fk = run_cli({"fk", "--csv", "-"}, bom + "theta1,theta2,d\n130,10,20\n");
  EXPECT_EQ(fk.code, 0) << fk.err;
  EXPECT_HAS(fk.out, ",ok");
  const CliRun escape =
      run_cli({"fk", "--csv", "-"}, "theta1,theta2,d\n\x1b[2J\x1b]0;pwned\x07,1,2\n");
  EXPECT_EQ(escape.code, 2);
  EXPECT_HAS(escape.err, "got '\\x1B[2J\\x1B]0;pwned\\x07'");
  EXPECT_EQ(escape.err.find('\x1b'), std::string::npos);
  const std::string ur5 = robots("ur5.urdf");
  for (const std::vector<std::string>& q :
       {std::vector<std::string>{"0", "0", "0", "1e-300"},
        std::vector<std::string>{"1e300", "1e300", "1e300", "1e300"}}) {
    std::vector<std::string> args = {"ik", "--urdf", ur5, "400", "100", "300"};
    args.insert(args.end(), q.begin(), q.end());
    const CliRun r = run_cli(args);
    EXPECT_NE(r.code, 2) << r.err;
    EXPECT_EQ(r.err.find("quaternion"), std::string::npos) << r.err;
  }
  const CliRun zero = run_cli({"ik", "--urdf", ur5, "400", "100", "300", "0", "0", "0", "0"});
  EXPECT_EQ(zero.code, 2);
  EXPECT_HAS(zero.err, "expected a non-zero finite quaternion");
}

TEST(CliHostile, DuplicateJsonKeysAreRefused) {
  RobotOptions robot;
  const ViewerApi api(make_robot_setup(robot, UnitOptions{}.resolve()), UnitOptions{}.resolve());
  const ApiResponse r = api.handle("POST", "/api/fk", R"({"q": [0, 0, 0], "q": [1, 2, 3]})", {});
  EXPECT_EQ(r.status, 400);
  EXPECT_HAS(r.body, "key 'q' is given twice");
  EXPECT_EQ(api.handle("POST", "/api/fk", R"({"q": [0, 0, 0]})", {}).status, 200);
}

}  // namespace
}  // namespace armkin::cli
