#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <string>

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
  b.add_joint("j1", JointType::revolute, "root", "a", translation(0, 0, 1),
              Eigen::Vector3d::UnitZ(), -1.0, 1.0)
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

TEST(Model, AnAxisThatRoundsToACoordinateAxisIsThatAxis) {
  // (5e-12, 0, 1) normalises to a z component of exactly 1: the joint's axis is then exactly z,
  // the one FK's fast rotation turns about (the rest once made the two differ by ~5e-12).
  ModelBuilder b("near_z", "root");
  b.add_joint("j", JointType::revolute, "root", "a", translation(0, 0, 0),
              Eigen::Vector3d(5e-12, 0, 1), -3.0, 3.0)
      .add_joint("k", JointType::revolute, "a", "b", translation(0.5, 0, 0),
                 Eigen::Vector3d(0, 0.6, 0.8), -3.0, 3.0);
  const Model m = std::move(b).build();
  EXPECT_EQ(m.joints()[0].axis, Eigen::Vector3d::UnitZ());
  EXPECT_NEAR(m.joints()[1].axis.y(), 0.6, 1e-16);  // a general axis is only normalised
  Data data(m);
  forward_kinematics(m, data, Eigen::Vector2d(1.1, 0.0));
  const Eigen::Vector3d expected =
      Eigen::AngleAxisd(1.1, m.joints()[0].axis) * Eigen::Vector3d(0.5, 0, 0);
  EXPECT_NEAR((data.T_root_frame[2].translation() - expected).norm(), 0.0, 1e-16);
}

TEST(Model, ForwardKinematicsOfTreeAndMimic) {
  const Model m = tiny_tree();
  Data data(m);
  forward_kinematics(m, data, Eigen::Vector2d(M_PI / 2, 0.4));
  const Eigen::Vector3d b =
      data.T_root_frame[static_cast<size_t>(m.frame_index("b"))].translation();
  EXPECT_NEAR((b - Eigen::Vector3d(0, 1, 1)).norm(), 0.0, 1e-15);
  // slide = 0.5 * 0.4 + 0.1 = 0.3 m along the x axis of frame a (rotated to +y).
  const Eigen::Vector3d d =
      data.T_root_frame[static_cast<size_t>(m.frame_index("d"))].translation();
  EXPECT_NEAR((d - Eigen::Vector3d(0, 0.3, 1)).norm(), 0.0, 1e-15);
  const Eigen::Isometry3d T_b_d = relative_pose(data, m.frame_index("b"), m.frame_index("d"));
  EXPECT_NEAR((T_b_d.translation() - Eigen::Vector3d(-0.7, 0, 0)).norm(), 0.0, 1e-15);
}

// Every length of chain: the sines and cosines are padded to vectors of 4 (up to 4 joints) or 8
// and kept on the stack up to 16 joints; none, fixed-only, each padding and the heap path.
TEST(Model, ForwardKinematicsOfEveryChainLength) {
  for (const int joints : {0, 1, 3, 4, 5, 7, 8, 9, 16, 17, 23}) {
    SCOPED_TRACE(joints);
    ModelBuilder b("chain", "f0");
    Eigen::Isometry3d T_expected = Eigen::Isometry3d::Identity();
    Eigen::VectorXd q(joints - joints / 5);
    int dof = 0;
    for (int j = 0; j < joints; ++j) {
      const std::string parent = "f" + std::to_string(j), child = "f" + std::to_string(j + 1);
      const Eigen::Isometry3d origin = translation(0.1, 0.02 * j, 0.0);
      T_expected = T_expected * origin;
      if (j % 5 == 4) {  // every fifth joint fixed
        b.add_joint("j" + std::to_string(j), JointType::fixed, parent, child, origin);
        continue;
      }
      const Eigen::Vector3d axis = j % 3 == 0   ? Eigen::Vector3d(0, 0, 1)
                                   : j % 3 == 1 ? Eigen::Vector3d(0, 1, 0)
                                                : Eigen::Vector3d(-1, 0, 0);
      b.add_joint("j" + std::to_string(j), JointType::continuous, parent, child, origin, axis);
      q[dof] = 0.3 * dof - 1.7;
      T_expected = T_expected * Eigen::AngleAxisd(q[dof], axis);
      ++dof;
    }
    const Model m = std::move(b).build();
    ASSERT_EQ(m.dof(), q.size());
    Data data(m);
    forward_kinematics(m, data, q);
    EXPECT_LT((data.T_root_frame.back().matrix() - T_expected.matrix()).cwiseAbs().maxCoeff(),
              1e-13);
  }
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
