#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "armkin/error.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/model.hpp"

namespace armkin {
namespace {

Eigen::Isometry3d translation(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

// A two-branch tree with a fixed joint, a continuous joint and a mimic joint.
Model tiny_tree() {
  ModelBuilder b("tiny", "root");
  b.add_joint("j1", JointType::revolute, "root", "a", translation(0, 0, 1), Eigen::Vector3d::UnitZ(),
              -1.0, 1.0)
      .add_joint("fix", JointType::fixed, "a", "b", translation(1, 0, 0))
      .add_joint("j2", JointType::continuous, "b", "c", translation(0, 0, 0),
                 Eigen::Vector3d(0, 0, 2))
      .add_joint("slide", JointType::prismatic, "a", "d", translation(0, 0, 0),
                 Eigen::Vector3d::UnitX(), 0.0, 0.5)
      .set_mimic("slide", "j2", 0.5, 0.1);
  return std::move(b).build();
}

TEST(Model, AssignsDofsAndLimits) {
  const Model m = tiny_tree();
  EXPECT_EQ(m.dof(), 2);
  EXPECT_EQ(m.dof_names(), (std::vector<std::string>{"j1", "j2"}));
  EXPECT_EQ(m.frames().size(), 5u);
  EXPECT_EQ(m.frame_index("d"), 4);
  EXPECT_DOUBLE_EQ(m.joints()[2].axis.norm(), 1.0);
  EXPECT_TRUE(std::isinf(m.upper_limits()[1]));
  EXPECT_EQ(m.joints()[3].q_index, -1);
}

TEST(Model, ForwardKinematicsOfTreeAndMimic) {
  const Model m = tiny_tree();
  Data data(m);
  forward_kinematics(m, data, Eigen::Vector2d(M_PI / 2, 0.4));
  const Eigen::Vector3d b = data.T_root_frame[static_cast<size_t>(m.frame_index("b"))].translation();
  EXPECT_NEAR((b - Eigen::Vector3d(0, 1, 1)).norm(), 0.0, 1e-15);
  // slide = 0.5 * 0.4 + 0.1 = 0.3 m along the x axis of frame a (rotated to +y).
  const Eigen::Vector3d d = data.T_root_frame[static_cast<size_t>(m.frame_index("d"))].translation();
  EXPECT_NEAR((d - Eigen::Vector3d(0, 0.3, 1)).norm(), 0.0, 1e-15);
  const Eigen::Isometry3d T_b_d = relative_pose(data, m.frame_index("b"), m.frame_index("d"));
  EXPECT_NEAR((T_b_d.translation() - Eigen::Vector3d(-0.7, 0, 0)).norm(), 0.0, 1e-15);
}

TEST(Model, RejectsBadInput) {
  const Model m = tiny_tree();
  Data data(m);
  EXPECT_THROW(forward_kinematics(m, data, Eigen::Vector3d::Zero()), Error);
  EXPECT_THROW(forward_kinematics(m, data, Eigen::Vector2d(std::nan(""), 0)), Error);
  EXPECT_THROW(m.frame_index("nope"), Error);
  ModelBuilder b("bad", "root");
  EXPECT_THROW(b.add_joint("j", JointType::revolute, "missing", "x", Eigen::Isometry3d::Identity()),
               Error);
  EXPECT_THROW(b.add_joint("j", JointType::revolute, "root", "x", Eigen::Isometry3d::Identity(),
                           Eigen::Vector3d::Zero()),
               Error);
  EXPECT_THROW(b.add_joint("j", JointType::revolute, "root", "x", Eigen::Isometry3d::Identity(),
                           Eigen::Vector3d::UnitZ(), 1.0, -1.0),
               Error);
  b.add_joint("j", JointType::revolute, "root", "x", Eigen::Isometry3d::Identity());
  EXPECT_THROW(b.add_joint("j", JointType::revolute, "root", "y", Eigen::Isometry3d::Identity()),
               Error);
  EXPECT_THROW(b.add_joint("k", JointType::revolute, "root", "x", Eigen::Isometry3d::Identity()),
               Error);
}

TEST(Model, ErrorNamesWhatCame) {
  const Model m = tiny_tree();
  try {
    (void)m.frame_index("elbow");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'elbow'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("root, a, b, c, d"), std::string::npos);
  }
}

TEST(Model, LimitViolations) {
  const Model m = tiny_tree();
  const auto v = limit_violations(m, Eigen::Vector2d(1.5, 100.0));
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].dof, 0);
  EXPECT_TRUE(within_limits(m, Eigen::Vector2d(1.0, -100.0)));
}

}  // namespace
}  // namespace armkin
