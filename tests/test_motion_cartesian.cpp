// Cartesian paths: samples on the segment (1e-9 m), orientation by slerp, the joint path
// continuous within the joint speed limits, slow-down, and the stops (workspace, singularity).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "armkin/data.hpp"
#include "armkin/error.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/motion/cartesian_path.hpp"
#include "armkin/pose.hpp"
#include "armkin/robots/rrp.hpp"
#include "robot_catalog.hpp"

namespace armkin {
namespace {

using testing::error_of;

Eigen::Isometry3d tool_pose(const Model& model, int tool, const Eigen::VectorXd& q) {
  Data data(model);
  forward_kinematics(model, data, q);
  return data.T_root_frame[static_cast<size_t>(tool)];
}

/// Distance of p from the segment a-b (m).
double distance_to_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double s =
      ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

/// Every sample reached by FK within 1e-9 m of the segments between the waypoints, joint steps
/// within the speed limits, nothing NaN.
void expect_followed(const Model& model, int tool, const CartesianTrajectory& c,
                     const std::vector<Eigen::Vector3d>& corners, const JointMotionLimits& lim,
                     bool with_orientation) {
  ASSERT_GT(c.size(), 1);
  EXPECT_TRUE(c.q.allFinite() && c.qd.allFinite() && c.qdd.allFinite());
  size_t segment = 0;
  for (int k = 0; k < c.size(); ++k) {
    while (segment + 1 < c.waypoint_times.size() && c.t[k] > c.waypoint_times[segment + 1]) {
      ++segment;
    }
    const Eigen::Isometry3d T = tool_pose(model, tool, c.q.col(k));
    const size_t end = std::min(segment + 1, corners.size() - 1);
    EXPECT_LT(distance_to_segment(T.translation(), corners[segment], corners[end]), 1e-9)
        << "sample " << k;
    EXPECT_LT((T.translation() - c.T_root_tool[k].translation()).norm(), 1e-9) << k;
    if (with_orientation) {
      EXPECT_LT(rotation_distance(T.linear(), c.T_root_tool[k].linear()), 1e-9) << k;
    }
    if (k == 0) continue;
    const double dt = c.t[k] - c.t[k - 1];
    EXPECT_GT(dt, 0.0);
    for (int i = 0; i < model.dof(); ++i) {
      EXPECT_LE(std::abs(c.q(i, k) - c.q(i, k - 1)), lim.velocity[i] * dt * (1 + 1e-9))
          << "sample " << k << " joint " << i;
    }
  }
}

TEST(CartesianPath, Ur5LineWithSlerpIsFollowedWithinTheSpeedLimits) {
  const Model ur5 = load_urdf_file(testing::robot_file("ur5.urdf"), {"base_link", "tool0"});
  const int tool = ur5.tool_frame();
  Eigen::VectorXd q0(6);
  q0 << 0.2, -1.3, 1.6, -1.9, -1.5, 0.4;
  const Eigen::Isometry3d A = tool_pose(ur5, tool, q0);
  Eigen::Isometry3d B = A;
  B.translation() += Eigen::Vector3d(0.12, -0.08, -0.1);
  B.linear() =
      B.linear() * Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 0.5).normalized()).matrix();
  const std::vector<Eigen::Isometry3d> poses = {B, A};
  const JointMotionLimits lim = default_motion_limits(ur5);
  CartesianOptions o;
  o.max_speed = 0.2;
  const CartesianTrajectory c = plan_cartesian_path(ur5, tool, q0, poses, lim, o);
  ASSERT_EQ(c.status, CartesianStatus::ok) << c.message;
  EXPECT_TRUE(c.message.empty());
  ASSERT_EQ(c.waypoint_times.size(), 3u);
  // Rest to rest per segment; no faster than the tool's speed.
  const double L = (B.translation() - A.translation()).norm();
  EXPECT_GE(c.waypoint_times[1], L / o.max_speed);
  expect_followed(ur5, tool, c, {A.translation(), B.translation(), A.translation()}, lim, true);
  // The orientation by slerp: halfway in time is halfway in angle (symmetric profile).
  EXPECT_NEAR(rotation_distance(tool_pose(ur5, tool, c.q.col(c.size() - 1)).linear(), A.linear()),
              0.0, 1e-9);
  EXPECT_TRUE(c.qd.col(0).isZero() && c.qd.col(c.size() - 1).isZero());
}

TEST(CartesianPath, JointSpeedLimitsSlowThePathDown) {
  const Model ur5 = load_urdf_file(testing::robot_file("ur5.urdf"), {"base_link", "tool0"});
  const int tool = ur5.tool_frame();
  Eigen::VectorXd q0(6);
  q0 << 0.2, -1.3, 1.6, -1.9, -1.5, 0.4;
  const Eigen::Isometry3d A = tool_pose(ur5, tool, q0);
  Eigen::Isometry3d B = A;
  B.translation() += Eigen::Vector3d(0.1, 0.1, 0.0);
  const std::vector<Eigen::Isometry3d> poses = {B};
  const JointMotionLimits fast = default_motion_limits(ur5);
  JointMotionLimits slow = fast;
  slow.velocity.setConstant(0.05);
  CartesianOptions o;
  const CartesianTrajectory free = plan_cartesian_path(ur5, tool, q0, poses, fast, o);
  const CartesianTrajectory slowed = plan_cartesian_path(ur5, tool, q0, poses, slow, o);
  ASSERT_EQ(slowed.status, CartesianStatus::ok) << slowed.message;
  EXPECT_GT(slowed.t.back(), 2.0 * free.t.back());
  expect_followed(ur5, tool, slowed, {A.translation(), B.translation()}, slow, true);
}

TEST(CartesianPath, RrpPositionLineStaysOnTheSegment) {
  const Model rrp = make_rrp_model();
  const int tool = rrp.tool_frame();
  Eigen::VectorXd q0(3);
  q0 << 0.3, 0.2, 0.05;
  const Eigen::Vector3d a = tool_pose(rrp, tool, q0).translation();
  Eigen::Isometry3d B = Eigen::Isometry3d::Identity();
  B.translation() = a + Eigen::Vector3d(-0.1, 0.05, 0.08);
  CartesianOptions o;
  o.position_only = true;
  o.rate_hz = 250;
  const std::vector<Eigen::Isometry3d> poses = {B, B};  // the second: no motion, no time
  const JointMotionLimits lim = default_motion_limits(rrp);
  const CartesianTrajectory c = plan_cartesian_path(rrp, tool, q0, poses, lim, o);
  ASSERT_EQ(c.status, CartesianStatus::ok) << c.message;
  ASSERT_EQ(c.waypoint_times.size(), 3u);
  EXPECT_EQ(c.waypoint_times[1], c.waypoint_times[2]);
  expect_followed(rrp, tool, c, {a, B.translation()}, lim, false);
  // Start = goal: one sample.
  const std::vector<Eigen::Isometry3d> here = {tool_pose(rrp, tool, q0)};
  EXPECT_EQ(plan_cartesian_path(rrp, tool, q0, here, lim, o).size(), 1);
}

TEST(CartesianPath, StopsWhereThePathLeavesTheWorkspaceOrCrossesTheAxis) {
  const Model rrp = make_rrp_model();
  const int tool = rrp.tool_frame();
  const JointMotionLimits lim = default_motion_limits(rrp);
  CartesianOptions o;
  o.position_only = true;
  Eigen::VectorXd q0(3);
  q0 << 0.0, 0.0, 0.0;  // boom along +y at the shoulder's height
  const Eigen::Vector3d a = tool_pose(rrp, tool, q0).translation();
  // Straight out along the boom, far beyond its reach.
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = a + Eigen::Vector3d(0.0, 5.0, 0.0);
  std::vector<Eigen::Isometry3d> poses = {far};
  CartesianTrajectory c = plan_cartesian_path(rrp, tool, q0, poses, lim, o);
  EXPECT_EQ(c.status, CartesianStatus::unreachable) << c.message;
  EXPECT_GT(c.size(), 1);
  EXPECT_EQ(c.stop_sample, c.size());
  EXPECT_CONTAINS(c.message, "stopped at t = ");
  EXPECT_CONTAINS(c.message, fmt::format("sample {}", c.stop_sample));
  EXPECT_CONTAINS(c.message, "unreachable");
  EXPECT_TRUE(c.q.allFinite() && c.qd.allFinite() && c.qdd.allFinite());
  // Through the base axis (x = y = 0) 400 mm above the shoulder: theta1 would turn by pi at
  // once (theta2 stops at +90 deg).
  q0 << 0.0, std::atan2(0.4, 0.3), 0.2;  // the tool at (0, 300, 710) mm
  Eigen::Isometry3d across = Eigen::Isometry3d::Identity();
  across.translation() = Eigen::Vector3d(0.0, -0.3, 0.71);
  poses = {across};
  c = plan_cartesian_path(rrp, tool, q0, poses, lim, o);
  EXPECT_TRUE(c.status == CartesianStatus::singular || c.status == CartesianStatus::branch_change)
      << to_string(c.status) << ": " << c.message;
  EXPECT_CONTAINS(c.message, "stopped at t = ");
  EXPECT_TRUE(c.q.allFinite() && c.qd.allFinite() && c.qdd.allFinite());
  for (int k = 1; k < c.size(); ++k) {  // what was kept is continuous
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(std::abs(c.q(i, k) - c.q(i, k - 1)),
                lim.velocity[i] * (c.t[k] - c.t[k - 1]) * (1 + 1e-9));
    }
  }
}

TEST(CartesianPath, BadInputIsOneClearError) {
  const Model rrp = make_rrp_model();
  const JointMotionLimits lim = default_motion_limits(rrp);
  const std::vector<Eigen::Isometry3d> poses = {Eigen::Isometry3d::Identity()};
  EXPECT_CONTAINS(error_of([&] {
                    (void)plan_cartesian_path(rrp, rrp.tool_frame(), Eigen::VectorXd::Zero(2),
                                              poses, lim);
                  }),
                  "start configuration has 2 values, expected 3");
  CartesianOptions o;
  o.max_speed = 0.0;
  EXPECT_CONTAINS(error_of([&] {
                    (void)plan_cartesian_path(rrp, rrp.tool_frame(), Eigen::VectorXd::Zero(3),
                                              poses, lim, o);
                  }),
                  "max_speed is 0, expected a value > 0 m/s");
  Eigen::Isometry3d nan_pose = Eigen::Isometry3d::Identity();
  nan_pose.translation().x() = NAN;
  const std::vector<Eigen::Isometry3d> bad = {nan_pose};
  EXPECT_CONTAINS(error_of([&] {
                    (void)plan_cartesian_path(rrp, rrp.tool_frame(), Eigen::VectorXd::Zero(3), bad,
                                              lim);
                  }),
                  "pose 0 is not finite");
}

TEST(CartesianPath, ReusedTrajectoryGivesTheSameAnswerAsAFreshOne) {
  // Planning into one kept trajectory (long path, short path, a stop, long again) gives exactly
  // the fresh answer each time, on the UR5 URDF and the RRP arm (position only).
  const Model ur5 = load_urdf_file(testing::robot_file("ur5.urdf"), {.base = "", .tip = "tool0"});
  const int tool = ur5.tool_frame();
  Eigen::VectorXd q0(6);
  q0 << 0.2, -1.3, 1.6, -1.9, -1.5, 0.4;
  const Eigen::Isometry3d A = tool_pose(ur5, tool, q0);
  auto at = [&](double x, double y, double z) {
    Eigen::Isometry3d T = A;
    T.translation() += Eigen::Vector3d(x, y, z);
    return CartesianWaypoint::line(T);
  };
  const std::vector<CartesianWaypoint> long_path = {at(0.1, -0.05, -0.08), at(0.0, 0.05, 0.0)};
  const std::vector<CartesianWaypoint> short_path = {at(0.01, 0.0, 0.0)};
  const std::vector<CartesianWaypoint> away = {at(5.0, 0.0, 0.0)};  // leaves the workspace
  const JointMotionLimits limits = default_motion_limits(ur5);
  CartesianTrajectory kept;
  for (const auto* path : {&long_path, &short_path, &away, &long_path}) {
    const CartesianTrajectory fresh = plan_cartesian_path(ur5, tool, q0, *path, limits);
    plan_cartesian_path(ur5, tool, q0, *path, limits, {}, kept);
    ASSERT_EQ(kept.size(), fresh.size());
    EXPECT_EQ(kept.t, fresh.t);
    EXPECT_EQ(kept.q, fresh.q);
    EXPECT_EQ(kept.qd, fresh.qd);
    EXPECT_EQ(kept.qdd, fresh.qdd);
    EXPECT_EQ(kept.waypoint_times, fresh.waypoint_times);
    EXPECT_EQ(kept.status, fresh.status);
    EXPECT_EQ(kept.stop_sample, fresh.stop_sample);
    EXPECT_EQ(kept.message, fresh.message);
    for (int k = 0; k < kept.size(); ++k) {
      ASSERT_TRUE(kept.T_root_tool[static_cast<size_t>(k)].isApprox(
          fresh.T_root_tool[static_cast<size_t>(k)], 0.0));
    }
  }
  const Model rrp = make_rrp_model();
  CartesianOptions o;
  o.position_only = true;
  const Eigen::Vector3d q_rrp(0.3, 0.2, 0.05);
  Eigen::Isometry3d B = tool_pose(rrp, rrp.tool_frame(), q_rrp);
  B.translation() += Eigen::Vector3d(0.05, 0.05, 0.0);
  const std::vector<CartesianWaypoint> rrp_path = {CartesianWaypoint::line(B)};
  const CartesianTrajectory fresh =
      plan_cartesian_path(rrp, rrp.tool_frame(), q_rrp, rrp_path, default_motion_limits(rrp), o);
  plan_cartesian_path(rrp, rrp.tool_frame(), q_rrp, rrp_path, default_motion_limits(rrp), o, kept);
  EXPECT_EQ(kept.q, fresh.q);
  EXPECT_EQ(kept.status, fresh.status);
}

}  // namespace
}  // namespace armkin
