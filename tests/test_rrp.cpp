// The seed's RRP arm: its homework tables, round trips, every branch and singular case.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <random>

#include "armkin/error.hpp"
#include "armkin/ik/rrp.hpp"
#include "armkin/ik/rrp_batch.hpp"
#include "armkin/jacobian.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/robots/rrp.hpp"

namespace armkin {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::Vector3d seed_q(double t1_deg, double t2_deg, double d_mm) {
  return {t1_deg * kDeg, t2_deg * kDeg, d_mm * 1e-3};
}

Eigen::Vector3d tool_position(const Model& m, const Eigen::Vector3d& q) {
  Data data(m);
  forward_kinematics(m, data, q);
  return data.T_root_frame[static_cast<size_t>(m.tool_frame())].translation();
}

long env_or(const char* name, long fallback) {
  const char* value = std::getenv(name);
  return value ? std::strtol(value, nullptr, 10) : fallback;
}

// Question 1: FK of three configurations, the seed's printed values truncated to 4 decimals (mm).
TEST(RrpSeed, Question1ForwardKinematics) {
  const Model m = make_rrp_model();
  struct Row {
    Eigen::Vector3d q, expected_mm;
  };
  const Row rows[] = {
      {seed_q(130, 10, 20), {-241.4101, -202.5671, 365.5674}},
      {seed_q(30, 50, 80), {-122.1296, 211.5347, 601.0969}},
      {seed_q(90, 20, 250), {-516.8309, 0.0, 498.1111}},
  };
  for (const Row& row : rows) {
    const Eigen::Vector3d p_mm = tool_position(m, row.q) * 1e3;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(p_mm[i], row.expected_mm[i], 1e-4) << "axis " << i;
    EXPECT_NEAR((rrp_tool_position(RrpParameters{}, row.q) * 1e3 - p_mm).norm(), 0.0, 1e-12);
  }
}

// Question 2: IK of the seed's three points and of Question 1's positions, printed to 3 decimals.
TEST(RrpSeed, Question2InverseKinematics) {
  const RrpIk ik(RrpParameters{});
  struct Row {
    Eigen::Vector3d p_mm;
    double t1, t2, d;
  };
  const Row rows[] = {
      {{68.4, 12.0, 703.9}, -80.049, 80.001, 99.975},
      {{298.5, -250.5, 535.0}, -130.003, 30.002, 149.975},
      {{184.9, 139.3, 86.3}, -53.006, -44.018, 21.923},
      {{-241.4101, -202.5671, 365.5674}, 130.000, 10.000, 20.000},
      {{-122.1296, 211.5347, 601.0969}, 30.000, 50.000, 80.000},
      {{-516.8309, 0.0, 498.1111}, 90.000, 20.000, 250.000},
  };
  for (const Row& row : rows) {
    const IkResult r = ik.solve(row.p_mm * 1e-3);
    ASSERT_EQ(r.status, IkStatus::solved) << r.message;
    const IkSolution& s = r.solutions.front();
    EXPECT_TRUE(s.valid);
    EXPECT_NEAR(s.q[0] / kDeg, row.t1, 1e-3);
    EXPECT_NEAR(s.q[1] / kDeg, row.t2, 1e-3);
    EXPECT_NEAR(s.q[2] * 1e3, row.d, 1e-3);
    EXPECT_LT(s.position_error, 1e-12);
  }
}

// FK -> IK -> FK over random in-limit configurations: residual below 1e-9 mm and q among the
// solutions. ARMKIN_TEST_SEED and ARMKIN_TEST_COUNT override the defaults.
TEST(RrpProperty, RoundTripContainsConfiguration) {
  const RrpParameters p;
  const Model m = make_rrp_model(p);
  const RrpIk ik(p);
  Data data(m);
  std::mt19937_64 rng(static_cast<uint64_t>(env_or("ARMKIN_TEST_SEED", 20231110)));
  std::uniform_real_distribution<double> t1(p.theta1_lower, p.theta1_upper);
  std::uniform_real_distribution<double> t2(p.theta2_lower, p.theta2_upper);
  std::uniform_real_distribution<double> d(p.d_lower, p.d_upper);
  const long count = env_or("ARMKIN_TEST_COUNT", 100000);
  long failures = 0;
  for (long i = 0; i < count && failures < 10; ++i) {
    const Eigen::Vector3d q(t1(rng), t2(rng), d(rng));
    forward_kinematics(m, data, q);
    const Eigen::Vector3d target = data.T_root_frame[3].translation();
    const IkResult r = ik.solve(target);
    bool ok = r.status == IkStatus::solved;
    bool contains = false;
    for (const IkSolution& s : r.solutions) {
      if (!s.valid) continue;
      const Eigen::Vector3d fk = tool_position(m, s.q);
      ok = ok && (fk - target).norm() * 1e3 < 1e-9;
      // Near theta1 = +-pi both representations are valid; compare angles modulo 2 pi.
      const double dt1 = std::remainder(s.q[0] - q[0], 2 * std::numbers::pi);
      contains = contains || (std::abs(dt1) < 1e-9 && std::abs(s.q[1] - q[1]) < 1e-9 &&
                              std::abs(s.q[2] - q[2]) < 1e-12);
    }
    if (!ok || !contains) {
      ++failures;
      ADD_FAILURE() << "q = " << q.transpose() << " status " << to_string(r.status);
    }
  }
}

TEST(RrpIk, ReturnsBothBranchesPrincipalFirst) {
  const RrpIk ik(RrpParameters{});
  const IkResult r = ik.solve(Eigen::Vector3d(0.1, 0.3, 0.5));
  ASSERT_EQ(r.status, IkStatus::solved);
  ASSERT_EQ(r.solutions.size(), 2u);
  EXPECT_TRUE(r.solutions[0].valid);
  EXPECT_FALSE(r.solutions[1].valid);  // theta2 mirrored beyond +-90 deg
  EXPECT_NEAR(r.solutions[0].q[0], std::atan2(-0.1, 0.3), 1e-15);
  EXPECT_NEAR(std::remainder(r.solutions[1].q[0] - r.solutions[0].q[0], 2 * std::numbers::pi),
              std::numbers::pi, 1e-12);
  EXPECT_NEAR(r.solutions[1].q[1], std::numbers::pi - r.solutions[0].q[1], 1e-12);
  for (const auto& s : r.solutions) EXPECT_LT(s.position_error, 1e-15);
}

TEST(RrpIk, WideShoulderLimitsMakeBothBranchesValid) {
  RrpParameters p;
  p.theta2_lower = -std::numbers::pi;
  p.theta2_upper = std::numbers::pi;
  const IkResult r = RrpIk(p).solve(Eigen::Vector3d(0.1, 0.3, 0.5));
  ASSERT_EQ(r.solutions.size(), 2u);
  EXPECT_TRUE(r.solutions[0].valid && r.solutions[1].valid);
  // A seed near the mirrored branch puts it first.
  const IkResult seeded = RrpIk(p).solve(Eigen::Vector3d(0.1, 0.3, 0.5), r.solutions[1].q);
  EXPECT_EQ(seeded.solutions.front().q, r.solutions[1].q);
}

TEST(RrpIk, OnBaseAxisIsSingularWithTheta1FromSeed) {
  const RrpIk ik(RrpParameters{});
  const IkResult above = ik.solve(Eigen::Vector3d(0, 0, 0.31 + 0.45));
  ASSERT_EQ(above.status, IkStatus::singular);
  EXPECT_NE(above.message.find("theta1 is free"), std::string::npos);
  ASSERT_EQ(above.solutions.size(), 1u);
  EXPECT_EQ(above.solutions[0].q[0], 0.0);
  EXPECT_NEAR(above.solutions[0].q[1], std::numbers::pi / 2, 1e-15);
  EXPECT_NEAR(above.solutions[0].q[2], 0.15, 1e-15);
  const IkResult seeded = ik.solve(Eigen::Vector3d(0, 0, 0.31 - 0.45), Eigen::Vector3d(0.7, 0, 0));
  ASSERT_EQ(seeded.status, IkStatus::singular);
  EXPECT_EQ(seeded.solutions[0].q[0], 0.7);
  EXPECT_NEAR(seeded.solutions[0].q[1], -std::numbers::pi / 2, 1e-15);
  // Within the documented tolerance of the axis counts as on it.
  EXPECT_EQ(ik.solve(Eigen::Vector3d(1e-13, 0, 0.9)).status, IkStatus::singular);
  EXPECT_EQ(ik.solve(Eigen::Vector3d(1e-9, 0, 0.9)).status, IkStatus::solved);
}

TEST(RrpIk, ShoulderWithRetractedBoomIsSingular) {
  RrpParameters p;
  p.d_lower = -p.L2;  // the boom can retract fully into the shoulder
  const IkResult r = RrpIk(p).solve(Eigen::Vector3d(0, 0, p.L1), Eigen::Vector3d(0.2, 0.3, 0.0));
  ASSERT_EQ(r.status, IkStatus::singular);
  EXPECT_NE(r.message.find("theta1 and theta2 are free"), std::string::npos);
  EXPECT_EQ(r.solutions[0].q, Eigen::Vector3d(0.2, 0.3, -p.L2));
}

TEST(RrpIk, UnreachableSaysByHowMuch) {
  const RrpIk ik(RrpParameters{});
  const IkResult outer = ik.solve(Eigen::Vector3d(0, 0.7, 0.31));  // 0.1 m beyond 0.6 m
  EXPECT_EQ(outer.status, IkStatus::unreachable);
  EXPECT_NEAR(outer.distance_outside, 0.1, 1e-12);
  EXPECT_TRUE(outer.solutions.empty());
  EXPECT_NE(outer.message.find("100 mm beyond"), std::string::npos) << outer.message;
  const IkResult inner = ik.solve(Eigen::Vector3d(0, 0.2, 0.31));
  EXPECT_EQ(inner.status, IkStatus::unreachable);
  EXPECT_NEAR(inner.distance_outside, 0.1, 1e-12);
  EXPECT_NE(inner.message.find("inside the inner sphere"), std::string::npos);
  EXPECT_EQ(ik.solve(Eigen::Vector3d(0, 0.0, 0.31)).status, IkStatus::unreachable);  // shoulder
}

TEST(RrpIk, BoundariesWithinToleranceAreReached) {
  const RrpIk ik(RrpParameters{});
  const IkResult outer = ik.solve(Eigen::Vector3d(0, 0.6 + 5e-13, 0.31));
  ASSERT_EQ(outer.status, IkStatus::solved);
  EXPECT_EQ(outer.solutions[0].q[2], 0.3);  // clamped to d_max, not beyond
  const IkResult inner = ik.solve(Eigen::Vector3d(0, 0.3 - 5e-13, 0.31));
  ASSERT_EQ(inner.status, IkStatus::solved);
  EXPECT_EQ(inner.solutions[0].q[2], 0.0);
}

TEST(RrpIk, OutsideLimitsNamesTheLimits) {
  RrpParameters p;
  p.theta2_lower = 0.0;  // the boom cannot point below the horizon
  const IkResult r = RrpIk(p).solve(Eigen::Vector3d(0, 0.4, 0.1));
  EXPECT_EQ(r.status, IkStatus::outside_limits);
  ASSERT_FALSE(r.solutions.empty());
  for (const auto& s : r.solutions) EXPECT_FALSE(s.valid);
  EXPECT_NE(r.message.find("limits"), std::string::npos);
}

TEST(RrpIk, ReversedBoomGivesFourBranches) {
  RrpParameters p;
  p.d_lower = -0.8;  // L2 + d may go negative: the boom passes through the shoulder
  p.theta2_lower = -std::numbers::pi;
  p.theta2_upper = std::numbers::pi;
  const IkResult r = RrpIk(p).solve(Eigen::Vector3d(0.1, 0.2, 0.5));
  ASSERT_EQ(r.status, IkStatus::solved);
  ASSERT_EQ(r.solutions.size(), 4u);
  for (const auto& s : r.solutions) {
    EXPECT_TRUE(s.valid);
    EXPECT_LT(s.position_error, 1e-15);
  }
}

TEST(RrpIk, WideTheta1LimitsListEveryRepresentation) {
  RrpParameters p;
  p.theta1_lower = -2 * std::numbers::pi;
  p.theta1_upper = 2 * std::numbers::pi;
  const IkResult r = RrpIk(p).solve(Eigen::Vector3d(0.1, 0.3, 0.5));
  int valid = 0;
  for (const auto& s : r.solutions) valid += s.valid;
  EXPECT_EQ(valid, 2);  // theta1 and theta1 - 2 pi on the principal branch
}

TEST(RrpIk, NonFiniteInputIsInvalidAndNeverNaN) {
  const RrpIk ik(RrpParameters{});
  for (double bad : {kNaN, kInf, -kInf}) {
    const IkResult r = ik.solve(Eigen::Vector3d(bad, 0.2, 0.3));
    EXPECT_EQ(r.status, IkStatus::invalid_input);
    EXPECT_TRUE(r.solutions.empty());
  }
  // A NaN seed is ignored, not propagated.
  const IkResult r = ik.solve(Eigen::Vector3d(0, 0, 0.9), Eigen::Vector3d(kNaN, kNaN, kNaN));
  ASSERT_FALSE(r.solutions.empty());
  EXPECT_TRUE(r.solutions[0].q.allFinite());
  // Huge and tiny coordinates.
  EXPECT_EQ(ik.solve(Eigen::Vector3d(1e300, 1e300, 1e300)).status, IkStatus::unreachable);
  EXPECT_TRUE(std::isfinite(ik.solve(Eigen::Vector3d(1e300, 1e300, 1e300)).distance_outside));
  EXPECT_EQ(ik.solve(Eigen::Vector3d(4e-324, 0.45, 0.31)).status, IkStatus::solved);
}

TEST(RrpParameters, ValidatesAndSetsByName) {
  RrpParameters p;
  p.set("L1", 0.5);
  EXPECT_EQ(p.L1, 0.5);
  EXPECT_THROW(p.set("L3", 1.0), Error);
  p.d_lower = 1.0;
  p.d_upper = 0.0;
  EXPECT_THROW(p.validate(), Error);
  p = RrpParameters{};
  p.L2 = kNaN;
  EXPECT_THROW(make_rrp_model(p), Error);
}

TEST(RrpDetect, FindsTheArmInsideARotatedRenamedModel) {
  // The RRP arm mounted on a tilted plate, its shoulder axis flipped and its boom raised 30 deg at
  // zero, with names unlike the built-in one.
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  mount.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  mount.translation() = Eigen::Vector3d(0.1, -0.2, 0.05);
  Eigen::Isometry3d shoulder = Eigen::Isometry3d::Identity();
  shoulder.translation() = Eigen::Vector3d(0, 0, 0.4);
  shoulder.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Isometry3d boom = Eigen::Isometry3d::Identity();
  boom.translation() = 0.25 * Eigen::Vector3d(0, std::cos(0.5), std::sin(0.5));
  ModelBuilder b("odd", "world");
  b.add_joint("plate", JointType::fixed, "world", "plate", mount)
      .add_joint("yaw", JointType::revolute, "plate", "l1", Eigen::Isometry3d::Identity(),
                 Eigen::Vector3d::UnitZ(), -3, 3)
      .add_joint("pitch", JointType::revolute, "l1", "l2", shoulder, -Eigen::Vector3d::UnitX(), -1,
                 1.2)
      .add_joint("ext", JointType::prismatic, "l2", "l3", boom,
                 Eigen::Vector3d(0, std::cos(0.5), std::sin(0.5)), 0, 0.3)
      .add_joint("flange", JointType::fixed, "l3", "tip", Eigen::Isometry3d::Identity());
  const Model m = std::move(b).build();
  const auto structure = detect_rrp(m, m.tool_frame());
  ASSERT_TRUE(structure.has_value());
  EXPECT_NEAR(structure->parameters.L1, 0.4, 1e-12);
  EXPECT_NEAR(structure->parameters.L2, 0.25, 1e-12);
  const RrpIk ik(*structure);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d q(-3 + 6 * u(rng), -1 + 2.2 * u(rng), 0.3 * u(rng));
    const Eigen::Vector3d target = tool_position(m, q);
    const IkResult r = ik.solve(target);
    ASSERT_TRUE(r.ok()) << r.message;
    bool contains = false;
    for (const auto& s : r.solutions) {
      if (!s.valid) continue;
      EXPECT_TRUE(within_limits(m, s.q));
      EXPECT_LT((tool_position(m, s.q) - target).norm(), 1e-12);
      contains = contains || (s.q - q).norm() < 1e-9;
    }
    EXPECT_TRUE(contains) << q.transpose();
  }
  // Not an RRP arm: a 2R chain, or a boom off the shoulder point.
  ModelBuilder planar("planar", "base");
  planar.add_joint("a", JointType::revolute, "base", "l1", Eigen::Isometry3d::Identity())
      .add_joint("b", JointType::revolute, "l1", "l2", shoulder, Eigen::Vector3d::UnitX())
      .add_joint("c", JointType::revolute, "l2", "l3", boom, Eigen::Vector3d::UnitX());
  const Model not_rrp = std::move(planar).build();
  EXPECT_FALSE(detect_rrp(not_rrp, not_rrp.tool_frame()).has_value());
}

TEST(RrpJacobian, MatchesClosedFormAndVanishesAtSingularities) {
  const RrpParameters p;
  const Model m = make_rrp_model(p);
  Data data(m);
  const Eigen::Vector3d q(0.3, 0.4, 0.1);
  forward_kinematics(m, data, q);
  const Jacobian J = frame_jacobian(m, data, m.tool_frame());
  // Central differences of the closed-form position.
  for (int c = 0; c < 3; ++c) {
    Eigen::Vector3d dq = Eigen::Vector3d::Zero();
    dq[c] = 1e-6;
    const Eigen::Vector3d fd = (rrp_tool_position(p, q + dq) - rrp_tool_position(p, q - dq)) / 2e-6;
    EXPECT_NEAR((J.col(c).head<3>() - fd).norm(), 0.0, 1e-8) << "column " << c;
  }
  // det of the position block = (L2 + d)^2 cos(theta2): zero with the boom vertical.
  const double reach = p.L2 + q[2];
  EXPECT_NEAR(J.topRows<3>().determinant(), reach * reach * std::cos(q[1]), 1e-12);
  forward_kinematics(m, data, Eigen::Vector3d(0.3, std::numbers::pi / 2, 0.1));
  EXPECT_NEAR(frame_jacobian(m, data, m.tool_frame()).topRows<3>().determinant(), 0.0, 1e-15);
}

}  // namespace
}  // namespace armkin

namespace armkin {
namespace {

TEST(RrpBatch, AgreesWithScalarSolveEverywhere) {
  RrpParameters p;
  p.theta1_lower = -2.5;  // so that some in-reach targets fall outside the limits
  const RrpIk ik(p);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  const size_t n = 20000;
  std::vector<double> x(n), y(n), z(n), t1(n), t2(n), d(n);
  for (size_t i = 0; i < n; ++i) {
    x[i] = u(rng);
    y[i] = i % 10 == 0 ? 0.0 : u(rng);
    z[i] = 0.31 + u(rng);
    if (i % 97 == 0) x[i] = 0.0;  // some on the base axis
  }
  x[1] = std::numeric_limits<double>::quiet_NaN();
  std::vector<IkStatus> status(n);
  rrp_ik_batch(ik, {x, y, z}, {t1, t2, d}, status);
  std::vector<double> fx(n), fy(n), fz(n);
  rrp_fk_batch(p, {t1, t2, d}, {fx, fy, fz});
  int solved = 0;
  for (size_t i = 0; i < n; ++i) {
    const IkResult r = ik.solve(Eigen::Vector3d(x[i], y[i], z[i]));
    ASSERT_EQ(status[i], r.status) << i;
    const Eigen::Vector3d q(t1[i], t2[i], d[i]);
    ASSERT_TRUE(q.allFinite());
    if (r.solutions.empty()) {
      EXPECT_EQ(q, Eigen::Vector3d::Zero());
      continue;
    }
    // The vectorised fast path: within 1e-12 of solve()'s std::atan2 / std::hypot values
    // (angles relative to themselves, d to the reach); tests/test_rrp_batch.cpp has the rest.
    const Eigen::Vector3d s = r.solutions.front().q;
    EXPECT_LE(std::abs(q[0] - s[0]), 1e-12 * std::abs(s[0])) << i;
    EXPECT_LE(std::abs(q[1] - s[1]), 1e-12 * std::abs(s[1])) << i;
    EXPECT_LE(std::abs(q[2] - s[2]), 1e-12 * std::abs(p.L2 + s[2])) << i;
    if (r.ok()) {
      ++solved;
      EXPECT_LT(std::hypot(fx[i] - x[i], fy[i] - y[i], fz[i] - z[i]), 1e-12);
    }
  }
  EXPECT_GT(solved, 1000);
  EXPECT_THROW(rrp_ik_batch(ik, {x, y, z}, {t1, t2, std::span<double>(d).first(3)}, status), Error);
}

}  // namespace
}  // namespace armkin
