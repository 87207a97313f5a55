// Cartesian arcs through three points and corners blended with a radius: samples on the circle
// (1e-9 m) with the orientation slerped over the arc's angle, end poses reached; blends tangent to
// both lines within R of the corner, the tool never stopping there, speed continuous and within
// the centripetal limit, the joints within their speed limits; on the UR5 URDF, the PUMA 560 DH
// table and the RRP built-in (position only).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "armkin/data.hpp"
#include "armkin/error.hpp"
#include "armkin/io/dh.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/motion/cartesian_path.hpp"
#include "armkin/pose.hpp"
#include "armkin/robots/rrp.hpp"
#include "circle_fit.hpp"
#include "robot_catalog.hpp"

namespace armkin {
namespace {

using testing::error_of;

Eigen::Isometry3d tool_pose(const Model& model, int tool, const Eigen::VectorXd& q) {
  Data data(model);
  forward_kinematics(model, data, q);
  return data.T_root_frame[static_cast<size_t>(tool)];
}

Model ur5() {
  return load_urdf_file(testing::robot_file("ur5.urdf"), {"base_link", "tool0"});
}
Model puma() {
  return load_dh_file(testing::robot_file("puma560.dh"));
}

Eigen::VectorXd ur5_start() {
  Eigen::VectorXd q(6);
  q << 0.2, -1.3, 1.6, -1.9, -1.5, 0.4;
  return q;
}

Eigen::VectorXd puma_start() {
  Eigen::VectorXd q(6);
  q << 10, 45, -170, 10, 40, 10;  // deg: the elbow bent, away from the workspace's edge
  return q * (M_PI / 180.0);
}

using testing::Circle;
using testing::circle_through;

/// Largest |dq_i| / (v_i dt) over the samples and joints: <= 1 within the speed limits.
double joint_speed_ratio(const CartesianTrajectory& c, const JointMotionLimits& lim) {
  double worst = 0.0;
  for (int k = 1; k < c.size(); ++k) {
    const double dt = c.t[k] - c.t[k - 1];
    for (int i = 0; i < c.q.rows(); ++i) {
      worst = std::max(worst, std::abs(c.q(i, k) - c.q(i, k - 1)) / (lim.velocity[i] * dt));
    }
  }
  return worst;
}

/// The tool's speed over the step into sample k (m/s), from the FK of the samples.
std::vector<double> step_speeds(const Model& model, int tool, const CartesianTrajectory& c) {
  std::vector<double> v(static_cast<size_t>(c.size()), 0.0);
  Eigen::Vector3d prev = tool_pose(model, tool, c.q.col(0)).translation();
  for (int k = 1; k < c.size(); ++k) {
    const Eigen::Vector3d p = tool_pose(model, tool, c.q.col(k)).translation();
    v[static_cast<size_t>(k)] = (p - prev).norm() / (c.t[k] - c.t[k - 1]);
    prev = p;
  }
  return v;
}

/// An arc from FK(q0) through `via` to `end`: every sample's FK on the circle through the three
/// points and in its plane within 1e-9 m, moving one way round it, passing the via point, the
/// orientation the slerp of the ends at the sample's share of the arc's angle, the end reached.
void expect_arc(const Model& model, const Eigen::VectorXd& q0, const Eigen::Vector3d& via,
                const Eigen::Isometry3d& end, const CartesianOptions& o) {
  const int tool = model.tool_frame();
  const Eigen::Isometry3d A = tool_pose(model, tool, q0);
  const std::vector<CartesianWaypoint> path = {CartesianWaypoint::arc(via, end)};
  const JointMotionLimits lim = default_motion_limits(model);
  const CartesianTrajectory c = plan_cartesian_path(model, tool, q0, path, lim, o);
  ASSERT_EQ(c.status, CartesianStatus::ok) << c.message;
  const Circle circle = circle_through(A.translation(), via, end.translation());
  ASSERT_LT(std::abs((via - circle.center).norm() - circle.radius), 1e-12);
  const Eigen::Vector3d e1 = (A.translation() - circle.center) / circle.radius;
  const Eigen::Vector3d e2 = circle.normal.cross(e1);
  const auto angle_of = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d r = p - circle.center;
    double phi = std::atan2(r.dot(e2), r.dot(e1));
    return phi < -1e-12 ? phi + 2.0 * M_PI : phi;
  };
  const double sweep = angle_of(end.translation()), via_angle = angle_of(via);
  ASSERT_GT(via_angle, 0.0);
  ASSERT_LT(via_angle, sweep);
  const Eigen::Quaterniond qa(A.linear()), qb(end.linear());
  double previous = 0.0, nearest_via = 1e9;
  for (int k = 0; k < c.size(); ++k) {
    const Eigen::Isometry3d T = tool_pose(model, tool, c.q.col(k));
    const Eigen::Vector3d p = T.translation();
    EXPECT_LT(std::abs((p - circle.center).norm() - circle.radius), 1e-9) << "sample " << k;
    EXPECT_LT(std::abs(circle.normal.dot(p - circle.center)), 1e-9) << "sample " << k;
    const double phi = k + 1 == c.size() ? sweep : angle_of(p);
    EXPECT_GE(phi, previous - 1e-9) << "sample " << k;  // one way round, start to end
    previous = phi;
    nearest_via = std::min(nearest_via, (p - via).norm());
    if (!o.position_only) {
      const Eigen::Matrix3d R = qa.slerp(phi / sweep, qb).toRotationMatrix();
      EXPECT_LT(rotation_distance(T.linear(), R), 1e-9) << "sample " << k;
    }
  }
  // Passes the via point: within one step's travel of it.
  EXPECT_LT(nearest_via, o.max_speed / o.rate_hz);
  // The end: the path's last pose is the waypoint's exactly, its FK within 1e-9.
  EXPECT_TRUE(c.T_root_tool.back().translation() == end.translation());
  const Eigen::Isometry3d T_end = tool_pose(model, tool, c.q.col(c.size() - 1));
  EXPECT_LT((T_end.translation() - end.translation()).norm(), 1e-9);
  if (!o.position_only) {
    EXPECT_LT(rotation_distance(T_end.linear(), end.linear()), 1e-9);
  }
  EXPECT_LE(joint_speed_ratio(c, lim), 1.0 + 1e-9);
  // Within the centripetal limit v^2 / r <= max_acceleration (chord speeds are below arc speeds).
  for (double v : step_speeds(model, tool, c)) {
    EXPECT_LE(v, std::sqrt(o.max_acceleration * circle.radius) * (1 + 1e-9));
  }
}

TEST(CartesianArc, Ur5ArcWithSlerpLiesOnTheCircleThroughTheThreePoints) {
  const Model model = ur5();
  const Eigen::Isometry3d A = tool_pose(model, model.tool_frame(), ur5_start());
  Eigen::Isometry3d B = A;
  B.translation() += Eigen::Vector3d(0.12, 0.02, -0.06);
  B.linear() =
      A.linear() * Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 1, 0.4).normalized()).matrix();
  const Eigen::Vector3d via = A.translation() + Eigen::Vector3d(0.05, 0.06, -0.01);
  CartesianOptions o;
  o.max_speed = 0.2;
  o.max_acceleration = 0.5;  // sqrt(a r) ~ 0.05 m/s: the centripetal limit binds
  expect_arc(model, ur5_start(), via, B, o);
}

TEST(CartesianArc, PumaDhArcAndRrpPositionOnlyArc) {
  const Model p = puma();
  const Eigen::Isometry3d A = tool_pose(p, p.tool_frame(), puma_start());
  Eigen::Isometry3d B = A;
  B.translation() += Eigen::Vector3d(-0.05, 0.1, 0.04);
  const Eigen::Vector3d via = A.translation() + Eigen::Vector3d(0.02, 0.06, 0.05);
  expect_arc(p, puma_start(), via, B, CartesianOptions{});

  const Model rrp = make_rrp_model();
  Eigen::VectorXd q0(3);
  q0 << 0.3, 0.2, 0.05;
  const Eigen::Vector3d a = tool_pose(rrp, rrp.tool_frame(), q0).translation();
  Eigen::Isometry3d E = Eigen::Isometry3d::Identity();
  E.translation() = a + Eigen::Vector3d(-0.1, 0.05, 0.08);
  CartesianOptions o;
  o.position_only = true;
  o.rate_hz = 250;
  expect_arc(rrp, q0, a + Eigen::Vector3d(-0.02, 0.06, 0.05), E, o);
}

TEST(CartesianArc, DegenerateArcsAreOneErrorNamingTheWaypoint) {
  const Model rrp = make_rrp_model();
  const JointMotionLimits lim = default_motion_limits(rrp);
  Eigen::VectorXd q0(3);
  q0 << 0.3, 0.2, 0.05;
  const Eigen::Isometry3d A = tool_pose(rrp, rrp.tool_frame(), q0);
  Eigen::Isometry3d B = A, C = A;
  B.translation() += Eigen::Vector3d(0.1, 0.0, 0.0);
  C.translation() += Eigen::Vector3d(0.1, 0.1, 0.0);
  CartesianOptions o;
  o.position_only = true;
  const auto error = [&](const Eigen::Vector3d& via) {
    // A line first, so that the arc is waypoint 1.
    const std::vector<CartesianWaypoint> path = {CartesianWaypoint::line(C),
                                                 CartesianWaypoint::arc(via, B)};
    return error_of([&] { (void)plan_cartesian_path(rrp, rrp.tool_frame(), q0, path, lim, o); });
  };
  const Eigen::Vector3d c = C.translation(), b = B.translation();
  std::string e = error(0.5 * (c + b));
  EXPECT_CONTAINS(e, "waypoint 1 (an arc from");
  EXPECT_CONTAINS(e, "the via point lies on the line between the start and the end");
  e = error(c + 2.0 * (b - c));
  EXPECT_CONTAINS(e, "on the line through the start and the end, not between them");
  EXPECT_CONTAINS(error(c), "the via point is the start");
  EXPECT_CONTAINS(error(b), "the via point is the end");
  EXPECT_CONTAINS(error(Eigen::Vector3d(NAN, 0, 0)), "waypoint 1: the via point (nan, 0, 0)");
  const std::vector<CartesianWaypoint> loop = {
      CartesianWaypoint::arc(A.translation() + Eigen::Vector3d(0, 0.1, 0), A)};
  EXPECT_CONTAINS(
      error_of([&] { (void)plan_cartesian_path(rrp, rrp.tool_frame(), q0, loop, lim, o); }),
      "waypoint 0 (an arc from");
  o.blend_radius_m = -0.1;
  EXPECT_CONTAINS(error(Eigen::Vector3d::Zero()), "blend_radius_m is -0.1, expected a finite");
}

/// The corners of a blended polyline and what the path must do there.
struct Blends {
  std::vector<Eigen::Vector3d> corners;  ///< the start, then each waypoint's position
  double radius;
};

/// Distance of p from the segment a-b (m).
double distance_to_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double s =
      ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

/// Every sample's FK within R of the polyline, and on a line or within R of a corner on the arc
/// tangent to its two lines (tangent points min(R, half of each line) from the corner) within
/// 1e-9 m; the tool moving at every interior sample (never at rest at a corner), its speed
/// continuous (changes within the acceleration limit) and within sqrt(a r) on the arcs; the
/// joints within their speed limits; the end reached.
void expect_blended(const Model& model, const CartesianTrajectory& c, const Blends& b,
                    const JointMotionLimits& lim, const CartesianOptions& o) {
  ASSERT_EQ(c.status, CartesianStatus::ok) << c.message;
  const int tool = model.tool_frame();
  const auto& P = b.corners;
  ASSERT_EQ(c.waypoint_times.size(), P.size());
  struct Arc {
    Eigen::Vector3d corner, center, normal;
    double r, d;
  };
  std::vector<Arc> arcs;
  for (size_t i = 1; i + 1 < P.size(); ++i) {
    const Eigen::Vector3d u1 = (P[i] - P[i - 1]).normalized(), u2 = (P[i + 1] - P[i]).normalized();
    const double d =
        std::min({b.radius, (P[i] - P[i - 1]).norm() / 2, (P[i + 1] - P[i]).norm() / 2});
    const double turn = std::acos(u1.dot(u2));
    const double r = d / std::tan(turn / 2);
    const Eigen::Vector3d inward = (u2 - u1.dot(u2) * u1).normalized();
    arcs.push_back({P[i], P[i] - d * u1 + r * inward, u1.cross(u2).normalized(), r, d});
  }
  const std::vector<double> v = step_speeds(model, tool, c);
  int on_arcs = 0;
  bool previous_on_arc = false;
  for (int k = 0; k < c.size(); ++k) {
    const Eigen::Vector3d p = tool_pose(model, tool, c.q.col(k)).translation();
    EXPECT_LT((p - c.T_root_tool[k].translation()).norm(), 1e-9) << k;
    double to_polyline = 1e9, on_line = 1e9;
    for (size_t i = 0; i + 1 < P.size(); ++i) {
      to_polyline = std::min(to_polyline, distance_to_segment(p, P[i], P[i + 1]));
    }
    EXPECT_LE(to_polyline, b.radius + 1e-12) << "sample " << k;
    // On a line outside the blend zones, or on a corner's arc within d of it.
    for (size_t i = 0; i + 1 < P.size(); ++i) {
      const double in = i > 0 ? arcs[i - 1].d : 0.0, out = i + 1 < P.size() - 1 ? arcs[i].d : 0.0;
      const Eigen::Vector3d u = (P[i + 1] - P[i]).normalized();
      on_line = std::min(on_line, distance_to_segment(p, P[i] + in * u, P[i + 1] - out * u));
    }
    if (on_line < 1e-9) {
      previous_on_arc = false;
      continue;
    }
    bool on_arc = false;
    for (const Arc& arc : arcs) {
      if ((p - arc.corner).norm() > arc.d + 1e-12) continue;
      on_arc = std::abs((p - arc.center).norm() - arc.r) < 1e-9 &&
               std::abs(arc.normal.dot(p - arc.center)) < 1e-9;
      if (!on_arc) continue;
      ++on_arcs;
      EXPECT_GT(v[static_cast<size_t>(k)], 1e-4) << "slow in a blend, sample " << k;
      if (previous_on_arc) {  // a step on the arc: within the centripetal limit
        EXPECT_LE(v[static_cast<size_t>(k)], std::sqrt(o.max_acceleration * arc.r) * (1 + 1e-6))
            << "sample " << k;
      }
      break;
    }
    previous_on_arc = on_arc;
    EXPECT_TRUE(on_arc) << "sample " << k << " at " << p.transpose() << " is " << on_line
                        << " m from the lines";
  }
  EXPECT_GT(on_arcs, 2 * static_cast<int>(arcs.size()));  // each blend sampled
  for (int k = 1; k < c.size(); ++k) {
    // Moving at every sample but the last (at rest at the end).
    if (k + 1 < c.size()) {
      EXPECT_GT(v[static_cast<size_t>(k)], 1e-9) << "stops at sample " << k;
    }
    if (k >= 2) {
      const double dt = std::max(c.t[k] - c.t[k - 1], c.t[k - 1] - c.t[k - 2]);
      EXPECT_LE(std::abs(v[static_cast<size_t>(k)] - v[static_cast<size_t>(k - 1)]),
                o.max_acceleration * dt * (1 + 1e-3))
          << "speed jumps at sample " << k;
    }
  }
  for (int k = 1; k + 1 < c.size(); ++k) EXPECT_FALSE(c.qd.col(k).isZero()) << k;
  EXPECT_LE(joint_speed_ratio(c, lim), 1.0 + 1e-9);
  const Eigen::Vector3d end = tool_pose(model, tool, c.q.col(c.size() - 1)).translation();
  EXPECT_LT((end - P.back()).norm(), 1e-9);
  EXPECT_TRUE(c.T_root_tool.back().translation() == P.back());
}

/// Waypoints at `offsets` from FK(q0), the orientation of `turn` applied to each in turn.
std::vector<Eigen::Isometry3d> offsets_from(const Eigen::Isometry3d& A,
                                            const std::vector<Eigen::Vector3d>& offsets,
                                            double turn) {
  std::vector<Eigen::Isometry3d> poses;
  Eigen::Isometry3d T = A;
  for (const Eigen::Vector3d& d : offsets) {
    T.translation() += d;
    T.linear() = T.linear() * Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).matrix();
    poses.push_back(T);
  }
  return poses;
}

Blends blends_of(const Eigen::Isometry3d& A, const std::vector<Eigen::Isometry3d>& poses,
                 double radius) {
  Blends b{{A.translation()}, radius};
  for (const auto& T : poses) b.corners.push_back(T.translation());
  return b;
}

TEST(CartesianBlend, Ur5CornersAreBlendedWithoutStoppingAndFasterThanRestToRest) {
  const Model model = ur5();
  const int tool = model.tool_frame();
  const Eigen::Isometry3d A = tool_pose(model, tool, ur5_start());
  // The middle line (30 mm) is shorter than 2 R: both its blends shrink to 15 mm.
  const std::vector<Eigen::Isometry3d> poses =
      offsets_from(A, {{0.1, 0, 0}, {0.0, 0.03, 0.0}, {-0.05, 0.05, -0.06}, {0.0, -0.1, 0.0}}, 0.1);
  const JointMotionLimits lim = default_motion_limits(model);
  CartesianOptions o;
  o.blend_radius_m = 0.025;
  const CartesianTrajectory c = plan_cartesian_path(model, tool, ur5_start(), poses, lim, o);
  expect_blended(model, c, blends_of(A, poses, o.blend_radius_m), lim, o);
  // The orientation through a blend: continuous (no step turns the tool by more than its
  // angular speed allows).
  for (int k = 1; k < c.size(); ++k) {
    EXPECT_LE(rotation_distance(c.T_root_tool[k].linear(), c.T_root_tool[k - 1].linear()),
              o.max_angular_speed * (c.t[k] - c.t[k - 1]) * (1 + 1e-9));
  }
  // Rest to rest (R = 0) takes longer, and stops at each waypoint.
  o.blend_radius_m = 0.0;
  const CartesianTrajectory rest = plan_cartesian_path(model, tool, ur5_start(), poses, lim, o);
  ASSERT_EQ(rest.status, CartesianStatus::ok) << rest.message;
  EXPECT_LT(c.t.back(), rest.t.back() - 0.3);
  for (size_t w = 1; w < rest.waypoint_times.size(); ++w) {
    const auto k = std::find(rest.t.begin(), rest.t.end(), rest.waypoint_times[w]) - rest.t.begin();
    ASSERT_LT(k, rest.size());
    EXPECT_TRUE(rest.qd.col(k).isZero()) << "waypoint " << w;
  }
  // The blended corners' times: increasing, between the start and the end.
  for (size_t w = 1; w < c.waypoint_times.size(); ++w) {
    EXPECT_GT(c.waypoint_times[w], c.waypoint_times[w - 1]);
  }
  EXPECT_EQ(c.waypoint_times.back(), c.t.back());
}

TEST(CartesianBlend, PumaDhAndRrpPositionOnlyBlends) {
  const Model p = puma();
  const Eigen::Isometry3d A = tool_pose(p, p.tool_frame(), puma_start());
  const std::vector<Eigen::Isometry3d> poses =
      offsets_from(A, {{0.08, 0, 0.02}, {0.0, 0.08, 0.0}, {-0.06, 0.0, -0.04}}, -0.15);
  JointMotionLimits lim = default_motion_limits(p);
  CartesianOptions o;
  o.blend_radius_m = 0.02;
  o.max_acceleration = 0.5;
  expect_blended(p, plan_cartesian_path(p, p.tool_frame(), puma_start(), poses, lim, o),
                 blends_of(A, poses, o.blend_radius_m), lim, o);
  // Slow joints: the blended path slows down as a whole, still never stopping at a corner.
  lim.velocity.setConstant(0.15);
  expect_blended(p, plan_cartesian_path(p, p.tool_frame(), puma_start(), poses, lim, o),
                 blends_of(A, poses, o.blend_radius_m), lim, o);

  const Model rrp = make_rrp_model();
  Eigen::VectorXd q0(3);
  q0 << 0.3, 0.2, 0.05;
  const Eigen::Isometry3d a = tool_pose(rrp, rrp.tool_frame(), q0);
  std::vector<Eigen::Isometry3d> corners =
      offsets_from(a, {{-0.1, 0.05, 0.0}, {0.0, 0.0, 0.08}, {0.05, 0.05, 0.02}}, 0.0);
  for (auto& T : corners) T.linear().setIdentity();  // position only: the orientation is free
  CartesianOptions po;
  po.position_only = true;
  po.rate_hz = 250;
  po.blend_radius_m = 0.03;
  const JointMotionLimits rl = default_motion_limits(rrp);
  expect_blended(rrp, plan_cartesian_path(rrp, rrp.tool_frame(), q0, corners, rl, po),
                 blends_of(a, corners, po.blend_radius_m), rl, po);
}

TEST(CartesianBlend, StraightOnPassesReversalsAndArcsStopAndStopsAreNamed) {
  const Model rrp = make_rrp_model();
  const int tool = rrp.tool_frame();
  const JointMotionLimits lim = default_motion_limits(rrp);
  Eigen::VectorXd q0(3);
  q0 << 0.3, 0.2, 0.05;
  const Eigen::Isometry3d A = tool_pose(rrp, tool, q0);
  CartesianOptions o;
  o.position_only = true;
  o.blend_radius_m = 0.02;
  const auto at = [&](const Eigen::Vector3d& d) {
    Eigen::Isometry3d T = A;
    T.translation() += d;
    return CartesianWaypoint::line(T);
  };
  const auto rest_at = [](const CartesianTrajectory& c, size_t w) {
    const auto k = std::find(c.t.begin(), c.t.end(), c.waypoint_times[w]) - c.t.begin();
    return k < c.size() && c.qd.col(k).isZero();
  };
  // Straight on through a waypoint: no stop there.
  std::vector<CartesianWaypoint> path = {at({-0.05, 0, 0}), at({-0.1, 0, 0})};
  CartesianTrajectory c = plan_cartesian_path(rrp, tool, q0, path, lim, o);
  ASSERT_EQ(c.status, CartesianStatus::ok) << c.message;
  EXPECT_FALSE(rest_at(c, 1));
  // Back the way it came (a turn of pi): no tangent arc, a stop at the waypoint.
  path = {at({-0.05, 0, 0}), at({0, 0, 0})};
  c = plan_cartesian_path(rrp, tool, q0, path, lim, o);
  ASSERT_EQ(c.status, CartesianStatus::ok) << c.message;
  EXPECT_TRUE(rest_at(c, 1));
  // A line into an arc: a stop between them.
  path = {at({-0.05, 0, 0}),
          CartesianWaypoint::arc(A.translation() + Eigen::Vector3d(-0.08, 0.03, 0.0),
                                 at({-0.1, 0.06, 0}).T_root_tool)};
  c = plan_cartesian_path(rrp, tool, q0, path, lim, o);
  ASSERT_EQ(c.status, CartesianStatus::ok) << c.message;
  EXPECT_TRUE(rest_at(c, 1));
  // Through a blend and then out of reach: unreachable, naming the waypoint it was heading for.
  q0.setZero();
  const Eigen::Isometry3d B = tool_pose(rrp, tool, q0);
  Eigen::Isometry3d side = B, far = B;
  side.translation() += Eigen::Vector3d(0.05, 0.0, 0.0);
  far.translation() += Eigen::Vector3d(0.05, 5.0, 0.0);
  const std::vector<Eigen::Isometry3d> out = {side, far};
  c = plan_cartesian_path(rrp, tool, q0, out, lim, o);
  EXPECT_EQ(c.status, CartesianStatus::unreachable) << c.message;
  EXPECT_CONTAINS(c.message, fmt::format("sample {} (on the way to pose 1)", c.stop_sample));
  EXPECT_EQ(c.waypoint_times.size(), 2u);  // the start and the blended corner it passed
  // Through a blended corner, then across the base axis: singular or branch_change, named.
  q0 << 0.0, std::atan2(0.4, 0.3), 0.2;  // the tool at (0, 300, 710) mm
  Eigen::Isometry3d bend = Eigen::Isometry3d::Identity(), across = bend;
  bend.translation() = Eigen::Vector3d(0.03, 0.15, 0.71);  // then a line through x = y = 0
  across.translation() = Eigen::Vector3d(-0.024, -0.12, 0.71);
  const std::vector<Eigen::Isometry3d> axis = {bend, across};
  c = plan_cartesian_path(rrp, tool, q0, axis, lim, o);
  EXPECT_TRUE(c.status == CartesianStatus::singular || c.status == CartesianStatus::branch_change)
      << to_string(c.status) << ": " << c.message;
  EXPECT_CONTAINS(c.message, fmt::format("sample {} (on the way to pose 1)", c.stop_sample));
  EXPECT_LE(joint_speed_ratio(c, lim), 1.0 + 1e-9);  // what was kept is continuous
  EXPECT_TRUE(c.q.allFinite() && c.qd.allFinite() && c.qdd.allFinite());
}

TEST(CartesianBlend, PureRotationTurnsInPlaceWithTheTrapezoidTime) {
  const Model model = ur5();
  const int tool = model.tool_frame();
  const Eigen::Isometry3d A = tool_pose(model, tool, ur5_start());
  Eigen::Isometry3d B = A;
  B.linear() = A.linear() * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).matrix();
  const std::vector<Eigen::Isometry3d> poses = {B};
  CartesianOptions o;
  o.blend_radius_m = 0.02;  // nothing to blend: one pose
  const CartesianTrajectory c =
      plan_cartesian_path(model, tool, ur5_start(), poses, default_motion_limits(model), o);
  ASSERT_EQ(c.status, CartesianStatus::ok) << c.message;
  // 0.3 rad at 1 rad/s and 4 rad/s^2: 0.3 / 1 + 1 / 4 s.
  EXPECT_NEAR(c.t.back(), 0.55, 1e-12);
  const Eigen::Quaterniond qa(A.linear()), qb(B.linear());
  for (int k = 0; k < c.size(); ++k) {
    const Eigen::Isometry3d T = tool_pose(model, tool, c.q.col(k));
    EXPECT_LT((T.translation() - A.translation()).norm(), 1e-9) << k;
    const double share = rotation_distance(T.linear(), A.linear()) / 0.3;
    EXPECT_LT(rotation_distance(T.linear(), qa.slerp(share, qb).toRotationMatrix()), 1e-9) << k;
  }
  EXPECT_LT(rotation_distance(tool_pose(model, tool, c.q.col(c.size() - 1)).linear(), B.linear()),
            1e-9);
}

TEST(CartesianBlend, ZeroRadiusIsRestToRestWithTheTrapezoidTimes) {
  const Model rrp = make_rrp_model();
  const int tool = rrp.tool_frame();
  Eigen::VectorXd q0(3);
  q0 << 0.3, 0.2, 0.05;
  const Eigen::Isometry3d A = tool_pose(rrp, tool, q0);
  Eigen::Isometry3d B = A, C = A;
  B.translation() += Eigen::Vector3d(-0.1, 0.0, 0.0);   // 0.1 m: cruises at 0.25 m/s
  C.translation() += Eigen::Vector3d(-0.1, 0.04, 0.0);  // 0.04 m: a triangle
  const std::vector<Eigen::Isometry3d> poses = {B, C};
  CartesianOptions o;
  o.position_only = true;
  const CartesianTrajectory c =
      plan_cartesian_path(rrp, tool, q0, poses, default_motion_limits(rrp), o);
  ASSERT_EQ(c.status, CartesianStatus::ok) << c.message;
  ASSERT_EQ(c.waypoint_times.size(), 3u);
  // d / v + v / a, then 2 sqrt(d / a).
  EXPECT_NEAR(c.waypoint_times[1], 0.1 / 0.25 + 0.25 / 1.0, 1e-12);
  EXPECT_NEAR(c.waypoint_times[2] - c.waypoint_times[1], 2.0 * std::sqrt(0.04 / 1.0), 1e-12);
}

}  // namespace
}  // namespace armkin
