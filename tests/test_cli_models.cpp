// The CLI on URDF and DH models: the model options, pose targets, the numerical solver, the
// robots and jacobian subcommands.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <numbers>

#include "armkin/io/urdf.hpp"
#include "armkin/jacobian.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/pose.hpp"
#include "cli_fixture.hpp"

namespace armkin {
namespace {

using namespace testing_cli;
using nlohmann::json;
using CliModels = CliTest;

constexpr double kDeg = std::numbers::pi / 180.0;
const std::string kUr5 = std::string(ARMKIN_SOURCE_DIR) + "/data/robots/ur5.urdf";
const std::string kUr5Options = "--urdf " + quoted(kUr5) + " --tip tool0";

Eigen::Isometry3d ur5_tool_pose(const Eigen::VectorXd& q_rad) {
  const Model model = load_urdf_file(kUr5, {"", "tool0"});
  Data data(model);
  forward_kinematics(model, data, q_rad);
  return data.T_root_frame.back();
}

Eigen::VectorXd json_q(const json& solution, double scale) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(solution["q"].size()));
  for (size_t i = 0; i < solution["q"].size(); ++i)
    q[static_cast<Eigen::Index>(i)] = solution["q"][i].get<double>() * scale;
  return q;
}

TEST_F(CliModels, FkOfAUrdfMatchesTheLibrary) {
  const Outcome r = armkin("fk --json " + kUr5Options + " 10 -40 60 -30 90 20");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  Eigen::VectorXd q(6);
  q << 10, -40, 60, -30, 90, 20;
  const Eigen::Isometry3d T = ur5_tool_pose(q * kDeg);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(j["position"][i].get<double>(), T.translation()[i] * 1e3, 1e-9);
  EXPECT_EQ(j["frame"], "tool0");
}

TEST_F(CliModels, PoseIkWithQuaternionAndRpyReachesThePose) {
  Eigen::VectorXd q(6);
  q << 20, -50, 70, -40, 80, 30;
  const Eigen::Isometry3d T = ur5_tool_pose(q * kDeg);
  const Eigen::Quaterniond quat = quaternion_from_rotation(T.linear());
  const Eigen::Vector3d rpy = rpy_from_rotation(T.linear()) / kDeg;
  const std::string position = num(T.translation().x() * 1e3) + " " +
                               num(T.translation().y() * 1e3) + " " +
                               num(T.translation().z() * 1e3);
  const std::string targets[] = {
      position + " " + num(quat.x()) + " " + num(quat.y()) + " " + num(quat.z()) + " " +
          num(quat.w()),
      position + " --rpy " + num(rpy.x()) + " " + num(rpy.y()) + " " + num(rpy.z())};
  for (const std::string& target : targets) {
    const Outcome r = armkin("ik --json " + kUr5Options + " " + target);
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    const json j = json::parse(r.out);
    EXPECT_EQ(j["status"], "solved");
    EXPECT_EQ(j["solver"], "analytic (three parallel axes)");  // UR5: a closed form
    const Eigen::Isometry3d reached = ur5_tool_pose(json_q(j["solutions"][0], kDeg));
    EXPECT_LT((reached.translation() - T.translation()).norm(), 1e-8);
    EXPECT_LT(rotation_distance(reached.linear(), T.linear()), 1e-8);
  }
}

TEST_F(CliModels, FkCsvPipesIntoPoseIkCsv) {
  const std::string joints = "10,-40,60,-30,90,20\n-30,-100,45,10,-60,5\n";
  const Outcome r = shell(
      cli() + " fk " + kUr5Options + " --csv - | " + cli() + " ik " + kUr5Options + " --csv -",
      joints);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = lines_of(r.out);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].rfind("status,shoulder_pan_joint", 0), 0u);
  const auto inputs = lines_of(joints);
  for (size_t k = 1; k < rows.size(); ++k) {
    const auto cells = split(rows[k], ',');
    ASSERT_EQ(cells.size(), 7u);
    EXPECT_EQ(cells[0], "solved");
    const auto given = split(inputs[k - 1], ',');
    Eigen::VectorXd q_in(6), q_out(6);
    for (int i = 0; i < 6; ++i) {
      q_in[i] = std::stod(given[static_cast<size_t>(i)]) * kDeg;
      q_out[i] = std::stod(cells[static_cast<size_t>(i) + 1]) * kDeg;
    }
    const Eigen::Isometry3d a = ur5_tool_pose(q_in), b = ur5_tool_pose(q_out);
    EXPECT_LT((a.translation() - b.translation()).norm(), 1e-8);
    EXPECT_LT(rotation_distance(a.linear(), b.linear()), 1e-8);
  }
}

TEST_F(CliModels, RrpPoseRowsKeepTheClosedFormAndTheMatchingBranch) {
  const Outcome r =
      shell(cli() + " fk --csv - | " + cli() + " ik --csv -", "130,10,20\n30,50,80\n");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = lines_of(r.out);
  ASSERT_EQ(rows.size(), 3u);
  const auto cells = split(rows[1], ',');
  EXPECT_EQ(cells[0], "solved");
  EXPECT_NEAR(std::stod(cells[1]), 130.0, 1e-9);
  EXPECT_NEAR(std::stod(cells[2]), 10.0, 1e-9);
  EXPECT_NEAR(std::stod(cells[3]), 20.0, 1e-9);
  // A pose the 3-DoF arm cannot take at that position: unreachable, and said so.
  const Outcome off = armkin("ik 68.4 12.0 703.9 0 0 0 1");
  EXPECT_EQ(off.code, 1);
  EXPECT_NE(off.out.find("not the orientation"), std::string::npos) << off.out;
}

TEST_F(CliModels, PositionOnlyIkOnADhFile) {
  const std::string dh = std::string(ARMKIN_SOURCE_DIR) + "/data/robots/puma560.dh";
  const Outcome r = armkin("ik --json --dh " + quoted(dh) + " 400 -150 430");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["status"], "solved");
  EXPECT_LT(j["solutions"][0]["position_error"].get<double>(), 1e-5);
}

TEST_F(CliModels, ModelOptionMistakesAreUsageErrors) {
  Outcome r = armkin("fk " + kUr5Options + " --param L1=3 0 0 0 0 0 0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--param"), std::string::npos);
  r = armkin("fk --base world 0 0 0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--base"), std::string::npos);
  r = armkin("fk --urdf " + quoted(kUr5) + " --tip nowhere 0 0 0 0 0 0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("nowhere"), std::string::npos);
  r = armkin("fk --urdf " + quoted(kUr5) + " 0 0 0 0 0 0");  // ee_link and tool0 tie: the tool
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("tool0"), std::string::npos) << r.out;
  r = armkin("fk --urdf " + quoted(std::string(ARMKIN_SOURCE_DIR) + "/data/robots/pr2.urdf") +
             " 0");
  EXPECT_EQ(r.code, 2);  // two arms
  EXPECT_NE(r.err.find("choose a tip"), std::string::npos) << r.err;
  r = armkin("fk --urdf " + quoted(path("missing.urdf")) + " 0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing.urdf"), std::string::npos);
  r = armkin("ik " + kUr5Options + " 400 100 300 0 0 0 0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("quaternion"), std::string::npos);
}

TEST_F(CliModels, DetectsAnRrpArmInAUrdfWhateverItsNames) {
  const std::string urdf = write("arm.urdf", R"(<robot name="boomer">
  <link name="ground"/><link name="yaw_link"/><link name="pitch_link"/><link name="nozzle"/>
  <joint name="spin" type="revolute"><parent link="ground"/><child link="yaw_link"/>
    <axis xyz="0 0 1"/><limit lower="-3.14159" upper="3.14159" effort="1" velocity="1"/></joint>
  <joint name="tilt" type="revolute"><parent link="yaw_link"/><child link="pitch_link"/>
    <origin xyz="0 0 0.5"/><axis xyz="1 0 0"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <joint name="reach" type="prismatic"><parent link="pitch_link"/><child link="nozzle"/>
    <origin xyz="0 0.2 0"/><axis xyz="0 1 0"/><limit lower="0" upper="0.4" effort="1" velocity="1"/></joint>
</robot>)");
  const Outcome r = armkin("ik --json --urdf " + quoted(urdf) + " 100 300 600");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["solver"], "closed form (spherical RRP arm)");
  EXPECT_TRUE(j["solutions"][0]["joints"].contains("spin"));
  EXPECT_NEAR(j["solutions"][0]["q"][0].get<double>(), -18.434948822922014,
              1e-9);  // atan2(-100, 300)
}

TEST_F(CliModels, JacobianMatchesTheLibrary) {
  const Outcome r = armkin("jacobian --json --length m --angle rad " + kUr5Options +
                           " 0.1 -0.7 1.2 -0.4 1.3 0.2");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  const Model model = load_urdf_file(kUr5, {"", "tool0"});
  Data data(model);
  Eigen::VectorXd q(6);
  q << 0.1, -0.7, 1.2, -0.4, 1.3, 0.2;
  forward_kinematics(model, data, q);
  const Jacobian J = frame_jacobian(model, data, model.tool_frame());
  for (int r6 = 0; r6 < 6; ++r6) {
    for (int c = 0; c < 6; ++c) EXPECT_NEAR(j["jacobian"][r6][c].get<double>(), J(r6, c), 1e-12);
  }
  EXPECT_FALSE(j["singular"].get<bool>());
  // With the wrist straight (q5 = 0) the UR5 is singular, and says so.
  const Outcome s = armkin("jacobian --robot ur5 0 -90 90 0 0 0");
  EXPECT_EQ(s.code, 0);
  EXPECT_NE(s.out.find("singular: yes"), std::string::npos) << s.out;
}

TEST_F(CliModels, RobotsListsTheBuiltIns) {
  const Outcome r = armkin("robots --json");
  ASSERT_EQ(r.code, 0);
  const json j = json::parse(r.out);
  ASSERT_GE(j["robots"].size(), 5u);
  EXPECT_EQ(j["robots"][0]["name"], "rrp");
  EXPECT_EQ(j["robots"][0]["parameters"][0]["default"], 310.0);
  const Outcome text = armkin("robots");
  EXPECT_NE(text.out.find("puma560"), std::string::npos);
}

}  // namespace
}  // namespace armkin
