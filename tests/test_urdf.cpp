// URDF loading: every file of data/robots loads or is rejected with a pinned message; chain
// selection, joint types, origins, axes, limits and mimics on small inline robots.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <numbers>
#include <set>

#include "armkin/error.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/pose.hpp"
#include "robot_catalog.hpp"

// urdfdom leaks the links of a cyclic URDF it rejects (a shared_ptr cycle through child_links);
// tell LeakSanitizer (ARMKIN_SANITIZE builds) that this leak is urdfdom's, not ours.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:liburdfdom_model.so\n";
}

namespace armkin {
namespace {

using testing::robot_file;
using testing::urdf_chain_cases;

using testing::error_of;

// Files that must be rejected, with what the message must say.
const std::map<std::string, std::vector<std::string>>& rejected_files() {
  static const std::map<std::string, std::vector<std::string>> files = {
      {"loader_joint_types_drake.urdf",
       {"loader_joint_types_drake.urdf", "not a valid URDF", "revolute_joint_no_limits"}},
  };
  return files;
}

TEST(Urdf, EveryFileInDataLoadsItsChainsOrIsRejected) {
  std::set<std::string> with_chain;
  for (const auto& c : urdf_chain_cases()) with_chain.insert(c.file);
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(robot_file(""))) {
    if (entry.path().extension() != ".urdf") continue;
    ++files;
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    const auto rejected = rejected_files().find(name);
    if (rejected != rejected_files().end()) {
      const std::string message = error_of([&] { (void)load_urdf_file(entry.path().string()); });
      for (const auto& part : rejected->second) EXPECT_CONTAINS(message, part);
      continue;
    }
    EXPECT_EQ(with_chain.count(name), 1u) << "no chain listed for " << name;
  }
  EXPECT_EQ(files, 24);
  for (const auto& c : urdf_chain_cases()) {
    SCOPED_TRACE(c.file + ": " + c.base + " -> " + c.tip);
    const Model model = load_urdf_file(robot_file(c.file), {c.base, c.tip});
    EXPECT_EQ(model.dof(), c.dof);
    EXPECT_EQ(model.frames().front().name, c.base);
    EXPECT_EQ(model.frames()[static_cast<size_t>(model.tool_frame())].name, c.tip);
    // Every frame but the root is the child of the joint before it (a chain, not a tree).
    for (size_t j = 0; j < model.joints().size(); ++j) {
      EXPECT_EQ(model.joints()[j].parent_frame, static_cast<int>(j));
    }
  }
}

TEST(Urdf, ChainsKeepUrdfJointOrderNamesAndLimits) {
  const Model yumi = load_urdf_file(robot_file("abb_yumi.urdf"), {"yumi_body", "yumi_link_7_r"});
  EXPECT_EQ(yumi.dof_names(),
            (std::vector<std::string>{"yumi_joint_1_r", "yumi_joint_2_r", "yumi_joint_7_r",
                                      "yumi_joint_3_r", "yumi_joint_4_r", "yumi_joint_5_r",
                                      "yumi_joint_6_r"}));
  const Model pr2 = load_urdf_file(robot_file("pr2.urdf"), {"base_link", "r_gripper_tool_frame"});
  EXPECT_EQ(pr2.dof_names().front(), "torso_lift_joint");
  EXPECT_EQ(pr2.joints()[static_cast<size_t>(pr2.dof_joint(0))].type, JointType::prismatic);
  EXPECT_DOUBLE_EQ(pr2.upper_limits()[0], 0.31);
  // r_forearm_roll_joint is continuous: unlimited.
  const int roll = pr2.joint_index("r_forearm_roll_joint");
  EXPECT_EQ(pr2.joints()[static_cast<size_t>(roll)].type, JointType::continuous);
  EXPECT_TRUE(std::isinf(pr2.joints()[static_cast<size_t>(roll)].upper));
  // Continuous joints that carry lower/upper in the file are unlimited all the same.
  const Model jaco = load_urdf_file(robot_file("jaco2_j2s7s300.urdf"), {"base", "j2s7s300_link_7"});
  EXPECT_TRUE(std::isinf(jaco.upper_limits()[0]));
  const Model fanuc = load_urdf_file(robot_file("fanuc_lrmate200ic.urdf"), {"base_link", "tool0"});
  EXPECT_EQ(fanuc.name(), "fanuc_lrmate200ic");
  EXPECT_EQ(fanuc.frames().size(), 8u);  // base_link, link_1..link_6, tool0
}

TEST(Urdf, DefaultChainIsTheLongestArmOrAnErrorListingCandidates) {
  const std::map<std::string, std::string> default_tips = {
      {"abb_irb2400.urdf", "tool0"},
      {"fanuc_lrmate200ic.urdf", "tool0"},
      {"fanuc_m430ia2f.urdf", "tool0"},
      {"iiwa7.urdf", "ikfast_tcp_link"},
      {"jaco2_j2s7s300.urdf", "j2s7s300_link_7"},
      {"kinova_gen3.urdf", "end_effector_link"},
      {"kuka_kr210.urdf", "tool0"},
      {"puma560.urdf", "link7"},
      {"puma560_dh.urdf", "flange"},
      {"scara_dtu.urdf", "link4"},
      {"stanford_arm_dh.urdf", "flange"},
      {"ur5_dh.urdf", "flange"},
      {"ur5e.urdf", "tool0"},
      {"ur5e_dh.urdf", "flange"},
  };
  for (const auto& [file, tip] : default_tips) {
    SCOPED_TRACE(file);
    const Model model = load_urdf_file(robot_file(file));
    EXPECT_EQ(model.frames()[static_cast<size_t>(model.tool_frame())].name, tip);
    EXPECT_EQ(model.frames().front().name, inspect_urdf_file(robot_file(file)).root_link);
  }
  // Several arms of equal length: the tree branches (more in test_hostile_models.cpp).
  for (const char* file : {"abb_yumi.urdf", "baxter.urdf", "pr2.urdf"}) {
    SCOPED_TRACE(file);
    const std::string message = error_of([&] { (void)load_urdf_file(robot_file(file)); });
    EXPECT_CONTAINS(message, file);
    EXPECT_CONTAINS(message, "the tree branches");
    EXPECT_CONTAINS(message, "choose a tip");
  }
  const std::string yumi = error_of([] { (void)load_urdf_file(robot_file("abb_yumi.urdf")); });
  EXPECT_CONTAINS(yumi, "gripper_r_finger_r");
  EXPECT_CONTAINS(yumi, "gripper_l_finger_l");
  // Gripper fingers end the arm above them; UR's equally deep ee_link and tool0: the tool.
  EXPECT_EQ(load_urdf_file(robot_file("panda.urdf")).dof(), 7);
  const Model ur5 = load_urdf_file(robot_file("ur5.urdf"));
  EXPECT_EQ(ur5.frames()[static_cast<size_t>(ur5.tool_frame())].name, "tool0");
  // A default tip below a chosen base.
  const Model wrist = load_urdf_file(robot_file("puma560.urdf"), {"link4", ""});
  EXPECT_EQ(wrist.frames().front().name, "link4");
  EXPECT_EQ(wrist.frames()[static_cast<size_t>(wrist.tool_frame())].name, "link7");
  EXPECT_EQ(wrist.dof(), 3);
}

// A small arm: rpy origins, a tilted unnormalised axis, a fixed joint, a side branch.
const char* const kSmallArm = R"(<?xml version="1.0"?>
<robot name="small">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="flange"/><link name="side"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.3" rpy="0.1 -0.2 0.3"/>
    <axis xyz="0 0 2"/>
    <limit lower="-1.5" upper="1.5" effort="1" velocity="1"/>
  </joint>
  <joint name="j2" type="prismatic">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0.1 0 0" rpy="0 0.5 0"/>
    <axis xyz="1 1 0"/>
    <limit lower="0" upper="0.4" effort="1" velocity="1"/>
  </joint>
  <joint name="flange_fixed" type="fixed">
    <parent link="l2"/><child link="flange"/>
    <origin xyz="0 0 0.05" rpy="3.141592653589793 0 0"/>
  </joint>
  <joint name="side_fixed" type="fixed">
    <parent link="base"/><child link="side"/>
  </joint>
</robot>)";

Eigen::Isometry3d pose(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation_from_rpy(rpy);
  T.translation() = xyz;
  return T;
}

TEST(Urdf, OriginsAxesAndFixedFramesGiveTheHandComputedPose) {
  const Model model = load_urdf_string(kSmallArm, {"base", "flange"}, "small.urdf");
  ASSERT_EQ(model.dof(), 2);
  EXPECT_EQ(model.name(), "small");
  ASSERT_EQ(model.frames().size(), 4u);
  EXPECT_EQ(model.frames()[2].name, "l2");
  EXPECT_NEAR(model.joints()[1].axis.norm(), 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(model.lower_limits()[0], -1.5);
  EXPECT_DOUBLE_EQ(model.upper_limits()[1], 0.4);
  Data data(model);
  const Eigen::Vector2d q(0.7, 0.25);
  forward_kinematics(model, data, q);
  Eigen::Isometry3d expected = pose({0, 0, 0.3}, {0.1, -0.2, 0.3});
  expected.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  expected = expected * pose({0.1, 0, 0}, {0, 0.5, 0});
  expected.translate(0.25 * Eigen::Vector3d(1, 1, 0).normalized());
  expected = expected * pose({0, 0, 0.05}, {std::numbers::pi, 0, 0});
  const Eigen::Isometry3d& T = data.T_root_frame[static_cast<size_t>(model.tool_frame())];
  EXPECT_LT((T.matrix() - expected.matrix()).norm(), 1e-14);
}

TEST(Urdf, InspectListsRootLeavesAndDepths) {
  const UrdfTree tree = inspect_urdf_string(kSmallArm, "small.urdf");
  EXPECT_EQ(tree.robot_name, "small");
  EXPECT_EQ(tree.root_link, "base");
  EXPECT_EQ(tree.links.size(), 5u);
  std::vector<std::string> leaves = tree.leaf_links();
  std::sort(leaves.begin(), leaves.end());
  EXPECT_EQ(leaves, (std::vector<std::string>{"flange", "side"}));
  ASSERT_NE(tree.find("flange"), nullptr);
  EXPECT_EQ(tree.find("flange")->depth, 3);
  EXPECT_EQ(tree.find("flange")->moving_depth, 2);
  EXPECT_EQ(tree.find("l2")->joint_type, "prismatic");
  EXPECT_EQ(tree.path("l1", "flange"), (std::vector<std::string>{"l1", "l2", "flange"}));
  // Only one leaf carries the moving joints: it is the default tip.
  EXPECT_EQ(tree.resolve({}).tip, "flange");
  const auto files = urdf_leaf_links(robot_file("puma560.urdf"));
  EXPECT_EQ(files, (std::vector<std::string>{"link7"}));
}

TEST(Urdf, ChainFromAMiddleLinkKeepsOnlyThatPath) {
  const Model model = load_urdf_string(kSmallArm, {"l1", "flange"}, "small.urdf");
  EXPECT_EQ(model.dof(), 1);
  EXPECT_EQ(model.dof_names(), (std::vector<std::string>{"j2"}));
  EXPECT_EQ(model.frames().front().name, "l1");
  EXPECT_EQ(model.frames().size(), 3u);
}

TEST(Urdf, UnknownOrMisplacedLinksNameTheLinkAndTheCandidates) {
  const std::string bad_base = error_of([] {
    (void)load_urdf_string(kSmallArm, {"nope", ""}, "small.urdf");
  });
  EXPECT_CONTAINS(bad_base, "small.urdf");
  EXPECT_CONTAINS(bad_base, "unknown base link 'nope'");
  EXPECT_CONTAINS(bad_base, "base, l1, l2, flange, side");
  const std::string bad_tip = error_of([] {
    (void)load_urdf_string(kSmallArm, {"", "tool"}, "small.urdf");
  });
  EXPECT_CONTAINS(bad_tip, "unknown tip link 'tool'");
  EXPECT_CONTAINS(bad_tip, "flange");
  const std::string not_below = error_of([] {
    (void)load_urdf_string(kSmallArm, {"l1", "side"}, "small.urdf");
  });
  EXPECT_CONTAINS(not_below, "tip link 'side' is not below base link 'l1'");
  EXPECT_CONTAINS(not_below, "base -> side");
  const std::string same = error_of([] {
    (void)load_urdf_string(kSmallArm, {"l1", "l1"}, "small.urdf");
  });
  EXPECT_CONTAINS(same, "is the base link");
  const std::string leaf_base = error_of([] {
    (void)load_urdf_string(kSmallArm, {"side", ""}, "small.urdf");
  });
  EXPECT_CONTAINS(leaf_base, "no link below base link 'side'");
}

std::string two_links(const std::string& joint) {
  return "<robot name='x'><link name='a'/><link name='b'/><link name='c'/>"
         "<joint name='j0' type='revolute'><parent link='a'/><child link='b'/>"
         "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint>" +
         joint + "</robot>";
}

TEST(Urdf, PlanarAndFloatingJointsOnTheChainAreErrorsNamingTheJoint) {
  for (const char* type : {"planar", "floating"}) {
    SCOPED_TRACE(type);
    const std::string xml = two_links(std::string("<joint name='odd' type='") + type +
                                      "'><parent link='b'/><child link='c'/>"
                                      "<axis xyz='0 0 1'/></joint>");
    const std::string message = error_of([&] {
      (void)load_urdf_string(xml, {"a", "c"}, "x.urdf");
    });
    EXPECT_CONTAINS(message, "x.urdf: joint 'odd'");
    EXPECT_CONTAINS(message, type);
    // Off the chain it does no harm.
    EXPECT_EQ(load_urdf_string(xml, {"a", "b"}).dof(), 1);
  }
}

TEST(Urdf, UrdfdomFailuresBecomeErrorsNamingTheSourceAndTheReason) {
  const std::map<std::string, std::pair<std::string, std::string>> cases = {
      {"malformed", {"<robot name='x'><link name='a'></robot>", "end tag"}},
      {"no robot", {"<foo/>", "'robot' element"}},
      {"missing link",
       {"<robot name='x'><link name='a'/><joint name='j' type='fixed'><parent link='a'/>"
        "<child link='b'/></joint></robot>",
        "child link [b] of joint [j] not found"}},
      {"cycle",
       {"<robot name='x'><link name='a'/><link name='b'/><joint name='j1' type='fixed'>"
        "<parent link='a'/><child link='b'/></joint><joint name='j2' type='fixed'>"
        "<parent link='b'/><child link='a'/></joint></robot>",
        "No root link"}},
      {"two roots", {"<robot name='x'><link name='a'/><link name='b'/></robot>", "Two root links"}},
      {"revolute without limit",
       {two_links("<joint name='spin' type='revolute'><parent link='b'/><child link='c'/></joint>"),
        "Joint [spin] is of type REVOLUTE but it does not specify limits"}},
      {"prismatic without limit",
       {two_links("<joint name='slide' type='prismatic'><parent link='b'/><child link='c'/>"
                  "</joint>"),
        "Joint [slide] is of type PRISMATIC without limits"}},
      {"unknown type",
       {two_links("<joint name='ball' type='ball'><parent link='b'/><child link='c'/></joint>"),
        "no known type [ball]"}},
      {"bad number",
       {two_links("<joint name='k' type='fixed'><origin xyz='1 abc 0'/><parent link='b'/>"
                  "<child link='c'/></joint>"),
        "[abc]"}},
  };
  for (const auto& [label, xml_and_reason] : cases) {
    SCOPED_TRACE(label);
    ::testing::internal::CaptureStderr();
    ::testing::internal::CaptureStdout();
    const std::string message =
        error_of([&] { (void)load_urdf_string(xml_and_reason.first, {}, "input.urdf"); });
    const std::string printed =
        ::testing::internal::GetCapturedStderr() + ::testing::internal::GetCapturedStdout();
    EXPECT_CONTAINS(message, "input.urdf: not a valid URDF");
    EXPECT_CONTAINS(message, xml_and_reason.second);
    EXPECT_EQ(printed, "") << "urdfdom printed instead of being captured";
  }
}

TEST(Urdf, BadJointValuesAreErrorsNamingTheJoint) {
  const std::string zero_axis = error_of([] {
    (void)load_urdf_string(two_links("<joint name='z' type='continuous'><axis xyz='0 0 0'/>"
                                     "<parent link='b'/><child link='c'/></joint>"),
                           {"a", "c"}, "x.urdf");
  });
  EXPECT_CONTAINS(zero_axis, "x.urdf: joint 'z'");
  EXPECT_CONTAINS(zero_axis, "axis");
  const std::string limits = error_of([] {
    (void)load_urdf_string(two_links("<joint name='r' type='revolute'><parent link='b'/>"
                                     "<child link='c'/><limit lower='1' upper='-1' effort='1' "
                                     "velocity='1'/></joint>"),
                           {"a", "c"}, "x.urdf");
  });
  EXPECT_CONTAINS(limits, "joint 'r'");
  EXPECT_CONTAINS(limits, "lower <= upper");
  std::vector<std::string> notes;
  const Model frozen = load_urdf_string(
      two_links("<joint name='r' type='revolute'><parent link='b'/><child link='c'/>"
                "<limit effort='1' velocity='1'/></joint>"),
      {"a", "c"}, "x.urdf", &notes);
  EXPECT_EQ(frozen.upper_limits()[1], 0.0);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_CONTAINS(notes[0], "joint 'r' has limits [0, 0]");
}

TEST(Urdf, UnreadableFilesNameThePath) {
  const std::string missing = robot_file("no_such_robot.urdf");
  const std::string message = error_of([&] { (void)load_urdf_file(missing); });
  EXPECT_CONTAINS(message, "cannot read URDF file '" + missing + "'");
  EXPECT_CONTAINS(message, "No such file");
  const std::string directory = error_of([] { (void)load_urdf_file(robot_file("")); });
  EXPECT_CONTAINS(directory, "is a directory");
  EXPECT_CONTAINS(error_of([&] { (void)inspect_urdf_file(missing); }), missing);
}

// j2 mimics j1 on the chain; j3 mimics j_off (off the chain); j4 mimics j_link, which mimics
// j1 from off the chain; j5 mimics an undefined joint when `broken`.
std::string mimic_robot(bool broken) {
  std::string xml = "<robot name='m'>";
  for (const char* link : {"a", "b", "c", "d", "e", "f", "off1", "off2"}) {
    xml += std::string("<link name='") + link + "'/>";
  }
  const auto joint = [&](const std::string& name, const std::string& type,
                         const std::string& parent, const std::string& child,
                         const std::string& extra) {
    xml += "<joint name='" + name + "' type='" + type + "'><parent link='" + parent +
           "'/><child link='" + child + "'/><origin xyz='0.1 0 0'/><axis xyz='0 0 1'/>" +
           "<limit lower='-2' upper='2' effort='1' velocity='1'/>" + extra + "</joint>";
  };
  joint("j1", "revolute", "a", "b", "");
  joint("j2", "revolute", "b", "c", "<mimic joint='j1' multiplier='-2' offset='0.5'/>");
  joint("j3", "revolute", "c", "d", "<mimic joint='j_off'/>");
  joint("j4", "prismatic", "d", "e", "<mimic joint='j_link' multiplier='3' offset='0.1'/>");
  joint("j_off", "revolute", "a", "off1", "");
  joint("j_link", "revolute", "a", "off2", "<mimic joint='j1' multiplier='0.5' offset='0.2'/>");
  joint("j5", "continuous", "e", "f", broken ? "<mimic joint='ghost'/>" : "");
  return xml + "</robot>";
}

TEST(Urdf, MimicJointsFollowTheirSourceOrBecomeIndependentWithANote) {
  std::vector<std::string> notes;
  const Model model = load_urdf_string(mimic_robot(false), {"a", "f"}, "m.urdf", &notes);
  // j1, j3 (its source is off the chain), j5; j2 and j4 follow j1.
  EXPECT_EQ(model.dof_names(), (std::vector<std::string>{"j1", "j3", "j5"}));
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_CONTAINS(notes[0], "joint 'j3' mimics 'j_off', which is not on the chain");
  Data data(model);
  const Eigen::Vector3d q(0.3, -0.4, 1.0);
  forward_kinematics(model, data, q);
  EXPECT_DOUBLE_EQ(data.joint_values[1], -2 * 0.3 + 0.5);
  EXPECT_DOUBLE_EQ(data.joint_values[2], -0.4);
  // j4 = 3 * j_link + 0.1 and j_link = 0.5 * j1 + 0.2.
  EXPECT_NEAR(data.joint_values[3], 3 * (0.5 * 0.3 + 0.2) + 0.1, 1e-15);
  const std::string broken = error_of([] {
    (void)load_urdf_string(mimic_robot(true), {"a", "f"}, "m.urdf");
  });
  EXPECT_CONTAINS(broken, "m.urdf: joint 'j5' mimics 'ghost'");
}

TEST(Urdf, MimicsOffTheChainOfARealRobotBecomeIndependent) {
  std::vector<std::string> notes;
  const Model fingers = load_urdf_file(
      robot_file("pr2.urdf"), {"r_gripper_palm_link", "r_gripper_r_finger_tip_link"}, &notes);
  EXPECT_EQ(fingers.dof(), 2);
  EXPECT_EQ(notes.size(), 2u);
  // The Panda's hand chain holds no mimic: no note.
  notes.clear();
  (void)load_urdf_file(robot_file("panda.urdf"), {"panda_link0", "panda_hand_tcp"}, &notes);
  EXPECT_TRUE(notes.empty());
}

}  // namespace
}  // namespace armkin
