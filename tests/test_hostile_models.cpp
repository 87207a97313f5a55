// Hostile and huge models (issue "Hardening, round two"): URDF cycles and self-loops, deep XML
// nesting, size limits, the default chain of single-arm trees, models whose size overflows, and
// loaders that stay near-linear for long chains. Each test runs in well under a second or two in
// Release; ARMKIN_TEST_LONG_CHAIN raises the long chains' length.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>

#include "armkin/data.hpp"
#include "armkin/error.hpp"
#include "armkin/ik/serial_chain.hpp"
#include "armkin/ik/solver.hpp"
#include "armkin/io/csv.hpp"
#include "armkin/io/dh.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/message_text.hpp"
#include "armkin/pose.hpp"
#include "armkin/robots/registry.hpp"
#include "io/urdf_checks.hpp"
#include "robot_catalog.hpp"

namespace armkin {
namespace {

using testing::error_of;
using testing::robot_file;

std::string link(const std::string& name) {
  return "<link name=\"" + name + "\"/>";
}

std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child, const std::string& xyz = "0 0 0.1") {
  std::string limit = type == "revolute" || type == "prismatic"
                          ? "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>"
                          : "";
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent +
         "\"/><child link=\"" + child + "\"/><origin xyz=\"" + xyz + "\"/><axis xyz=\"0 0 1\"/>" +
         limit + "</joint>";
}

std::string robot(const std::string& body) {
  return "<robot name=\"r\">" + body + "</robot>";
}

/// A chain root -> l1 -> ... -> l<n> of revolute joints, written without holding a tree.
std::string long_chain(int n) {
  std::string xml = "<robot name=\"long\">" + link("l0");
  xml.reserve(static_cast<size_t>(n) * 260);
  for (int i = 1; i <= n; ++i) {
    xml += link("l" + std::to_string(i));
    xml += joint("j" + std::to_string(i), "revolute", "l" + std::to_string(i - 1),
                 "l" + std::to_string(i), "0 0 0.001");
  }
  return xml + "</robot>";
}

int long_chain_length(int fallback) {
  const char* text = std::getenv("ARMKIN_TEST_LONG_CHAIN");
  return text != nullptr && std::atoi(text) > 0 ? std::atoi(text) : fallback;
}

TEST(HostileUrdf, ASelfLoopIsRefusedByName) {
  const std::string xml = robot(link("base") + link("a") + joint("j1", "revolute", "base", "a") +
                                joint("loop", "revolute", "a", "a"));
  const std::string message = error_of([&] { (void)load_urdf_string(xml, {}, "self.urdf"); });
  EXPECT_CONTAINS(message, "self.urdf: joint 'loop' has link 'a' as both parent and child");
  EXPECT_CONTAINS(error_of([&] { (void)inspect_urdf_string(xml, "self.urdf"); }), "'loop'");
}

TEST(HostileUrdf, CyclesAreRefusedByName) {
  // a -> b -> c -> b: b has two parent joints.
  const std::string two_parents =
      robot(link("a") + link("b") + link("c") + joint("ab", "revolute", "a", "b") +
            joint("bc", "revolute", "b", "c") + joint("cb", "revolute", "c", "b"));
  const std::string message = error_of([&] { (void)load_urdf_string(two_parents, {}, "c.urdf"); });
  EXPECT_CONTAINS(message, "c.urdf: link 'b' is the child of two joints");
  EXPECT_CONTAINS(message, "'ab'");
  EXPECT_CONTAINS(message, "'cb'");
  // A loop beside the tree, x -> y -> z -> x, which a walk down from the root never reaches.
  const std::string apart =
      robot(link("root") + link("arm") + link("x") + link("y") + link("z") +
            joint("j", "revolute", "root", "arm") + joint("xy", "revolute", "x", "y") +
            joint("yz", "revolute", "y", "z") + joint("zx", "revolute", "z", "x"));
  const std::string cycle = error_of([&] { (void)inspect_urdf_string(apart, "apart.urdf"); });
  EXPECT_CONTAINS(cycle, "apart.urdf");
  EXPECT_CONTAINS(cycle, "cycle");
}

TEST(HostileUrdf, DeepNestingIsRefusedBeforeTheXmlParser) {
  // A valid robot with 40,000 nested elements inside it (TinyXML would overflow its stack).
  std::string xml =
      "<robot name=\"r\">" + link("base") + link("a") + joint("j", "revolute", "base", "a");
  for (int i = 0; i < 40000; ++i) xml += "<x>";
  for (int i = 0; i < 40000; ++i) xml += "</x>";
  xml += "</robot>";
  const std::string message = error_of([&] { (void)load_urdf_string(xml, {}, "deep.urdf"); });
  EXPECT_CONTAINS(message, "deep.urdf:1: XML elements nest more than 100 deep (the nesting limit)");
  // Nesting inside comments, CDATA and attribute values does not count; 100 levels are fine.
  std::string fine = "<robot name=\"r\"><!--";
  for (int i = 0; i < 500; ++i) fine += "<x>";
  fine += "--><![CDATA[<a><b>]]>" + link("base") + link("a") + joint("j", "revolute", "base", "a");
  fine += "<extra note=\"<a><b><c>\">";
  for (int i = 0; i < 97; ++i) fine += "<x>";
  for (int i = 0; i < 97; ++i) fine += "</x>";
  fine += "</extra></robot>";
  EXPECT_EQ(load_urdf_string(fine).dof(), 1);
}

TEST(HostileUrdf, MoreLinksThanTheLimitAreRefusedBeforeUrdfdom) {
  // A chain of a million links crashed urdfdom (stack overflow in its recursion over the chain).
  std::string xml = "<robot name=\"r\">";
  for (size_t i = 0; i <= detail::kUrdfMaxLinks; ++i) xml += "<link name=\"l\"/>";
  xml += "</robot>";
  EXPECT_CONTAINS(error_of([&] { (void)inspect_urdf_string(xml, "many.urdf"); }),
                  "many.urdf:1: the URDF has more than 100000 links (the link limit");
}

TEST(HostileUrdf, TextBeyondTheSizeLimitIsRefused) {
  // The limit lowered to 1000 bytes (kUrdfMaxBytes is 512 MiB: too much to allocate in a test).
  EXPECT_CONTAINS(error_of([] { detail::check_urdf_text(std::string(1001, ' '), "big", 1000); }),
                  "big: the URDF has 1001 bytes: at most 1000 are read (the size limit)");
  EXPECT_NO_THROW(detail::check_urdf_text(std::string(1000, ' '), "big", 1000));
  EXPECT_EQ(detail::kUrdfMaxBytes, size_t{512} << 20);
}

// The default chain without --tip: the one longest chain of moving joints, to its deepest link.
TEST(HostileUrdf, DefaultChainOfEverySingleArmRobot) {
  const std::map<std::string, std::string> tips = {
      {"ur5.urdf", "tool0"},
      {"ur10.urdf", "tool0"},
      {"ur5e.urdf", "tool0"},
      {"panda.urdf", "panda_hand_tcp"},
      {"iiwa14.urdf", "iiwa_link_ee"},  // its joint is tool0_joint
      {"jaco2_j2s7s300.urdf", "j2s7s300_link_7"},
      {"abb_irb6640.urdf", "tool0"},
      {"kinova_gen3.urdf", "end_effector_link"},
      {"puma560.urdf", "link7"},
      {"kuka_kr210.urdf", "tool0"},
  };
  for (const auto& [file, tip] : tips) {
    SCOPED_TRACE(file);
    const Model model = load_urdf_file(robot_file(file));
    EXPECT_EQ(model.frames()[static_cast<size_t>(model.tool_frame())].name, tip);
  }
  EXPECT_EQ(load_urdf_file(robot_file("panda.urdf")).dof(), 7);
  EXPECT_EQ(load_urdf_file(robot_file("jaco2_j2s7s300.urdf")).dof(), 7);
}

TEST(HostileUrdf, DefaultChainOfMobileArmsLikeFetchAndSawyer) {
  // Fetch's shape: wheels and a 2-joint head beside a torso + 7-joint arm; two fingers below
  // gripper_link. The arm is the longest chain; the fingers tie and are shorter: it ends above
  // them.
  std::string fetch = link("base_link") + link("l_wheel") + link("r_wheel") + link("torso") +
                      link("head_pan") + link("head_tilt") + link("gripper_link") +
                      link("l_finger") + link("r_finger");
  fetch += joint("l_wheel_joint", "continuous", "base_link", "l_wheel") +
           joint("r_wheel_joint", "continuous", "base_link", "r_wheel") +
           joint("torso_lift", "prismatic", "base_link", "torso") +
           joint("head_pan_joint", "revolute", "torso", "head_pan") +
           joint("head_tilt_joint", "revolute", "head_pan", "head_tilt");
  std::string parent = "torso";
  for (int i = 1; i <= 7; ++i) {
    fetch += link("arm" + std::to_string(i)) +
             joint("arm_joint" + std::to_string(i), "revolute", parent, "arm" + std::to_string(i));
    parent = "arm" + std::to_string(i);
  }
  fetch += joint("gripper_axis", "fixed", parent, "gripper_link") +
           joint("l_finger_joint", "prismatic", "gripper_link", "l_finger") +
           joint("r_finger_joint", "prismatic", "gripper_link", "r_finger");
  const Model fetch_model = load_urdf_string(robot(fetch), {}, "fetch.urdf");
  EXPECT_EQ(fetch_model.frames()[static_cast<size_t>(fetch_model.tool_frame())].name,
            "gripper_link");
  EXPECT_EQ(fetch_model.dof(), 8);  // torso lift + 7 arm joints
  // Sawyer's shape: a head pan beside the arm, a fixed hand at the end.
  std::string sawyer = link("base") + link("head") + link("hand");
  sawyer += joint("head_pan", "revolute", "base", "head");
  parent = "base";
  for (int i = 0; i < 7; ++i) {
    sawyer += link("l" + std::to_string(i)) +
              joint("j" + std::to_string(i), "revolute", parent, "l" + std::to_string(i));
    parent = "l" + std::to_string(i);
  }
  sawyer += joint("hand_joint", "fixed", parent, "hand");
  const Model sawyer_model = load_urdf_string(robot(sawyer), {}, "sawyer.urdf");
  EXPECT_EQ(sawyer_model.frames()[static_cast<size_t>(sawyer_model.tool_frame())].name, "hand");
  EXPECT_EQ(sawyer_model.dof(), 7);
}

TEST(HostileUrdf, TreesOfSeveralArmsListTheTipsByMovingDepth) {
  for (const char* file : {"abb_yumi.urdf", "baxter.urdf", "pr2.urdf"}) {
    SCOPED_TRACE(file);
    const std::string message = error_of([&] { (void)load_urdf_file(robot_file(file)); });
    EXPECT_CONTAINS(message, "the tree branches at link");
    EXPECT_CONTAINS(message, "choose a tip with --tip");
    EXPECT_CONTAINS(message, "moving joints");
  }
  const std::string yumi = error_of([] { (void)load_urdf_file(robot_file("abb_yumi.urdf")); });
  // Listed deepest first: a finger of a 7-joint arm (8 moving joints) before anything shallower.
  const size_t finger = yumi.find("gripper_r_finger_r (8 moving joints");
  EXPECT_NE(finger, std::string::npos) << yumi;
}

TEST(OverflowingModels, ADhTableThatOverflowsIsRefusedAtLoad) {
  const std::string dh =
      "convention, standard\nangle_unit, rad\njoint, type, a, alpha, d, theta, lower, upper\n"
      "j1, R, 1e308, 0, 1e308, 0, -pi, pi\nj2, R, 1e308, 0, 1e308, 0, -pi, pi\n";
  const std::string message = error_of([&] { (void)load_dh_string(dh, "huge.dh"); });
  EXPECT_CONTAINS(message, "joint 'j1'");
  EXPECT_CONTAINS(message, "the chain's size reaches 1e+308 m at this joint");
  EXPECT_CONTAINS(message, "at most 1e+150 m");
  // Large but finite: refused at the joint where the sum passes the bound.
  const std::string big =
      "convention, standard\nangle_unit, rad\njoint, type, a, alpha, d, theta, lower, upper\n"
      "j1, R, 6e149, 0, 0, 0, -pi, pi\nj2, R, 6e149, 0, 0, 0, -pi, pi\n";
  EXPECT_CONTAINS(error_of([&] { (void)load_dh_string(big, "big.dh"); }),
                  "of model 'dh_robot': the chain's size reaches 1.2e+150 m");
  EXPECT_CONTAINS(error_of([&] { (void)load_dh_string(big, "big.dh"); }), "joint 'j2");
}

TEST(OverflowingModels, UrdfAndBuiltInsThatOverflowAreRefusedAtLoad) {
  const std::string xml =
      robot(link("base") + link("a") + link("b") +
            joint("j1", "revolute", "base", "a", "1e300 0 0") + joint("j2", "prismatic", "a", "b"));
  EXPECT_CONTAINS(error_of([&] { (void)load_urdf_string(xml, {}, "far.urdf"); }),
                  "far.urdf: joint 'j1' of model 'r': the chain's size reaches 1e+300 m");
  const std::string stroke =
      robot(link("base") + link("a") +
            "<joint name=\"d\" type=\"prismatic\"><parent link=\"base\"/><child link=\"a\"/>"
            "<axis xyz=\"0 0 1\"/><limit lower=\"0\" upper=\"1e200\" effort=\"1\" "
            "velocity=\"1\"/></joint>");
  EXPECT_CONTAINS(error_of([&] { (void)load_urdf_string(stroke, {}, "stroke.urdf"); }),
                  "stroke 1e+200 m");
  EXPECT_CONTAINS(error_of([] {
                    (void)make_builtin_robot("scara", {{"h", 1e200}});
                  }),
                  "the chain's size reaches 1e+200 m");
  // Every shipped model is far inside the bound.
  for (const auto& robot : builtin_robots()) EXPECT_NO_THROW((void)make_builtin_robot(robot.name));
}

// Long chains load in near-linear time: before the fix, 10k links took 1.5 s and 100k more than
// 400 s (quadratic name lookups); now 100k links (the link limit) load in a few seconds.
TEST(LongModels, AHundredThousandLinkUrdfAndDhTableLoad) {
  const int n = long_chain_length(static_cast<int>(detail::kUrdfMaxLinks) - 1);
  const Model model = load_urdf_string(long_chain(n), {}, "long.urdf");
  EXPECT_EQ(model.dof(), n);
  EXPECT_EQ(model.frames()[static_cast<size_t>(model.tool_frame())].name, "l" + std::to_string(n));
  std::string dh =
      "convention, standard\nangle_unit, rad\njoint, type, a, alpha, d, theta, lower, upper\n";
  for (int i = 0; i < n; ++i) dh += "q" + std::to_string(i) + ", R, 0.001, 0.1, 0, 0, -1, 1\n";
  EXPECT_EQ(load_dh_string(dh).dof(), n);
}

// A chain longer than the numerical solver takes loads, moves and says why it has no IK, instead
// of asking for an N x N matrix (armkin info on a 100k-joint chain died of std::bad_alloc).
TEST(LongModels, AChainBeyondTheNumericalSolverHasFkAndAnIkReason) {
  const int n = SerialChain::kMaxVariables + 1;
  const Model model = load_urdf_string(long_chain(n), {}, "long.urdf");
  Data data(model);
  forward_kinematics(model, data, Eigen::VectorXd::Constant(model.dof(), 0.01));
  EXPECT_TRUE(data.T_root_frame.back().translation().allFinite());
  IkSolver solver(model, model.tool_frame());
  EXPECT_EQ(solver.method(), IkMethod::none);
  const std::string message =
      error_of([&] { (void)solver.solve(IkTarget::position(Eigen::Vector3d(0.1, 0.0, 0.0))); });
  EXPECT_CONTAINS(message, "the numerical solver takes at most 1024");
  EXPECT_CONTAINS(message, std::to_string(n) + " moving joints");
}

TEST(SmallerInput, AByteOrderMarkBeforeHeadersIsAccepted) {
  const std::string bom = "\xEF\xBB\xBF";
  std::istringstream csv(bom + "theta1,theta2,d\n1,2,3\n");
  NumericCsvReader reader(csv, {"theta1", "theta2", "d"});
  NumericRow row;
  ASSERT_TRUE(reader.next(row));
  EXPECT_TRUE(row.error.empty()) << row.error;
  EXPECT_EQ(row.values[2], 3.0);
  const Model dh = load_dh_string(bom +
                                  "convention, standard\nangle_unit, rad\n"
                                  "joint, type, a, alpha, d, theta, lower, upper\n"
                                  "j1, R, 0.1, 0, 0, 0, -1, 1\n");
  EXPECT_EQ(dh.dof(), 1);
}

TEST(SmallerInput, DuplicateDhDirectivesAreRefused) {
  EXPECT_CONTAINS(error_of([] {
                    (void)load_dh_string(
                        "robot, a\nangle_unit, rad\nrobot, b\njoint, type, a, alpha, d, theta\n"
                        "j1, R, 0.1, 0, 0, 0\n",
                        "twice.dh");
                  }),
                  "twice.dh:3: directive 'robot' is given twice (first on line 1)");
}

TEST(SmallerInput, QuaternionsAreNormalisedAtAnyScale) {
  const Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
  ASSERT_TRUE(unit_quaternion(0, 0, 0, 1e-300));
  EXPECT_TRUE(unit_quaternion(0, 0, 0, 1e-300)->toRotationMatrix().isApprox(identity));
  ASSERT_TRUE(unit_quaternion(1e300, 1e300, 1e300, 1e300));
  EXPECT_NEAR(unit_quaternion(1e300, 1e300, 1e300, 1e300)->w(), 0.5, 1e-15);
  EXPECT_NEAR(unit_quaternion(5e-324, 0, 0, 0)->x(), 1.0, 1e-15);
  EXPECT_FALSE(unit_quaternion(0, 0, 0, 0));
  EXPECT_FALSE(unit_quaternion(0, 0, 0, std::nan("")));
  EXPECT_FALSE(unit_quaternion(0, 0, 1e308 * 10, 1));
}

TEST(SmallerInput, MessagesEscapeControlCharactersAndShortenHugeNumbers) {
  EXPECT_EQ(printable("\x1b[2J\x1b]0;pwned\x07"), "\\x1B[2J\\x1B]0;pwned\\x07");
  EXPECT_EQ(printable("caf\xC3\xA9 \xC2\x9B \xFF\n"), "caf\xC3\xA9 \\xC2\\x9B \\xFF\\n");
  EXPECT_EQ(message_number(1e308), "1e+308");
  EXPECT_EQ(message_number(-1.7976931348623157e308), "-1.79769e+308");
  EXPECT_EQ(message_number(1148.341), "1148.341");
  EXPECT_EQ(message_number(-INFINITY), "-inf");
  std::istringstream csv("theta1,theta2,d\n\x1b[2J,2,3\n");
  NumericCsvReader reader(csv, {"theta1", "theta2", "d"});
  NumericRow row;
  ASSERT_TRUE(reader.next(row));
  EXPECT_CONTAINS(row.error, "got '\\x1B[2J'");
  EXPECT_EQ(row.error.find('\x1b'), std::string::npos);
}

}  // namespace
}  // namespace armkin
