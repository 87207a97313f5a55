// The command line's messages for the rough edges a new user hits first: each says what was
// expected, what came and where, and suggests the nearest name for a typo.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cli_run.hpp"
#include "robot_catalog.hpp"

namespace armkin {
namespace {

using testing::CliRun;
using testing::run_cli;
using testing::TempDir;

#define EXPECT_HAS(text, part)                               \
  EXPECT_NE(std::string(text).find(part), std::string::npos) \
      << "expected \"" << (part) << "\" in:\n"               \
      << (text)

/// Runs armkin, expects exit status `code` and `message` on stderr.
CliRun expect_cli(const std::vector<std::string>& args, int code, const std::string& message) {
  CliRun r = run_cli(args);
  std::string line = "armkin";
  for (const auto& a : args) line += " " + a;
  EXPECT_EQ(r.code, code) << line << "\nstdout:\n" << r.out << "\nstderr:\n" << r.err;
  EXPECT_HAS(r.err, message);
  return r;
}

size_t count_of(const std::string& text, const std::string& part) {
  size_t n = 0;
  for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

TEST(CliMessages, ThreadCountOutOfRange) {
  for (const char* bad : {"-1", "x", "1.5", "100000"}) {
    const CliRun r = expect_cli({"ik", "--csv", "-", "--threads", bad}, 2,
                                std::string("expected a thread count from 0 (every core) to "
                                            "1024, got '") +
                                    bad + "'");
    EXPECT_EQ(r.err.find("797693"), std::string::npos) << r.err;  // no 300-digit bound
  }
  expect_cli({"fk", "--csv", "-", "--threads", "-1"}, 2, "got '-1'");
}

TEST(CliMessages, UnknownCommandSuggestsTheNearest) {
  CliRun r = expect_cli({"fx", "1", "2", "3"}, 2, "unknown command 'fx': did you mean 'fk'?");
  EXPECT_HAS(r.err, "expected one of fk, ik, table");
  expect_cli({"jacobain"}, 2, "did you mean 'jacobian'?");
  r = expect_cli({"frobnicate"}, 2, "unknown command 'frobnicate': expected one of fk, ik");
  EXPECT_EQ(r.err.find("did you mean"), std::string::npos) << r.err;
  expect_cli({}, 2, "A subcommand is required");
}

TEST(CliMessages, UnknownOptionSuggestsTheNearest) {
  expect_cli({"fk", "--tpi", "tool", "1", "2", "3"}, 2,
             "fk: unknown option '--tpi': did you mean '--tip'?");
  expect_cli({"ik", "--threds=2", "--csv", "-"}, 2, "did you mean '--threads'?");
  const CliRun r =
      expect_cli({"info", "--zzzzzz"}, 2, "info: unknown option '--zzzzzz' (`armkin info --help`");
  EXPECT_EQ(r.err.find("did you mean"), std::string::npos) << r.err;
}

TEST(CliMessages, GlobalOptionsBeforeTheSubcommand) {
  const CliRun before =
      run_cli({"--length", "m", "--angle", "rad", "fk", "2.2689", "0.1745", "0.02"});
  const CliRun after =
      run_cli({"fk", "--length", "m", "--angle", "rad", "2.2689", "0.1745", "0.02"});
  EXPECT_EQ(before.code, 0) << before.err;
  EXPECT_EQ(before.out, after.out);
  EXPECT_HAS(before.out, "m");
  const std::string ur5 = testing::robot_file("ur5.urdf");
  const CliRun model_first = run_cli({"--urdf", ur5, "--tip", "tool0", "info"});
  EXPECT_EQ(model_first.code, 0) << model_first.err;
  EXPECT_EQ(model_first.out, run_cli({"info", "--urdf", ur5, "--tip", "tool0"}).out);
}

TEST(CliMessages, ParamOnARobotWithoutParameters) {
  const CliRun r =
      expect_cli({"fk", "--robot", "puma560", "--param", "L1=3", "0", "0", "0", "0", "0", "0"}, 2,
                 "--param L1: robot 'puma560' has no parameters");
  EXPECT_HAS(r.err, "--dh FILE");
  EXPECT_EQ(r.err.find("expected one of \n"), std::string::npos) << r.err;
  // A robot with parameters still lists them.
  expect_cli({"fk", "--param", "L9=3", "0", "0", "0"}, 2, "expected one of L1, L2");
}

TEST(CliMessages, UrdfThatIsNotXml) {
  const TempDir dir;
  expect_cli({"info", "--urdf", dir.write("notes.urdf", "theta1,theta2,d\n1,2,3\n")}, 2,
             "notes.urdf: not a URDF: expected an XML document starting with '<' (<robot "
             "name=...>), got text starting with 'theta1,theta2,d'");
  expect_cli({"info", "--urdf", dir.write("blank.urdf", "  \n\n")}, 2,
             "blank.urdf: not a URDF: expected an XML document (<robot name=...>), got only "
             "white space");
  expect_cli({"info", "--urdf", dir.write("empty.urdf", "")}, 2, "got an empty file");
}

TEST(CliMessages, ChainWithoutMovableJoints) {
  const std::string ur5 = testing::robot_file("ur5.urdf");
  for (const char* command : {"fk", "jacobian"}) {
    const CliRun r =
        expect_cli({command, "--urdf", ur5, "--base", "base_link", "--tip", "base", "1"}, 2,
                   "has no movable joint (fixed joints only)");
    EXPECT_HAS(r.err, "from 'base_link' to 'base'");
    EXPECT_EQ(r.err.find("expected 0 values ()"), std::string::npos) << r.err;
  }
  expect_cli({"fk", "--urdf", ur5, "--base", "base_link", "--tip", "base"}, 2,
             "fk: the chain of model");
}

TEST(CliMessages, QuaternionTogetherWithRpy) {
  const CliRun r = expect_cli({"ik", "--urdf", testing::robot_file("ur5.urdf"), "--tip", "tool0",
                               "400", "100", "300", "0", "0", "0", "1", "--rpy", "180", "0", "90"},
                              2, "orientation is given twice, as a quaternion");
  EXPECT_HAS(r.err, "--rpy R P Y: give one of them");
  EXPECT_EQ(r.err.find("got 7 values"), std::string::npos) << r.err;
}

TEST(CliMessages, UrdfdomWarningsOnceEachAndSummarised) {
  // Three links with undefined materials: urdfdom warns twice about each.
  const std::string link = R"(<link name="%s"><visual><geometry><box size="1 1 1"/></geometry>
      <material name="%m"/></visual></link>)";
  auto make_link = [&](const std::string& name, const std::string& material) {
    std::string text = link;
    text.replace(text.find("%s"), 2, name);
    text.replace(text.find("%m"), 2, material);
    return text;
  };
  const std::string urdf = "<robot name=\"painted\">" + make_link("a", "grey") +
                           make_link("b", "grey") + make_link("c", "blue") +
                           R"(<joint name="j1" type="revolute"><parent link="a"/><child link="b"/>
      <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="j2" type="revolute"><parent link="b"/><child link="c"/>
      <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>)";
  const TempDir dir;
  const std::string path = dir.write("painted.urdf", urdf);
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"info", "--urdf", path},
        std::vector<std::string>{"fk", "--urdf", path, "0", "0"}}) {
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(count_of(r.err, "link 'a' material 'grey' undefined"), 1u) << r.err;
    EXPECT_EQ(count_of(r.err, "link 'b' material 'grey' undefined"), 1u) << r.err;
    EXPECT_EQ(count_of(r.err, "link 'c' material 'blue' undefined"), 1u) << r.err;
    EXPECT_HAS(r.err, "distinct urdfdom warnings above, each shown once");
  }
}

}  // namespace
}  // namespace armkin
