// DH tables: the text format and its errors, the Model of both conventions, and the built-in
// arms against the *_dh.urdf files, the check values of dh_tables.md and closed-form FK.
#include <gtest/gtest.h>

#include <numbers>

#include "armkin/error.hpp"
#include "armkin/io/dh.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/pose.hpp"
#include "armkin/robots/dh_arms.hpp"
#include "armkin/robots/planar.hpp"
#include "armkin/robots/registry.hpp"
#include "armkin/robots/scara.hpp"
#include "robot_catalog.hpp"

namespace armkin {
namespace {

using testing::random_configuration;
using testing::robot_file;
constexpr double pi = std::numbers::pi;

using testing::error_of;

Eigen::Isometry3d tool_pose(const Model& model, const Eigen::VectorXd& q) {
  Data data(model);
  forward_kinematics(model, data, q);
  return data.T_root_frame[static_cast<size_t>(model.tool_frame())];
}

const char* const kExample = R"(# a comment line
robot, demo      # trailing comment
convention, standard
angle_unit, deg
length_unit, mm
tool, 0, 0, 100, 0, 0, 90
joint, type, a, alpha, d, theta, lower, upper
base,  R,    0,   90,  300, 0,   -170, 170

slide, P,    0,   0,   50,  -90, 0,    400
roll,  C,    20,  0,   0,   10,  ,
)";

TEST(DhFile, ParsesDirectivesUnitsRowsAndTool) {
  const DhTable t = parse_dh_table(kExample, "demo.dh");
  EXPECT_EQ(t.name, "demo");
  EXPECT_EQ(t.convention, DhConvention::standard);
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.rows[0].joint, "base");
  EXPECT_EQ(t.rows[0].type, JointType::revolute);
  EXPECT_NEAR(t.rows[0].alpha, pi / 2, 1e-15);
  EXPECT_NEAR(t.rows[0].d, 0.3, 1e-15);
  EXPECT_NEAR(t.rows[0].lower, -170 * pi / 180, 1e-15);
  EXPECT_EQ(t.rows[1].type, JointType::prismatic);
  EXPECT_NEAR(t.rows[1].theta, -pi / 2, 1e-15);
  EXPECT_NEAR(t.rows[1].upper, 0.4, 1e-15);
  EXPECT_EQ(t.rows[2].type, JointType::continuous);
  EXPECT_NEAR(t.rows[2].a, 0.02, 1e-15);
  EXPECT_NEAR((t.T_last_tool.translation() - Eigen::Vector3d(0, 0, 0.1)).norm(), 0, 1e-15);
  EXPECT_NEAR(rotation_distance(t.T_last_tool.linear(), rotation_from_rpy({0, 0, pi / 2})), 0,
              1e-15);
  const Model m = make_dh_model(t);
  EXPECT_EQ(m.dof_names(), (std::vector<std::string>{"base", "slide", "roll"}));
  EXPECT_TRUE(std::isinf(m.upper_limits()[2]));
  EXPECT_EQ(m.frames().front().name, "link0");
  EXPECT_EQ(m.frames()[static_cast<size_t>(m.tool_frame())].name, "tool");
  EXPECT_TRUE(m.find_frame("link3").has_value());
  EXPECT_TRUE(m.find_frame("slide_frame").has_value());
}

TEST(DhFile, PiExpressionsInRadianTables) {
  const DhTable t = parse_dh_table(
      "convention,modified\nangle_unit,rad\ntype,a,alpha,d,theta,lower,upper\n"
      "R,0,-pi/2,0,3*pi/4,-2*pi,+pi\n");
  EXPECT_DOUBLE_EQ(t.rows[0].alpha, -pi / 2);
  EXPECT_DOUBLE_EQ(t.rows[0].theta, 3 * pi / 4);
  EXPECT_DOUBLE_EQ(t.rows[0].lower, -2 * pi);
  EXPECT_DOUBLE_EQ(t.rows[0].upper, pi);
  EXPECT_EQ(t.convention, DhConvention::modified);
  EXPECT_EQ(make_dh_model(t).dof_names(), (std::vector<std::string>{"joint1"}));
}

TEST(DhFile, ErrorsNameTheSourceLineAndField) {
  const std::string head =
      "convention,standard\nangle_unit,deg\ntype,a,alpha,d,theta,lower,upper\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {head + "R,0,abc,0,0,-1,1\n", "t.dh:4: column 'alpha': expected a finite number, got 'abc'"},
      {head + "R,0,0,0,0,-1\n", "t.dh:4: expected 7 fields as in the header on line 3, got 6"},
      {head + "X,0,0,0,0,-1,1\n", "t.dh:4: column 'type': expected revolute (R)"},
      {head + "R,0,0,0,0,1,-1\n", "t.dh:4: limits: expected lower <= upper"},
      {head + "R,0,pi/2,0,0,-1,1\n", "t.dh:4: column 'alpha': 'pi/2': pi expressions are for"},
      {head + "R,0,0,0,0,,1\n", "t.dh:4: column 'lower': expected a number, got an empty field"},
      {head + "R,0,0,0,0,-1,inf\n", "t.dh:4: column 'upper': expected a finite number"},
      {head + "tool,0,0,0,0,0,0\n", "t.dh:4: directive 'tool' after the header on line 3"},
      {"angle_unit,deg\ntype,a,alpha,d,theta,lower,upper\nR,0,0,0,0,-1,1\n",
       "t.dh:3: missing directive 'convention'"},
      {"convention,standard\ntype,a,alpha,d,theta,lower,upper\nR,0,0,0,0,-1,1\n",
       "t.dh:3: angle_unit (rad or deg) must be given before the table"},
      {"convention,sideways\n", "t.dh:1: convention: expected standard or modified"},
      {"convention,standard\nangle_unit,grad\n", "t.dh:2: angle_unit: expected rad or deg"},
      {"convention,standard\nlength_unit,in\n", "t.dh:2: length_unit: expected m or mm"},
      {"convention,standard\ntool,1,2\n", "t.dh:2: directive 'tool': expected 6 values, got 2"},
      {"convention,standard\nangle_unit,deg\ntype,a,alpha,d,theta,lower,upper,mass\n",
       "t.dh:3: 'mass' is neither a directive"},
      {"convention,standard\nangle_unit,deg\ntype,a,alpha,d,lower,upper\n",
       "t.dh:3: header: missing column 'theta'"},
      {"convention,standard\nangle_unit,deg\ntype,a,a,alpha,d,theta\n",
       "t.dh:3: column 'a' appears twice"},
      {"convention,standard\nangle_unit,deg\ntype,a,alpha,d,theta\nR,0,0,0,0\n",
       "t.dh:4: revolute row: expected columns 'lower' and 'upper'"},
      {"convention,standard\nangle_unit,deg\njoint,type,a,alpha,d,theta,lower,upper\n"
       "j,R,0,0,0,0,-1,1\nj,R,0,0,0,0,-1,1\n",
       "t.dh:5: column 'joint': 'j' is used by an earlier row"},
      // Names that only collide once make_dh_model names the joints (a fuzz find): an empty cell
      // is joint<row>, a standard row adds <name>_a_alpha, the tool joint is tool_joint.
      {"convention,standard\nangle_unit,deg\njoint,type,a,alpha,d,theta,lower,upper\n"
       "joint2,R,0,0,0,0,-1,1\n,R,0,0,0,0,-1,1\n",
       "t.dh:5: column 'joint': the default name 'joint2' of this row (its joint cell is empty) is "
       "used by an earlier row"},
      {"convention,modified\nangle_unit,deg\njoint,type,a,alpha,d,theta,lower,upper\n"
       ",R,0,0,0,0,-1,1\njoint1,R,0,0,0,0,-1,1\n",
       "t.dh:5: column 'joint': 'joint1' is the default name of row 1, whose joint cell is empty"},
      {"convention,standard\nangle_unit,deg\njoint,type,a,alpha,d,theta,lower,upper\n"
       "s,R,0,0,0,0,-1,1\ns_a_alpha,R,0,0,0,0,-1,1\n",
       "t.dh:5: column 'joint': 's_a_alpha' is the fixed joint that the standard convention adds "
       "after row 1 ('s')"},
      {"convention,modified\nangle_unit,deg\njoint,type,a,alpha,d,theta,lower,upper\n"
       "tool_joint,R,0,0,0,0,-1,1\n",
       "t.dh:4: column 'joint': 'tool_joint' is reserved for the tool's fixed joint"},
      // A control character in a cell (a fuzz find: a NUL in a joint name cut the model's
      // message short); the column counts from 1 and the byte is written as \xNN.
      {"convention,modified\nangle_unit,deg\njoint,type,a,alpha,d,theta,lower,upper\n" +
           std::string("j\0x,R,0,0,0,0,-1,1\n", 19),
       "t.dh:4: control character \\x00 in column 2: expected text"},
      {head + "R,0,0,\x1b[2J0,0,-1,1\n", "t.dh:4: control character \\x1B in column 7"},
      {"convention,standard\nangle_unit,deg\n", "missing the header line"},
      {head, "t.dh:3: the table has no rows"},
  };
  for (const auto& [text, expected] : cases) {
    SCOPED_TRACE(text);
    EXPECT_CONTAINS(error_of([&] { (void)parse_dh_table(text, "t.dh"); }), expected);
  }
  const std::string missing = robot_file("no_such.dh");
  EXPECT_CONTAINS(error_of([&] { (void)load_dh_file(missing); }),
                  "cannot read DH file '" + missing + "'");
  DhTable fixed_row = planar_dh_table("p", {1.0});
  fixed_row.rows[0].type = JointType::fixed;
  EXPECT_CONTAINS(error_of([&] { (void)make_dh_model(fixed_row); }), "row 1 (joint 'joint1')");
  // A table built in code may hold any bytes in its names: the model's messages print them
  // escaped and whole (a NUL would end what() early).
  DhTable far = planar_dh_table("p", {1e200});
  far.rows[0].joint = std::string("j\0\x1b", 3);
  const std::string far_error = error_of([&] { (void)make_dh_model(far); });
  EXPECT_CONTAINS(far_error, "joint 'j\\x00\\x1B");
  EXPECT_CONTAINS(far_error, "of model 'p': the chain's size reaches");
}

TEST(DhModel, FramesAreTheProductsOfTheLinkTransformsInBothConventions) {
  std::mt19937_64 rng(testing::test_seed());
  for (DhConvention convention : {DhConvention::standard, DhConvention::modified}) {
    DhTable t = stanford_arm_dh_table();
    t.convention = convention;
    t.rows[3].theta = 0.3;  // an offset on a revolute row
    t.rows[2].d = 0.05;     // an offset on the prismatic row
    t.T_last_tool.translation() = Eigen::Vector3d(0.01, 0.02, 0.1);
    const Model m = make_dh_model(t);
    Data data(m);
    for (int n = 0; n < testing::test_count(200); ++n) {
      const Eigen::VectorXd q = random_configuration(m, rng);
      forward_kinematics(m, data, q);
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      for (size_t i = 0; i < t.rows.size(); ++i) {
        T = T * dh_link_transform(convention, t.rows[i], q[static_cast<Eigen::Index>(i)]);
        const int link = m.frame_index("link" + std::to_string(i + 1));
        ASSERT_LT((data.T_root_frame[static_cast<size_t>(link)].matrix() - T.matrix()).norm(),
                  1e-14);
      }
      const Eigen::Isometry3d T_tool = T * t.T_last_tool;
      ASSERT_LT((tool_pose(m, q).matrix() - T_tool.matrix()).norm(), 1e-14);
    }
  }
}

// The *_dh.urdf files put joint i's motion M_i (Rz(q_i) or Tz(q_i)) in link_i and the row's
// constants in the origin of joint i + 1, so link_i = DH frame {i-1} * M_i(q_i); their flange is
// DH frame {N}, the DH model's tool.
void expect_matches_dh_urdf(const DhTable& table, const std::string& urdf_file, double tolerance) {
  SCOPED_TRACE(urdf_file);
  const Model dh = make_dh_model(table);
  const Model urdf = load_urdf_file(robot_file(urdf_file), {"base_link", "flange"});
  ASSERT_EQ(dh.dof(), urdf.dof());
  for (int i = 0; i < dh.dof(); ++i) {
    EXPECT_NEAR(dh.lower_limits()[i], urdf.lower_limits()[i], 1e-12);
    EXPECT_NEAR(dh.upper_limits()[i], urdf.upper_limits()[i], 1e-12);
    EXPECT_EQ(dh.joints()[static_cast<size_t>(dh.dof_joint(i))].type,
              urdf.joints()[static_cast<size_t>(urdf.dof_joint(i))].type);
  }
  Data dh_data(dh);
  Data urdf_data(urdf);
  std::mt19937_64 rng(testing::test_seed());
  double worst = 0.0;
  for (int n = 0; n < testing::test_count(200); ++n) {
    const Eigen::VectorXd q = random_configuration(dh, rng);
    forward_kinematics(dh, dh_data, q);
    forward_kinematics(urdf, urdf_data, q);
    for (int i = 1; i <= dh.dof(); ++i) {
      Eigen::Isometry3d expected =
          dh_data.T_root_frame[static_cast<size_t>(dh.frame_index("link" + std::to_string(i - 1)))];
      if (table.rows[static_cast<size_t>(i - 1)].type == JointType::prismatic) {
        expected.translate(Eigen::Vector3d(0, 0, q[i - 1]));
      } else {
        expected.rotate(Eigen::AngleAxisd(q[i - 1], Eigen::Vector3d::UnitZ()));
      }
      const auto& link =
          urdf_data
              .T_root_frame[static_cast<size_t>(urdf.frame_index("link_" + std::to_string(i)))];
      worst = std::max(worst, (link.matrix() - expected.matrix()).norm());
    }
    const auto& tool = dh_data.T_root_frame[static_cast<size_t>(dh.tool_frame())];
    const auto& flange = urdf_data.T_root_frame[static_cast<size_t>(urdf.tool_frame())];
    worst = std::max(worst, (tool.matrix() - flange.matrix()).norm());
  }
  EXPECT_LT(worst, tolerance);
  std::cout << "[dh vs urdf] " << table.name << " vs " << urdf_file
            << ": max |T - T_urdf| = " << worst << "\n";
}

TEST(DhBuiltins, MatchTheirDhUrdfFilesWithin1e12) {
  expect_matches_dh_urdf(puma560_dh_table(), "puma560_dh.urdf", 1e-12);
  expect_matches_dh_urdf(stanford_arm_dh_table(), "stanford_arm_dh.urdf", 1e-12);
  expect_matches_dh_urdf(ur5_dh_table(), "ur5_dh.urdf", 1e-12);
  expect_matches_dh_urdf(ur5e_dh_table(), "ur5e_dh.urdf", 1e-12);
}

TEST(DhBuiltins, UrDhIsTheRosUrdfTurnedByPiAboutZ) {
  // ur5.urdf base_link -> tool0 == Rz(pi) * DH (dh_tables.md: 5e-12 in position; the rotation
  // entries of its rounded rpy differ by up to ~2e-11); ur5e.urdf rounds
  // pi/2 to 1.570796327, hence its looser bound.
  const std::vector<std::tuple<DhTable, std::string, double>> cases = {
      {ur5_dh_table(), "ur5.urdf", 5e-11}, {ur5e_dh_table(), "ur5e.urdf", 1e-9}};
  for (const auto& [table, file, tolerance] : cases) {
    SCOPED_TRACE(file);
    const Model dh = make_dh_model(table);
    const Model ros = load_urdf_file(robot_file(file), {"base_link", "tool0"});
    Eigen::Isometry3d Rz_pi = Eigen::Isometry3d::Identity();
    Rz_pi.linear() = Eigen::AngleAxisd(pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    std::mt19937_64 rng(testing::test_seed());
    for (int n = 0; n < testing::test_count(200); ++n) {
      const Eigen::VectorXd q = random_configuration(dh, rng);
      const Eigen::Isometry3d expected = Rz_pi * tool_pose(dh, q);
      ASSERT_LT((tool_pose(ros, q).matrix() - expected.matrix()).norm(), tolerance);
    }
  }
}

TEST(DhBuiltins, CheckValuesOfDhTablesMd) {
  const Model puma = make_builtin_robot("puma560");
  EXPECT_LT((tool_pose(puma, Eigen::VectorXd::Zero(6)).translation() -
             Eigen::Vector3d(0.4521, -0.15005, 0.4318))
                .norm(),
            1e-12);
  const Model stanford = make_builtin_robot("stanford_arm");
  EXPECT_LT((tool_pose(stanford, Eigen::VectorXd::Zero(6)).translation() -
             Eigen::Vector3d(0, 0.154, 0.675))
                .norm(),
            1e-12);
  EXPECT_EQ(stanford.joints()[static_cast<size_t>(stanford.dof_joint(2))].type,
            JointType::prismatic);
  EXPECT_DOUBLE_EQ(stanford.lower_limits()[2], 0.3048);
}

TEST(DhBuiltins, PlanarAndScaraMatchClosedFormFk) {
  std::mt19937_64 rng(testing::test_seed());
  const Model planar3 = make_builtin_robot("planar3r", {{"L3", 0.25}});
  const Model planar2 = make_builtin_robot("planar2r");
  const Model scara = make_builtin_robot("scara");
  const ScaraParameters s;
  for (int n = 0; n < testing::test_count(200); ++n) {
    const Eigen::VectorXd q3 = random_configuration(planar3, rng);
    const double c1 = q3[0], c12 = q3[0] + q3[1], c123 = c12 + q3[2];
    const Eigen::Vector3d p3(0.5 * std::cos(c1) + 0.4 * std::cos(c12) + 0.25 * std::cos(c123),
                             0.5 * std::sin(c1) + 0.4 * std::sin(c12) + 0.25 * std::sin(c123), 0);
    const Eigen::Isometry3d T3 = tool_pose(planar3, q3);
    ASSERT_LT((T3.translation() - p3).norm(), 1e-14);
    ASSERT_LT(
        rotation_distance(T3.linear(),
                          Eigen::AngleAxisd(c123, Eigen::Vector3d::UnitZ()).toRotationMatrix()),
        1e-14);
    const Eigen::VectorXd q2 = random_configuration(planar2, rng);
    const Eigen::Vector3d p2(0.5 * std::cos(q2[0]) + 0.4 * std::cos(q2[0] + q2[1]),
                             0.5 * std::sin(q2[0]) + 0.4 * std::sin(q2[0] + q2[1]), 0);
    ASSERT_LT((tool_pose(planar2, q2).translation() - p2).norm(), 1e-14);

    const Eigen::VectorXd q = random_configuration(scara, rng);
    const Eigen::Vector3d p(s.a1 * std::cos(q[0]) + s.a2 * std::cos(q[0] + q[1]),
                            s.a1 * std::sin(q[0]) + s.a2 * std::sin(q[0] + q[1]), s.h - q[2]);
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(q[0] + q[1] - q[3], Eigen::Vector3d::UnitZ()).toRotationMatrix() *
        Eigen::AngleAxisd(pi, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const Eigen::Isometry3d T = tool_pose(scara, q);
    ASSERT_LT((T.translation() - p).norm(), 1e-14);
    ASSERT_LT(rotation_distance(T.linear(), R), 1e-14);
  }
}

TEST(DhFile, DataFilesEqualTheBuiltIns) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"puma560.dh", "puma560"},
      {"stanford_arm.dh", "stanford_arm"},
      {"ur5.dh", "ur5"},
      {"planar3r_modified.dh", "planar3r"}};
  std::mt19937_64 rng(testing::test_seed());
  for (const auto& [file, robot] : cases) {
    SCOPED_TRACE(file);
    const Model from_file = load_dh_file(robot_file(file));
    const Model builtin = make_builtin_robot(robot);
    ASSERT_EQ(from_file.dof(), builtin.dof());
    EXPECT_LT((from_file.lower_limits() - builtin.lower_limits()).norm(), 1e-14);
    EXPECT_LT((from_file.upper_limits() - builtin.upper_limits()).norm(), 1e-14);
    for (int n = 0; n < testing::test_count(200); ++n) {
      const Eigen::VectorXd q = random_configuration(builtin, rng);
      ASSERT_LT((tool_pose(from_file, q).matrix() - tool_pose(builtin, q).matrix()).norm(), 1e-13);
    }
  }
}

TEST(Registry, ListsTheDhArmsWithTheirParameters) {
  for (const char* name :
       {"rrp", "puma560", "stanford_arm", "ur5", "ur5e", "scara", "planar2r", "planar3r"}) {
    SCOPED_TRACE(name);
    const auto& robots = builtin_robots();
    const auto it = std::find_if(robots.begin(), robots.end(),
                                 [&](const BuiltinRobot& r) { return r.name == name; });
    ASSERT_NE(it, robots.end());
    EXPECT_FALSE(it->description.empty());
    const Model m = it->build({});
    EXPECT_GT(m.dof(), 0);
    EXPECT_EQ(m.parameters().size(), it->defaults.size());
  }
  EXPECT_EQ(make_builtin_robot("scara").dof(), 4);
  EXPECT_EQ(make_builtin_robot("planar2r", {{"L2", 0.9}}).parameters()[1].value, 0.9);
  EXPECT_CONTAINS(error_of([] {
                    (void)make_builtin_robot("puma560", {{"L1", 1.0}});
                  }),
                  "robot 'puma560' has no parameters, got 'L1'");
  EXPECT_CONTAINS(error_of([] {
                    (void)make_builtin_robot("planar2r", {{"L3", 1.0}});
                  }),
                  "unknown planar2r parameter 'L3'");
  EXPECT_CONTAINS(error_of([] {
                    (void)make_builtin_robot("planar2r", {{"L1", -1.0}});
                  }),
                  "link length L1 = -1 m");
  EXPECT_CONTAINS(error_of([] {
                    (void)make_builtin_robot("scara", {{"d_min", 1.0}});
                  }),
                  "d_min <= d_max");
  EXPECT_CONTAINS(error_of([] {
                    (void)make_builtin_robot("scara", {{"reach", 1.0}});
                  }),
                  "unknown scara parameter 'reach'");
}

}  // namespace
}  // namespace armkin
