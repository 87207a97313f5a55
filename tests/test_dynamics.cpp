// Dynamics properties on built-in, DH and URDF models: inertias merged across fixed joints,
// the mass matrix symmetric positive definite and consistent with inverse dynamics, gravity as
// the gradient of the potential energy, payloads and tool wrenches through the Jacobian, mimic
// joints as a gear, the PUMA 560 against Corke's published figures, and bad input.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "armkin/dynamics/algorithms.hpp"
#include "armkin/dynamics/payload.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/jacobian.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/robots/dh_arms.hpp"
#include "armkin/robots/registry.hpp"
#include "armkin/robots/rrp.hpp"
#include "robot_catalog.hpp"

namespace armkin {
namespace {

using testing::error_of;

/// Inline URDF whose joint axes are no coordinate axes (revolute, prismatic, revolute), with
/// tilted origins and off-diagonal inertias: the algorithms' general-axis paths.
const char* const kObliqueUrdf = R"(<robot name="oblique">
  <link name="base"/>
  <link name="a"><inertial><origin xyz="0.1 0.05 0.2" rpy="0.3 -0.2 0.1"/><mass value="3"/>
    <inertia ixx="0.05" ixy="0.004" ixz="-0.002" iyy="0.04" iyz="0.003" izz="0.03"/></inertial></link>
  <link name="b"><inertial><origin xyz="0 0.1 0.05"/><mass value="2"/>
    <inertia ixx="0.02" ixy="0" ixz="0.001" iyy="0.03" iyz="0" izz="0.01"/></inertial></link>
  <link name="c"><inertial><origin xyz="0.05 0 0.1" rpy="0 0.4 0"/><mass value="1"/>
    <inertia ixx="0.004" ixy="0.0005" ixz="0" iyy="0.005" iyz="0" izz="0.006"/></inertial></link>
  <joint name="r1" type="revolute"><parent link="base"/><child link="a"/><origin xyz="0 0 0.3" rpy="0.2 0 0"/>
    <axis xyz="0.6 0 0.8"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="p2" type="prismatic"><parent link="a"/><child link="b"/><origin xyz="0.3 0 0.1" rpy="0 0.5 0.2"/>
    <axis xyz="0 0.6 0.8"/><limit lower="-0.2" upper="0.2" effort="1" velocity="1"/></joint>
  <joint name="r3" type="revolute"><parent link="b"/><child link="c"/><origin xyz="0 0.2 0"/>
    <axis xyz="0.57735 0.57735 0.57735"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>)";

/// Models with inertias of every source: built in (RRP with its prismatic boom, PUMA 560) and
/// URDF (UR5, Panda, iiwa14, PR2's prismatic torso, the oblique axes above).
std::vector<Model> dynamics_models() {
  std::vector<Model> models = {make_builtin_robot("rrp"), make_builtin_robot("puma560")};
  models.push_back(load_urdf_file(testing::robot_file("ur5.urdf"), {"base_link", "tool0"}));
  models.push_back(
      load_urdf_file(testing::robot_file("panda.urdf"), {"panda_link0", "panda_hand_tcp"}));
  models.push_back(load_urdf_file(testing::robot_file("iiwa14.urdf"), {"base", "iiwa_link_7"}));
  models.push_back(
      load_urdf_file(testing::robot_file("pr2.urdf"), {"base_link", "r_gripper_tool_frame"}));
  models.push_back(load_urdf_string(kObliqueUrdf, {"base", "c"}));
  return models;
}

double scale(const Eigen::MatrixXd& m) {
  return std::max(1.0, m.cwiseAbs().maxCoeff());
}

TEST(Dynamics, MassMatrixSymmetricPositiveDefiniteAndConsistentWithRnea) {
  const int count = testing::test_count(100);
  for (const Model& model : dynamics_models()) {
    DynamicsData data(model);
    std::mt19937_64 rng(testing::test_seed());
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    for (int k = 0; k < count; ++k) {
      const Eigen::VectorXd q = testing::random_configuration(model, rng);
      Eigen::VectorXd qd(model.dof()), qdd(model.dof());
      for (int i = 0; i < model.dof(); ++i) qd[i] = u(rng), qdd[i] = u(rng);
      const Eigen::MatrixXd M = mass_matrix(model, data, q);
      EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-14 * scale(M)) << model.name();
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M);
      EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0) << model.name();
      // tau = M qdd + C qd + g, each term from its own call (each returns data.tau: copy it).
      const Eigen::VectorXd tau = inverse_dynamics(model, data, q, qd, qdd);
      const Eigen::VectorXd coriolis = coriolis_torques(model, data, q, qd);
      const Eigen::VectorXd gravity = gravity_torques(model, data, q);
      const Eigen::VectorXd rebuilt = M * qdd + coriolis + gravity;
      EXPECT_LT((tau - rebuilt).cwiseAbs().maxCoeff(), 1e-10 * scale(tau)) << model.name();
      // Forward dynamics inverts inverse dynamics.
      const Eigen::VectorXd back = forward_dynamics(model, data, q, qd, tau);
      EXPECT_LT((back - qdd).cwiseAbs().maxCoeff(), 1e-10) << model.name();
      // Kinetic energy is 1/2 qd^T M qd.
      EXPECT_NEAR(kinetic_energy(model, data, q, qd), 0.5 * qd.dot(M * qd), 1e-12 * scale(M));
    }
  }
}

// Every other state under an oblique gravity (data.gravity_root is settable); the gravity-only
// path agrees with full inverse dynamics at rest.
TEST(Dynamics, GravityTorquesAreTheGradientOfPotentialEnergy) {
  const int count = testing::test_count(20);
  for (const Model& model : dynamics_models()) {
    DynamicsData data(model);
    std::mt19937_64 rng(testing::test_seed() + 1);
    for (int k = 0; k < count; ++k) {
      data.gravity_root = k % 2 ? Eigen::Vector3d(2.0, -3.0, -8.5) : Eigen::Vector3d(0, 0, -9.81);
      const Eigen::VectorXd q = testing::random_configuration(model, rng);
      const Eigen::VectorXd g = gravity_torques(model, data, q);
      const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.dof());
      EXPECT_LT((inverse_dynamics(model, data, q, zero, zero) - g).cwiseAbs().maxCoeff(),
                1e-12 * std::max(1.0, g.cwiseAbs().maxCoeff()))
          << model.name();
      for (int i = 0; i < model.dof(); ++i) {
        constexpr double h = 1e-6;
        Eigen::VectorXd qp = q, qm = q;
        qp[i] += h;
        qm[i] -= h;
        const double dV =
            (potential_energy(model, data, qp) - potential_energy(model, data, qm)) / (2 * h);
        EXPECT_NEAR(g[i], dV, 1e-6 * std::max(1.0, std::abs(g[i])))
            << model.name() << " joint " << i;
      }
    }
  }
}

// Corke, "Robotics, Vision and Control" (2011), section 9.2: p560.gravload(qz) and
// p560.gravload(qn), printed to 4 decimals (N m), gravity 9.81 m/s^2.
TEST(Dynamics, Puma560GravityTorquesMatchCorke) {
  const Model model = make_builtin_robot("puma560");
  DynamicsData data(model);
  const double pi = std::numbers::pi;
  Eigen::VectorXd qz = Eigen::VectorXd::Zero(6), qn(6);
  qn << 0, pi / 4, pi, 0, pi / 4, 0;
  Eigen::VectorXd expected_z(6), expected_n(6);
  expected_z << 0, 37.4837, 0.2489, 0, 0, 0;
  expected_n << 0, 31.6399, 6.0351, 0, 0.0283, 0;
  EXPECT_LT((gravity_torques(model, data, qz) - expected_z).cwiseAbs().maxCoeff(), 5e-5)
      << gravity_torques(model, data, qz).transpose();
  EXPECT_LT((gravity_torques(model, data, qn) - expected_n).cwiseAbs().maxCoeff(), 5e-5)
      << gravity_torques(model, data, qn).transpose();
  EXPECT_NEAR(total_mass(model), 17.4 + 4.8 + 0.82 + 0.34 + 0.09, 1e-12);
  // M(0, 0) holds link 1's 0.35 kg m^2 about the base axis plus the rest of the arm; the last
  // joint moves only link 6 about its own z axis through its centre: M(5, 5) = its Izz.
  const Eigen::MatrixXd M = mass_matrix(model, data, qz);
  EXPECT_GT(M(0, 0), 0.35);
  EXPECT_NEAR(M(5, 5), 0.04e-3, 1e-15);
}

// The RRP arm's boom: the prismatic joint holds the boom's weight along it, the shoulder the
// moment of tube and boom, in closed form.
TEST(Dynamics, RrpGravityInClosedForm) {
  RrpParameters p;
  const Model model = make_rrp_model(p);
  DynamicsData data(model);
  for (const double t2 : {-1.2, -0.3, 0.0, 0.7}) {
    for (const double d : {0.0, 0.12, 0.3}) {
      const Eigen::Vector3d q(0.4, t2, d);
      const Eigen::VectorXd g = gravity_torques(model, data, q);
      const double moment = 9.81 * std::cos(t2) * (p.m_tube * p.L2 / 2 + p.m_boom * (p.L2 / 2 + d));
      EXPECT_NEAR(g[0], 0.0, 1e-12);
      EXPECT_NEAR(g[1], moment, 1e-12);
      EXPECT_NEAR(g[2], 9.81 * std::sin(t2) * p.m_boom, 1e-12);
    }
  }
  RrpParameters heavy = p;
  heavy.set("m_boom", 3.0);
  EXPECT_NEAR(total_mass(make_rrp_model(heavy)), p.m_column + p.m_tube + 3.0, 1e-12);
  heavy.m_tube = -1;
  EXPECT_CONTAINS(error_of([&] { (void)make_rrp_model(heavy); }), "expected a mass >= 0");
}

// A payload at the tool and a wrench at the tool act through the tool Jacobian.
TEST(Dynamics, PayloadAndToolWrenchActThroughTheJacobian) {
  for (const Model& model : dynamics_models()) {
    Inertia payload;
    payload.mass = 2.5;
    const Model loaded = with_payload(model, payload);
    EXPECT_NEAR(total_mass(loaded), total_mass(model) + 2.5, 1e-12);
    DynamicsData data(model), data_loaded(loaded);
    Data kin(model);
    std::mt19937_64 rng(5);
    for (int k = 0; k < 10; ++k) {
      const Eigen::VectorXd q = testing::random_configuration(model, rng);
      forward_kinematics(model, kin, q);
      const Jacobian J = frame_jacobian(model, kin, model.tool_frame());
      const Eigen::VectorXd g0 = gravity_torques(model, data, q);
      // The payload's weight m g pulls at the tool origin: tau += -J_v^T m g.
      const Eigen::VectorXd expected = g0 - J.topRows<3>().transpose() * (2.5 * data.gravity_root);
      EXPECT_LT((gravity_torques(loaded, data_loaded, q) - expected).cwiseAbs().maxCoeff(), 1e-10)
          << model.name();
      // A wrench w applied to the tool by the environment: tau -= J^T w.
      Eigen::Matrix<double, 6, 1> w;
      w << 3, -2, 5, 0.4, -0.1, 0.7;
      data.wrench_tool_root = w;
      const Eigen::VectorXd pushed = gravity_torques(model, data, q);
      data.wrench_tool_root.setZero();
      EXPECT_LT((pushed - (g0 - J.transpose() * w)).cwiseAbs().maxCoeff(), 1e-10) << model.name();
    }
  }
}

// Inline URDF: a moving link with a gripper fixed to it off the chain (counts), a sensor behind
// a moving joint off the chain (left out), a link without <inertial> and a mimic on the chain.
std::string branchy_urdf(bool mimic) {
  return std::string(R"(<robot name="branchy">
  <link name="base"><inertial><mass value="9"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="arm"><inertial><origin xyz="0.2 0 0" rpy="0 0.3 0"/><mass value="2"/>
    <inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial></link>
  <link name="gripper"><inertial><origin xyz="0 0.05 0" rpy="0.2 0 0.1"/><mass value="0.5"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.003"/></inertial></link>
  <link name="sensor"><inertial><mass value="4"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="fore"><inertial><origin xyz="0.1 0 0.02"/><mass value="1"/>
    <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.006"/></inertial></link>
  <link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="grip" type="fixed"><parent link="arm"/><child link="gripper"/><origin xyz="0.3 0 0.1" rpy="0 0 0.5"/></joint>
  <joint name="pan" type="revolute"><parent link="gripper"/><child link="sensor"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="arm"/><child link="fore"/><origin xyz="0.4 0 0" rpy="0.4 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>)") +
         (mimic ? R"(<mimic joint="j1" multiplier="-0.5" offset="0.2"/>)" : "") + R"(</joint>
  <joint name="j3" type="prismatic"><parent link="fore"/><child link="tip"/><origin xyz="0.3 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.2" effort="1" velocity="1"/></joint>
</robot>)";
}

TEST(Dynamics, UrdfInertiasMergeFixedLinksAndLeaveOutMovingBranches) {
  const Model model = load_urdf_string(branchy_urdf(false), {"base", "tip"});
  EXPECT_TRUE(model.has_inertias());
  EXPECT_FALSE(model.inertia(model.frame_index("tip")).has_value());
  const Inertia& arm = *model.inertia(model.frame_index("arm"));
  EXPECT_NEAR(arm.mass, 2.5, 1e-15);  // the gripper counts, the sensor (behind "pan") does not
  EXPECT_NEAR(total_mass(model), 9 + 2.5 + 1, 1e-12);
  EXPECT_NEAR(moving_mass(model), 2.5 + 1, 1e-12);
  // The merged centre: (2 * (0.2, 0, 0) + 0.5 * (0.3 + Rz(0.5) (0, 0.05, 0), 0.1)) / 2.5.
  const Eigen::Vector3d gripper_c =
      Eigen::Vector3d(0.3, 0, 0.1) +
      Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d(0, 0.05, 0);
  EXPECT_LT((arm.com - (2 * Eigen::Vector3d(0.2, 0, 0) + 0.5 * gripper_c) / 2.5).norm(), 1e-15);
  // The tip link has no inertia: its prismatic joint moves no mass, forward dynamics says so.
  DynamicsData data(model);
  const Eigen::Vector3d q(0.1, 0.2, 0.05), zero = Eigen::Vector3d::Zero();
  EXPECT_CONTAINS(error_of([&] { (void)forward_dynamics(model, data, q, zero, zero); }),
                  "not positive definite at joint 'j3'");
  // ... and gravity needs no force along it.
  EXPECT_NEAR(gravity_torques(model, data, q)[2], 0.0, 1e-15);
}

// A mimic joint is a gear: tau_source = tau_source' + gain tau_follower' and M = G^T M' G of the
// model where the follower is free, at q' = (q, gain q + offset).
TEST(Dynamics, MimicJointsActAsAGear) {
  Inertia tip_mass;
  tip_mass.mass = 0.7;
  tip_mass.com = {0.05, 0.01, 0};
  tip_mass.I_com = Eigen::Vector3d(1e-3, 2e-3, 3e-3).asDiagonal();
  const Model geared =
      with_payload(load_urdf_string(branchy_urdf(true), {"base", "tip"}), tip_mass);
  const Model free = with_payload(load_urdf_string(branchy_urdf(false), {"base", "tip"}), tip_mass);
  ASSERT_EQ(geared.dof(), 2);
  ASSERT_EQ(free.dof(), 3);
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(3, 2);  // q' = G q + o
  G(0, 0) = 1;
  G(1, 0) = -0.5;
  G(2, 1) = 1;
  const Eigen::Vector3d o(0, 0.2, 0);
  DynamicsData dg(geared), df(free);
  const Eigen::Vector2d q(0.3, 0.1), qd(0.7, -0.2), qdd(-1.1, 0.4);
  const Eigen::VectorXd tau_free = inverse_dynamics(free, df, G * q + o, G * qd, G * qdd);
  EXPECT_LT((inverse_dynamics(geared, dg, q, qd, qdd) - G.transpose() * tau_free).norm(), 1e-12);
  const Eigen::MatrixXd M_free = mass_matrix(free, df, G * q + o);
  EXPECT_LT((mass_matrix(geared, dg, q) - G.transpose() * M_free * G).norm(), 1e-12);
  const Eigen::VectorXd tau = inverse_dynamics(geared, dg, q, qd, qdd);
  EXPECT_LT((forward_dynamics(geared, dg, q, qd, tau) - qdd).norm(), 1e-10);
}

TEST(Dynamics, BadInputIsAnError) {
  const Model model = make_builtin_robot("puma560");
  const Model other = make_builtin_robot("rrp");
  DynamicsData data(model);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  EXPECT_CONTAINS(error_of([&] { (void)gravity_torques(model, data, Eigen::VectorXd::Zero(5)); }),
                  "expected 6 joint values");
  Eigen::VectorXd nan = q;
  nan[2] = std::nan("");
  EXPECT_CONTAINS(error_of([&] { (void)inverse_dynamics(model, data, q, nan, q); }),
                  "inverse dynamics: qd");
  EXPECT_CONTAINS(error_of([&] { (void)mass_matrix(other, data, Eigen::VectorXd::Zero(3)); }),
                  "built for another model");
  Inertia bad;
  bad.mass = -1;
  EXPECT_CONTAINS(error_of([&] { (void)with_payload(model, bad); }),
                  "expected a finite value >= 0");
  // Inertias that overflow once moved to their joint.
  const std::string huge = R"(<robot name="huge"><link name="a"/>
    <link name="b"><inertial><origin xyz="1e200 0 0"/><mass value="1e300"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
    <joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint></robot>)";
  EXPECT_CONTAINS(error_of([&] { (void)load_urdf_string(huge); }),
                  "the inertia carried by joint 'j' is not finite");
  // A model without inertias: every torque is zero, forward dynamics an Error.
  const Model bare = load_urdf_file(testing::robot_file("abb_irb2400.urdf"));
  EXPECT_FALSE(bare.has_inertias());
  DynamicsData bare_data(bare);
  EXPECT_EQ(gravity_torques(bare, bare_data, q).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_CONTAINS(error_of([&] { (void)forward_dynamics(bare, bare_data, q, q, q); }),
                  "give its links <inertial>");
}

}  // namespace
}  // namespace armkin
