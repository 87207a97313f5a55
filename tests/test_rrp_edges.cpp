// Numerical edge cases of the RRP closed form: the base axis, the shoulder, the inner and outer
// workspace boundaries within 1e-12, tiny and huge coordinates, absurd limits and parameters.
// Every answer is a status a user can act on, and never a NaN or a "solution" that misses.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "armkin/error.hpp"
#include "armkin/ik/rrp.hpp"
#include "armkin/ik/rrp_batch.hpp"
#include "armkin/robots/rrp.hpp"

namespace armkin {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// A point at distance r from the shoulder of `p`, at azimuth 0.3 rad and elevation 0.2 rad.
Eigen::Vector3d at_radius(const RrpParameters& p, double r) {
  const double az = 0.3, el = 0.2;
  return {r * std::cos(el) * std::cos(az), r * std::cos(el) * std::sin(az),
          p.L1 + r * std::sin(el)};
}

/// Every solution finite; every valid one reproduces the target within `tol` (m) when ok().
void expect_sound(const RrpParameters& p, const IkResult& r, const Eigen::Vector3d& target,
                  double tol = 1e-9) {
  for (const IkSolution& s : r.solutions) {
    EXPECT_TRUE(s.q.allFinite());
    EXPECT_FALSE(std::isnan(s.position_error));
    if (r.ok() && s.valid) {
      EXPECT_LE((rrp_tool_position(p, s.q) - target).norm(), tol) << s.q.transpose();
      EXPECT_GE(s.q[0], p.theta1_lower);
      EXPECT_LE(s.q[0], p.theta1_upper);
      EXPECT_GE(s.q[2], p.d_lower);
      EXPECT_LE(s.q[2], p.d_upper);
    }
  }
  EXPECT_FALSE(std::isnan(r.distance_outside));
  EXPECT_EQ(r.message.find("nan"), std::string::npos) << r.message;
}

TEST(RrpEdges, OnTheBaseAxisAboveAndBelowTheShoulder) {
  const RrpParameters p;
  const RrpIk ik(p);
  for (const double z : {p.L1 + 0.45, p.L1 - 0.45, p.L1 + 0.3, p.L1 - 0.6}) {
    SCOPED_TRACE(z);
    const Eigen::Vector3d target(0, 0, z);
    const IkResult r = ik.solve(target);
    ASSERT_EQ(r.status, IkStatus::singular);
    EXPECT_EQ(r.solutions.front().q[0], 0.0);  // theta1 free: 0 without a seed
    EXPECT_EQ(std::abs(r.solutions.front().q[1]), kPi / 2);
    expect_sound(p, r, target);
  }
  // Off the axis by less than the tolerance: still singular; by more: solved.
  for (const double off : {1e-13, -1e-13, 4e-324}) {
    EXPECT_EQ(ik.solve(Eigen::Vector3d(off, 0, 0.8)).status, IkStatus::singular) << off;
    EXPECT_EQ(ik.solve(Eigen::Vector3d(0, off, 0.8)).status, IkStatus::singular) << off;
  }
  EXPECT_EQ(ik.solve(Eigen::Vector3d(1e-11, 0, 0.8)).status, IkStatus::solved);
  // A seed outside the limits gives the free joint its nearest limit, a NaN seed counts as none.
  const IkResult seeded = ik.solve(Eigen::Vector3d(0, 0, 0.8), Eigen::Vector3d(10.0, 0, 0));
  EXPECT_EQ(seeded.solutions.front().q[0], p.theta1_upper);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const IkResult nan_seed = ik.solve(Eigen::Vector3d(0, 0, 0.8), Eigen::Vector3d(nan, 0, 0));
  EXPECT_EQ(nan_seed.solutions.front().q[0], 0.0);
}

TEST(RrpEdges, AtTheShoulder) {
  // With the default limits the shoulder lies inside the inner sphere: unreachable, by L2.
  const RrpParameters p;
  const IkResult r = RrpIk(p).solve(Eigen::Vector3d(0, 0, p.L1));
  EXPECT_EQ(r.status, IkStatus::unreachable);
  EXPECT_NEAR(r.distance_outside, p.L2 + p.d_lower, 1e-15);
  EXPECT_NE(r.message.find("inside the inner sphere"), std::string::npos) << r.message;
  // A boom that retracts fully (or passes through): singular, both angles free.
  for (const double d_min : {-0.3, -0.8}) {
    RrpParameters q;
    q.d_lower = d_min;
    q.theta2_lower = -kPi;
    q.theta2_upper = kPi;
    const RrpIk ik(q);
    for (const Eigen::Vector3d& target :
         {Eigen::Vector3d(0, 0, q.L1), Eigen::Vector3d(1e-13, -1e-13, q.L1 + 1e-13)}) {
      const IkResult s = ik.solve(target, Eigen::Vector3d(0.25, -0.5, 0));
      ASSERT_EQ(s.status, IkStatus::singular) << d_min << " " << s.message;
      EXPECT_NE(s.message.find("theta1 and theta2 are free"), std::string::npos);
      EXPECT_EQ(s.solutions.front().q[0], 0.25);
      EXPECT_EQ(s.solutions.front().q[1], -0.5);
      EXPECT_NEAR(s.solutions.front().q[2], -q.L2, 1e-12);
      expect_sound(q, s, target);
    }
  }
}

TEST(RrpEdges, OuterAndInnerBoundaryWithin1e12) {
  const RrpParameters p;
  const RrpIk ik(p);
  const double outer = p.L2 + p.d_upper, inner = p.L2 + p.d_lower;
  for (const double eps : {0.0, 5e-13, -5e-13}) {
    SCOPED_TRACE(eps);
    const IkResult o = ik.solve(at_radius(p, outer + eps));
    ASSERT_EQ(o.status, IkStatus::solved) << o.message;
    EXPECT_LE(o.solutions.front().q[2], p.d_upper);  // clamped, never beyond
    EXPECT_NEAR(o.solutions.front().q[2], p.d_upper, 1e-12);
    expect_sound(p, o, at_radius(p, outer + eps));
    const IkResult i = ik.solve(at_radius(p, inner + eps));
    ASSERT_EQ(i.status, IkStatus::solved) << i.message;
    EXPECT_GE(i.solutions.front().q[2], p.d_lower);
    EXPECT_NEAR(i.solutions.front().q[2], p.d_lower, 1e-12);
  }
  // Beyond the tolerance: unreachable, and the distance says by how much.
  const IkResult beyond = ik.solve(at_radius(p, outer + 1e-10));
  EXPECT_EQ(beyond.status, IkStatus::unreachable);
  EXPECT_NEAR(beyond.distance_outside, 1e-10, 1e-15);
  EXPECT_NE(beyond.message.find("beyond the outer sphere"), std::string::npos);
  const IkResult within = ik.solve(at_radius(p, inner - 1e-10));
  EXPECT_EQ(within.status, IkStatus::unreachable);
  EXPECT_NEAR(within.distance_outside, 1e-10, 1e-15);
  EXPECT_NE(within.message.find("inside the inner sphere"), std::string::npos);
}

TEST(RrpEdges, TinyAndHugeCoordinates) {
  const RrpParameters p;
  const RrpIk ik(p);
  const double tiny = std::numeric_limits<double>::denorm_min();
  const Eigen::Vector3d near(tiny, 0.45, p.L1 + tiny);
  const IkResult r = ik.solve(near);
  EXPECT_EQ(r.status, IkStatus::solved);
  expect_sound(p, r, near);
  for (const double huge : {1e10, 1e300, std::numeric_limits<double>::max()}) {
    SCOPED_TRACE(huge);
    for (const Eigen::Vector3d& target :
         {Eigen::Vector3d(huge, 0, 0), Eigen::Vector3d(-huge, huge, huge),
          Eigen::Vector3d(0, 0, -huge)}) {
      const IkResult far = ik.solve(target);
      EXPECT_EQ(far.status, IkStatus::unreachable);
      EXPECT_TRUE(far.solutions.empty());
      EXPECT_GT(far.distance_outside, 0.0);  // +inf only when the distance itself overflows
      expect_sound(p, far, target);
    }
  }
  // A huge arm reaches huge targets, to its own scale.
  RrpParameters big;
  big.L1 = 1e150;
  big.L2 = 1e150;
  big.d_upper = 1e150;
  const Eigen::Vector3d target = at_radius(big, 1.5e150);
  const IkResult b = RrpIk(big).solve(target);
  EXPECT_EQ(b.status, IkStatus::solved);
  expect_sound(big, b, target, 1e-9 * 1e150);
}

TEST(RrpEdges, NonFiniteTargetsAreInvalidInput) {
  const RrpIk ik(RrpParameters{});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Eigen::Vector3d& target :
       {Eigen::Vector3d(nan, 0, 0), Eigen::Vector3d(0, kInf, 0), Eigen::Vector3d(0, 0, -kInf)}) {
    const IkResult r = ik.solve(target);
    EXPECT_EQ(r.status, IkStatus::invalid_input);
    EXPECT_TRUE(r.solutions.empty());
    EXPECT_NE(r.message.find("not finite"), std::string::npos);
  }
}

// Limits of +-1e16 ("unlimited") or beyond: the solutions stay near 0 and reach the target;
// limits far from 0 that 2 pi k cannot resolve give outside_limits, not a wrong answer.
TEST(RrpEdges, AbsurdJointLimitsNeverGiveAWrongSolution) {
  const Eigen::Vector3d target(0.1, 0.3, 0.5);
  for (const double wide : {1e8, 1e16, 1e300}) {
    SCOPED_TRACE(wide);
    RrpParameters p;
    p.theta1_lower = -wide;
    p.theta1_upper = wide;
    p.theta2_lower = -wide;
    p.theta2_upper = wide;
    const IkResult r = RrpIk(p).solve(target);
    ASSERT_EQ(r.status, IkStatus::solved);
    EXPECT_LE(std::abs(r.solutions.front().q[0]), kPi);  // the principal value comes first
    for (const IkSolution& s : r.solutions) {
      EXPECT_TRUE(s.valid);
      EXPECT_LE(std::abs(s.q[0]), 7 * kPi);
      EXPECT_LT(s.position_error, 1e-12);
    }
    expect_sound(p, r, target);
  }
  // Many turns of theta1: four of them, from the principal value up.
  RrpParameters turns;
  turns.theta1_lower = -10 * kPi;
  turns.theta1_upper = 10 * kPi;
  const IkResult t = RrpIk(turns).solve(target);
  ASSERT_EQ(t.status, IkStatus::solved);
  EXPECT_NEAR(t.solutions[0].q[0], std::atan2(-0.1, 0.3), 1e-12);
  EXPECT_NEAR(t.solutions[1].q[0], std::atan2(-0.1, 0.3) + 2 * kPi, 1e-12);
  expect_sound(turns, t, target);
  // Limits that sit beyond 1e6 rad: no representation is trustworthy there.
  RrpParameters far;
  far.theta1_lower = 1e300;
  far.theta1_upper = 1e300;
  const IkResult f = RrpIk(far).solve(target);
  EXPECT_EQ(f.status, IkStatus::outside_limits);
  expect_sound(far, f, target);
  // A narrow window at a few turns: found exactly.
  RrpParameters window;
  window.theta1_lower = 4 * kPi - 0.5;
  window.theta1_upper = 4 * kPi;
  const IkResult w = RrpIk(window).solve(target);
  ASSERT_EQ(w.status, IkStatus::solved);
  EXPECT_NEAR(w.solutions.front().q[0], std::atan2(-0.1, 0.3) + 4 * kPi, 1e-12);
  // The batch agrees with the scalar solver in every case above.
  for (const RrpParameters& p : {turns, far, window}) {
    const RrpIk ik(p);
    double x = target.x(), y = target.y(), z = target.z(), q1 = 0, q2 = 0, d = 0;
    IkStatus status = IkStatus::invalid_input;
    rrp_ik_batch(ik, Columns3{{&x, 1}, {&y, 1}, {&z, 1}},
                 MutableColumns3{{&q1, 1}, {&q2, 1}, {&d, 1}}, {&status, 1});
    const IkResult r = ik.solve(target);
    EXPECT_EQ(status, r.status);
    EXPECT_EQ(Eigen::Vector3d(q1, q2, d), r.solutions.front().q);
  }
}

TEST(RrpEdges, ParametersWhoseReachOverflowsAreRefused) {
  RrpParameters p;
  p.L2 = 1e308;
  p.d_upper = 1e308;  // L2 + d_max = inf
  EXPECT_THROW(RrpIk{p}, Error);
  try {
    p.validate();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("overflows"), std::string::npos) << e.what();
  }
  RrpParameters q;
  q.L1 = 1e308;
  q.L2 = 1e308;  // |L1| + L2 + d_max = inf
  EXPECT_THROW(make_rrp_model(q), Error);
  RrpParameters ok;
  ok.L1 = std::numeric_limits<double>::max();  // huge, but every coordinate stays finite
  EXPECT_NO_THROW(ok.validate());
}

}  // namespace
}  // namespace armkin
