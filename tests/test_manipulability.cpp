// Manipulability and singularity: closed forms of the planar 2R arm, known singular poses of the
// PUMA 560 and UR5, sqrt(det(J J^T)) on redundant arms, and the degenerate cases (no NaN).
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <limits>
#include <numbers>

#include "armkin/error.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/manipulability.hpp"
#include "armkin/robots/registry.hpp"
#include "robot_catalog.hpp"

namespace armkin {
namespace {

constexpr double pi = std::numbers::pi;

Manipulability at(const Model& model, const Eigen::VectorXd& q) {
  Data data(model);
  forward_kinematics(model, data, q);
  return manipulability(model, data, model.tool_frame());
}

bool has_nan(const Manipulability& m) {
  return m.singular_values.hasNaN() || m.position_singular_values.hasNaN() ||
         std::isnan(m.yoshikawa) || std::isnan(m.position_yoshikawa) || std::isnan(m.condition) ||
         std::isnan(m.position_condition);
}

TEST(Manipulability, Planar2rPositionMeasureIsL1L2SinQ2) {
  const double L1 = 0.5, L2 = 0.4;  // the planar2r defaults
  const Model arm = make_builtin_robot("planar2r");
  std::mt19937_64 rng(testing::test_seed());
  for (int n = 0; n < testing::test_count(200); ++n) {
    const Eigen::VectorXd q = testing::random_configuration(arm, rng);
    const Manipulability m = at(arm, q);
    ASSERT_EQ(m.singular_values.size(), 2);
    ASSERT_EQ(m.position_singular_values.size(), 2);
    EXPECT_NEAR(m.position_yoshikawa, L1 * L2 * std::abs(std::sin(q[1])), 1e-14);
    // Full J rows (vx, vy, wz): det(J^T J) = (L1 L2 sin q2)^2 + |v1 - v2|^2, with v1 - v2 the
    // first link's velocity L1 (-sin q1, cos q1).
    EXPECT_NEAR(m.yoshikawa, std::sqrt(std::pow(L1 * L2 * std::sin(q[1]), 2) + L1 * L1), 1e-14);
    EXPECT_GE(m.condition, 1.0);
    EXPECT_FALSE(m.singular);
  }
  // Stretched out: the position block loses rank, the full Jacobian does not (w_z still moves).
  const Manipulability stretched = at(arm, Eigen::Vector2d(0.3, 0.0));
  EXPECT_TRUE(stretched.position_singular);
  EXPECT_EQ(stretched.position_rank, 1);
  EXPECT_NEAR(stretched.position_yoshikawa, 0.0, 1e-15);
  EXPECT_GT(stretched.position_condition, 1e12);
  EXPECT_FALSE(stretched.singular);
}

TEST(Manipulability, WristAndElbowSingularitiesOfPumaAndUr5AreFlagged) {
  const Model puma = make_builtin_robot("puma560");
  Eigen::VectorXd qz = Eigen::VectorXd::Zero(6);  // q5 = 0: axes 4 and 6 line up
  EXPECT_TRUE(at(puma, qz).singular);
  EXPECT_EQ(at(puma, qz).rank, 5);
  Eigen::VectorXd qn(6);
  qn << 0, pi / 4, pi, 0, pi / 4, 0;  // the toolbox's nominal, non-singular pose
  const Manipulability nominal = at(puma, qn);
  EXPECT_FALSE(nominal.singular);
  EXPECT_EQ(nominal.rank, 6);
  EXPECT_TRUE(std::isfinite(nominal.condition));

  const Model ur5 = make_builtin_robot("ur5");
  Eigen::VectorXd q(6);
  q << 0.3, -1.0, 1.2, -0.5, 0.0, 0.7;  // q5 = 0: wrist singularity
  EXPECT_TRUE(at(ur5, q).singular);
  q << 0.3, -1.0, 0.0, -0.5, 1.0, 0.7;  // q3 = 0: elbow stretched
  EXPECT_TRUE(at(ur5, q).singular);
  q << 0.3, -1.0, 1.2, -0.5, 1.0, 0.7;
  EXPECT_FALSE(at(ur5, q).singular);
  EXPECT_FALSE(has_nan(at(ur5, q)));
}

TEST(Manipulability, YoshikawaIsSqrtDetJJtForRedundantArms) {
  const Model iiwa = load_urdf_file(testing::robot_file("iiwa14.urdf"), {"base", "iiwa_link_7"});
  std::mt19937_64 rng(testing::test_seed());
  for (int n = 0; n < testing::test_count(200); ++n) {
    const Eigen::VectorXd q = testing::random_configuration(iiwa, rng);
    Data data(iiwa);
    forward_kinematics(iiwa, data, q);
    const Jacobian J = frame_jacobian(iiwa, data, iiwa.tool_frame());
    const Manipulability m = manipulability(J);
    ASSERT_EQ(m.singular_values.size(), 6);
    const double w = std::sqrt((J * J.transpose()).determinant());
    EXPECT_NEAR(m.yoshikawa, w, 1e-12 * std::max(1.0, w));
    const Eigen::Matrix3d JJt = J.topRows<3>() * J.topRows<3>().transpose();
    EXPECT_NEAR(m.position_yoshikawa, std::sqrt(JJt.determinant()), 1e-12);
    EXPECT_NEAR(m.condition, m.singular_values[0] / m.singular_values[5], 1e-9 * m.condition);
    // Singular values do not depend on the axes the Jacobian is written in.
    const Manipulability local =
        manipulability(frame_jacobian(iiwa, data, iiwa.tool_frame(), JacobianFrame::local));
    EXPECT_LT((local.singular_values - m.singular_values).norm(), 1e-12);
  }
}

TEST(Manipulability, DegenerateJacobiansGiveInfiniteConditionAndNoNan) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Jacobian J = Jacobian::Zero(6, 3);
  Manipulability zero = manipulability(J);
  EXPECT_EQ(zero.condition, inf);
  EXPECT_EQ(zero.position_condition, inf);
  EXPECT_EQ(zero.yoshikawa, 0.0);
  EXPECT_EQ(zero.rank, 0);
  EXPECT_TRUE(zero.singular);
  EXPECT_FALSE(has_nan(zero));

  J.col(0) << 1, 0, 0, 0, 0, 1;
  J.col(1) << 0, 1, 0, 0, 0, 0;  // column 2 stays zero: a joint that moves nothing
  const Manipulability lame = manipulability(J);
  EXPECT_EQ(lame.singular_values[2], 0.0);
  EXPECT_EQ(lame.condition, inf);
  EXPECT_EQ(lame.rank, 2);
  EXPECT_TRUE(lame.singular);
  EXPECT_FALSE(has_nan(lame));

  const Manipulability none = manipulability(Jacobian(6, 0));
  EXPECT_EQ(none.singular_values.size(), 0);
  EXPECT_EQ(none.condition, inf);
  EXPECT_EQ(none.yoshikawa, 0.0);
  EXPECT_TRUE(none.singular);

  J(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)manipulability(J), Error);
}

TEST(Manipulability, ThresholdIsRelativeToTheLargestSingularValue) {
  Jacobian J = Jacobian::Zero(6, 6);
  J.diagonal() << 1, 1, 1, 1, 1, 2e-6 * 0.999;
  EXPECT_FALSE(manipulability(J).singular);  // 1.998e-6 > 1e-6 * 1
  J.diagonal()[5] = 0.5e-6;
  EXPECT_TRUE(manipulability(J).singular);
  // Scaling every entry (metres to millimetres, say) changes nothing.
  EXPECT_TRUE(manipulability(J * 1000.0).singular);
  EXPECT_NEAR(manipulability(J * 1000.0).condition, manipulability(J).condition, 1e-3);
}

}  // namespace
}  // namespace armkin
