// Time simulation: energy conserved without torque or damping (RK4 and semi-implicit Euler, to
// stated tolerances), the joint limits as stops, gravity compensation holding still, a
// computed-torque and a PD controller tracking a trajectory, bad input.
#include <gtest/gtest.h>

#include "armkin/dynamics/algorithms.hpp"
#include "armkin/dynamics/simulation.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/robots/registry.hpp"
#include "robot_catalog.hpp"

namespace armkin {
namespace {

using testing::error_of;

double energy(const Model& model, DynamicsData& data, const SimulationSample& s) {
  return kinetic_energy(model, data, s.q, s.qd) + potential_energy(model, data, s.q);
}

// Drift of the total energy over a 1 s free fall, relative to the largest kinetic energy reached.
double energy_drift(const Model& model, const Eigen::VectorXd& q0, Integrator integrator,
                    double dt) {
  SimulationOptions options;
  options.dt_s = dt;
  options.duration_s = 1.0;
  options.integrator = integrator;
  options.joint_stops = false;
  DynamicsData data(model);
  double e0 = 0, drift = 0, kinetic = 0;
  simulate(model, q0, Eigen::VectorXd::Zero(model.dof()), zero_torque(), options,
           [&](const SimulationSample& s) {
             const double e = energy(model, data, s);
             if (s.t_s == 0) e0 = e;
             drift = std::max(drift, std::abs(e - e0));
             kinetic = std::max(kinetic, kinetic_energy(model, data, s.q, s.qd));
           });
  EXPECT_GT(kinetic, 1.0) << model.name();  // it did fall
  return drift / kinetic;
}

// Stated tolerances (docs/dynamics.md): over 1 s of free fall with a 1 ms step, RK4 keeps the
// energy to 1e-6 of the kinetic energy reached, semi-implicit Euler to 1e-2.
TEST(Simulation, EnergyIsConservedWithoutTorqueOrDamping) {
  const Model ur5 = load_urdf_file(testing::robot_file("ur5.urdf"), {"base_link", "tool0"});
  const Model puma = make_builtin_robot("puma560");
  const Model rrp = make_builtin_robot("rrp");
  Eigen::VectorXd q_ur5(6), q_puma(6);
  q_ur5 << 0.3, -0.4, 0.8, -0.5, 1.0, 0.2;
  q_puma << 0.2, 0.3, -0.4, 0.5, 0.6, 0.1;
  const Eigen::Vector3d q_rrp(0.1, 0.6, 0.15);
  for (const auto& [model, q] :
       {std::pair<const Model&, Eigen::VectorXd>{ur5, q_ur5}, {puma, q_puma}, {rrp, q_rrp}}) {
    EXPECT_LT(energy_drift(model, q, Integrator::rk4, 1e-3), 1e-6) << model.name();
    EXPECT_LT(energy_drift(model, q, Integrator::semi_implicit_euler, 1e-3), 1e-2) << model.name();
  }
}

TEST(Simulation, JointLimitsAreStops) {
  const Model rrp = make_builtin_robot("rrp");  // theta2 in [-90, 90] deg, d in [0, 0.3] m
  SimulationOptions options;
  options.duration_s = 2.0;
  SimulationSample last;
  double lowest = 0;
  simulate(rrp, Eigen::Vector3d(0, 0.5, 0.1), Eigen::Vector3d::Zero(), zero_torque(), options,
           [&](const SimulationSample& s) {
             last = s;
             lowest = std::min(lowest, s.q[1]);
           });
  // The boom falls to hang straight down, stops there and slides out to its end.
  EXPECT_EQ(lowest, -std::numbers::pi / 2);
  EXPECT_EQ(last.q[1], -std::numbers::pi / 2);
  EXPECT_EQ(last.qd[1], 0.0);
  EXPECT_EQ(last.q[2], 0.3);
  EXPECT_EQ(last.qd[2], 0.0);
  // Without stops it passes the limit.
  options.joint_stops = false;
  options.duration_s = 0.6;
  simulate(rrp, Eigen::Vector3d(0, 0.5, 0.1), Eigen::Vector3d::Zero(), zero_torque(), options,
           [&](const SimulationSample& s) { lowest = std::min(lowest, s.q[1]); });
  EXPECT_LT(lowest, -std::numbers::pi / 2);
}

TEST(Simulation, GravityTorquesFromSamplesHoldTheArmStill) {
  const Model panda =
      load_urdf_file(testing::robot_file("panda.urdf"), {"panda_link0", "panda_hand_tcp"});
  Eigen::VectorXd q0(7);
  q0 << 0.1, -0.5, 0.2, -2.0, 0.1, 1.6, 0.7;
  DynamicsData data(panda);
  const Eigen::VectorXd g = gravity_torques(panda, data, q0);
  const SampledSignal held({0.0, 1.0}, {g, g}, "held");
  SimulationOptions options;
  options.duration_s = 0.5;
  double moved = 0;
  simulate(panda, q0, Eigen::VectorXd::Zero(7), sampled_torque(panda, held), options,
           [&](const SimulationSample& s) {
             moved = std::max(moved, (s.q - q0).cwiseAbs().maxCoeff());
             EXPECT_LT((s.tau - g).cwiseAbs().maxCoeff(), 1e-12);
           });
  EXPECT_LT(moved, 1e-9);
}

TEST(Simulation, ControllersTrackAJointTrajectory) {
  const Model ur5 = load_urdf_file(testing::robot_file("ur5.urdf"), {"base_link", "tool0"});
  // A reference from t = 0 to 1 s: q(t) = q0 + t (q1 - q0), then held.
  Eigen::VectorXd q0(6), q1(6);
  q0 << 0, -1.0, 1.0, -0.5, 0.5, 0;
  q1 << 0.6, -0.6, 0.4, -0.9, 1.0, 0.5;
  std::vector<double> t;
  std::vector<Eigen::VectorXd> q;
  for (int k = 0; k <= 10; ++k) {
    t.push_back(0.1 * k);
    q.push_back(q0 + 0.1 * k * (q1 - q0));
  }
  const SampledSignal reference(t, q, "reference");
  SimulationOptions options;
  options.duration_s = 1.5;
  for (const Controller kind : {Controller::computed_torque, Controller::pd_gravity}) {
    // Computed torque: gains per unit inertia (1/s^2, 1/s). PD: N m/rad and N m s/rad on every
    // joint, stiff for the wrist (kd / I ~ 3e4 /s): the explicit step must be shorter.
    const bool ct = kind == Controller::computed_torque;
    const double kp = 400, kd = 40;
    options.dt_s = ct ? 1e-3 : 5e-5;
    SimulationSample last;
    simulate(ur5, q0, Eigen::VectorXd::Zero(6), tracking_controller(ur5, reference, kind, kp, kd),
             options, [&](const SimulationSample& s) { last = s; });
    EXPECT_LT((last.q - q1).cwiseAbs().maxCoeff(), 5e-3) << static_cast<int>(kind);
  }
}

TEST(Simulation, BadInputIsAnError) {
  const Model rrp = make_builtin_robot("rrp");
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  SimulationOptions options;
  options.dt_s = 0;
  const auto ignore = [](const SimulationSample&) {};
  EXPECT_CONTAINS(error_of([&] { simulate(rrp, zero, zero, zero_torque(), options, ignore); }),
                  "expected a finite step > 0");
  options.dt_s = 1e-3;
  EXPECT_CONTAINS(error_of([&] {
                    simulate(rrp, Eigen::Vector2d::Zero(), zero, zero_torque(), options, ignore);
                  }),
                  "expected 3 joint values");
  const TorqueLaw nan_law = [](double, const Eigen::VectorXd&, const Eigen::VectorXd&,
                               Eigen::VectorXd& tau) { tau.setConstant(std::nan("")); };
  EXPECT_CONTAINS(error_of([&] { simulate(rrp, zero, zero, nan_law, options, ignore); }),
                  "expected 3 finite torques");
  EXPECT_CONTAINS(error_of([&] {
                    (void)SampledSignal({0.0, 0.0}, {zero, zero}, "tau.csv");
                  }),
                  "tau.csv: sample 2 at t = 0 s does not follow");
  EXPECT_CONTAINS(
      error_of([&] { (void)sampled_torque(rrp, SampledSignal({0.0}, {Eigen::Vector2d::Zero()})); }),
      "expected 3 columns");
}

}  // namespace
}  // namespace armkin
