// `armkin dynamics`, `armkin simulate` and the masses of `armkin info` end to end on URDF (UR5,
// Panda), built-in (PUMA 560) and DH-file models, against the library.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <numbers>

#include "armkin/dynamics/algorithms.hpp"
#include "armkin/dynamics/payload.hpp"
#include "armkin/dynamics/simulation.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/robots/registry.hpp"
#include "cli_fixture.hpp"
#include "robot_catalog.hpp"

namespace armkin {
namespace {

using namespace testing_cli;
using nlohmann::json;
using CliDynamics = CliTest;

constexpr double kDeg = std::numbers::pi / 180.0;
const std::string kRobots = std::string(ARMKIN_SOURCE_DIR) + "/data/robots/";
const std::string kUr5 = "--urdf " + quoted(kRobots + "ur5.urdf") + " --tip tool0";
const std::string kPanda =
    "--urdf " + quoted(kRobots + "panda.urdf") + " --base panda_link0 --tip panda_hand_tcp";

Eigen::VectorXd json_vector(const json& a) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(a.size()));
  for (size_t i = 0; i < a.size(); ++i) v[static_cast<Eigen::Index>(i)] = a[i].get<double>();
  return v;
}

/// A torque CSV for simulate --torque: `tau` (N m, N) held from t = 0 to 1 s.
std::string constant_torque_csv(const Model& model, const Eigen::VectorXd& tau) {
  std::string csv = "t";
  for (const auto& name : model.dof_names()) csv += ",tau_" + name;
  for (const double t : {0.0, 1.0}) {
    csv += "\n" + num(t);
    for (Eigen::Index i = 0; i < tau.size(); ++i) csv += "," + num(tau[i]);
  }
  return csv + "\n";
}

TEST_F(CliDynamics, GravityAndMotionTorquesMatchTheLibrary) {
  const Model ur5 = load_urdf_file(kRobots + "ur5.urdf", {"", "tool0"});
  DynamicsData data(ur5);
  Eigen::VectorXd q(6), qd(6), qdd(6);
  q << 0, -90, 90, 0, 90, 0;
  qd << 10, -20, 30, 0, 5, 0;
  qdd << 0, 50, -40, 10, 0, 20;
  Outcome r = armkin("dynamics --json " + kUr5 + " 0 -90 90 0 90 0");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_LT((json_vector(json::parse(r.out)["tau"]) - gravity_torques(ur5, data, q * kDeg)).norm(),
            1e-12);
  r = armkin("dynamics --json --mass-matrix " + kUr5 +
             " 0 -90 90 0 90 0 --qd 10 -20 30 0 5 0 --qdd 0 50 -40 10 0 20");
  ASSERT_EQ(r.code, 0) << r.err;
  const json out = json::parse(r.out);
  EXPECT_LT((json_vector(out["tau"]) - inverse_dynamics(ur5, data, q * kDeg, qd * kDeg, qdd * kDeg))
                .norm(),
            1e-12);
  EXPECT_NEAR(out["mass_matrix"][1][2].get<double>(), mass_matrix(ur5, data, q * kDeg)(1, 2),
              1e-12);
  // SI display units give the same torques.
  r = armkin("dynamics --json --length m --angle rad " + kUr5 + " 0 " + num(-90 * kDeg) + " " +
             num(90 * kDeg) + " 0 " + num(90 * kDeg) + " 0");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_LT((json_vector(json::parse(r.out)["tau"]) - gravity_torques(ur5, data, q * kDeg)).norm(),
            1e-9);
  // Text output names the joints and units.
  r = armkin("dynamics " + kUr5 + " 0 -90 90 0 90 0");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_CONTAINS(r.out, "shoulder_lift_joint");
  EXPECT_CONTAINS(r.out, "N m");
}

TEST_F(CliDynamics, CsvRowsOfStatesOnThePanda) {
  const Model panda = load_urdf_file(kRobots + "panda.urdf", {"panda_link0", "panda_hand_tcp"});
  DynamicsData data(panda);
  const std::string rows =
      "0,-30,0,-120,0,90,45\n"
      "10,-20,5,-100,5,80,30,1,2,3,4,5,6,7,-5,4,-3,2,-1,0,1\n"
      "10,-20,5,bad,5,80,30\n";
  const Outcome r = armkin("dynamics " + kPanda + " --csv " + quoted(write("states.csv", rows)));
  EXPECT_EQ(r.code, 2) << r.err;  // the bad row
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 4u) << r.out;
  EXPECT_EQ(lines[0].substr(0, 17), "tau_panda_joint1,");
  Eigen::VectorXd q(7), qd(7), qdd(7);
  q << 0, -30, 0, -120, 0, 90, 45;
  const std::vector<double> first = numbers_of(lines[1]);
  for (int i = 0; i < 7; ++i)
    EXPECT_NEAR(first[i], gravity_torques(panda, data, q * kDeg)[i], 1e-12);
  q << 10, -20, 5, -100, 5, 80, 30;
  qd << 1, 2, 3, 4, 5, 6, 7;
  qdd << -5, 4, -3, 2, -1, 0, 1;
  const Eigen::VectorXd tau = inverse_dynamics(panda, data, q * kDeg, qd * kDeg, qdd * kDeg);
  const std::vector<double> second = numbers_of(lines[2]);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(second[i], tau[i], 1e-12);
  EXPECT_EQ(lines[3], ",,,,,,,invalid_input");
  EXPECT_CONTAINS(r.err, "line 3");
}

TEST_F(CliDynamics, BuiltinPumaPayloadAndModelsWithoutMasses) {
  Outcome r = armkin("dynamics --json --robot puma560 0 0 0 0 0 0");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NEAR(json::parse(r.out)["tau"][1].get<double>(), 37.4837, 5e-5);  // Corke's gravload(qz)
  // A 2 kg payload at the tool, 100 mm along its z: the library's with_payload.
  r = armkin("dynamics --json --robot puma560 0 45 180 0 45 0 --payload 2 0 0 100");
  ASSERT_EQ(r.code, 0) << r.err;
  Inertia payload;
  payload.mass = 2;
  payload.com = {0, 0, 0.1};
  const Model puma = make_builtin_robot("puma560");
  const Model loaded = with_payload(puma, payload);
  DynamicsData data(loaded);
  Eigen::VectorXd q(6);
  q << 0, 45, 180, 0, 45, 0;
  EXPECT_LT(
      (json_vector(json::parse(r.out)["tau"]) - gravity_torques(loaded, data, q * kDeg)).norm(),
      1e-12);
  // The same payload as the wrench its weight puts on the tool: --wrench F (N) T (N m), root
  // axes, moment about the tool origin.
  Data kin(puma);
  forward_kinematics(puma, kin, q * kDeg);
  const Eigen::Vector3d force(0, 0, -2 * 9.81);
  const Eigen::Vector3d moment =
      (kin.T_root_frame[static_cast<size_t>(puma.tool_frame())].linear() * payload.com)
          .cross(force);
  r = armkin(fmt::format(
      "dynamics --json --robot puma560 0 45 180 0 45 0 --wrench {} {} {} {} {} {}", num(force.x()),
      num(force.y()), num(force.z()), num(moment.x()), num(moment.y()), num(moment.z())));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_LT(
      (json_vector(json::parse(r.out)["tau"]) - gravity_torques(loaded, data, q * kDeg)).norm(),
      1e-9);
  r = armkin("dynamics --robot puma560 0 0 0 0 0 0 --wrench 1 2 nan 0 0 0");
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "--wrench");
  // No inertias: a DH file and a URDF without <inertial>.
  r = armkin("dynamics --dh " + quoted(kRobots + "ur5.dh") + " 0 0 0 0 0 0");
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "has no inertias");
  r = armkin("info --urdf " + quoted(kRobots + "abb_irb2400.urdf"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_CONTAINS(r.out, "masses: none");
  r = armkin("info --robot puma560");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_CONTAINS(r.out, "link2");
  EXPECT_CONTAINS(r.out, "total 23.4500 kg");
  r = armkin("info --json " + kPanda);
  ASSERT_EQ(r.code, 0) << r.err;
  const Model panda = load_urdf_file(kRobots + "panda.urdf", {"panda_link0", "panda_hand_tcp"});
  EXPECT_NEAR(json::parse(r.out)["total_mass_kg"].get<double>(), total_mass(panda), 1e-12);
}

TEST_F(CliDynamics, SimulateLogsAFallingArmAsTheLibraryDoes) {
  const Outcome r = armkin("simulate --robot puma560 --q0 0 45 -180 0 45 0 --duration 0.05");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 52u);  // header + t = 0, 0.001, ..., 0.05
  EXPECT_EQ(split(lines[0], ',').size(), 1u + 4 * 6 + 7);
  const Model puma = make_builtin_robot("puma560");
  Eigen::VectorXd q0(6);
  q0 << 0, 45, -180, 0, 45, 0;
  SimulationSample last;
  simulate(puma, q0 * kDeg, Eigen::VectorXd::Zero(6), zero_torque(), SimulationOptions{},
           [&](const SimulationSample& s) {
             if (s.t_s <= 0.05 + 1e-12) last = s;
           });
  const std::vector<double> row = numbers_of(lines.back());
  EXPECT_NEAR(row[0], 0.05, 1e-12);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(row[1 + i] * kDeg, last.q[i], 1e-12);
  Data kin(puma);
  forward_kinematics(puma, kin, last.q);
  EXPECT_NEAR(row[25] / 1000, kin.T_root_frame.back().translation().x(), 1e-12);
  EXPECT_GT(std::abs(row[1 + 1] - 45), 0.1);  // the shoulder fell
}

TEST_F(CliDynamics, SimulateTracksATrajectoryAndAppliesATorqueCsv) {
  // UR5: a reference CSV (t, q in degrees), computed torque; the arm ends on its last sample.
  std::string ref =
      "t,shoulder_pan_joint,shoulder_lift_joint,elbow_joint,wrist_1_joint,"
      "wrist_2_joint,wrist_3_joint\n";
  for (int k = 0; k <= 10; ++k) {
    const double s = 0.1 * k;
    ref +=
        fmt::format("{},{},{},{},{},{},{}\n", s, 30 * s, -60 + 20 * s, 60 - 20 * s, -30, 45 * s, 0);
  }
  Outcome r =
      armkin("simulate " + kUr5 + " --q0 0 -60 60 -30 0 0 --duration 1.5 --every 100 --track " +
             quoted(write("ref.csv", ref)));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<double> end = numbers_of(lines_of(r.out).back());
  EXPECT_NEAR(end[0], 1.5, 1e-12);
  const double expected[6] = {30, -40, 40, -30, 45, 0};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(end[1 + i], expected[i], 0.3) << i;
  // The Panda held by its gravity torques from a torque CSV stays where it is.
  const Model panda = load_urdf_file(kRobots + "panda.urdf", {"panda_link0", "panda_hand_tcp"});
  DynamicsData data(panda);
  Eigen::VectorXd q(7);
  q << 0, -30, 0, -120, 0, 90, 45;
  const Eigen::VectorXd g = gravity_torques(panda, data, q * kDeg);
  r = armkin("simulate " + kPanda +
             " --q0 0 -30 0 -120 0 90 45 --duration 0.2 --every 200 --torque " +
             quoted(write("tau.csv", constant_torque_csv(panda, g))));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<double> held = numbers_of(lines_of(r.out).back());
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(held[1 + i], q[i], 1e-6) << i;
  // Held against a tool wrench too: the torques g(q) - J^T w with --wrench w in the simulation.
  data.wrench_tool_root << 5, -3, 20, 0.5, 0, -0.2;
  const Eigen::VectorXd gw = gravity_torques(panda, data, q * kDeg);
  r = armkin("simulate " + kPanda +
             " --q0 0 -30 0 -120 0 90 45 --duration 0.2 --every 200 --wrench 5 -3 20 0.5 0 -0.2 "
             "--torque " +
             quoted(write("pushed.csv", constant_torque_csv(panda, gw))));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<double> still = numbers_of(lines_of(r.out).back());
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(still[1 + i], q[i], 1e-6) << i;
  // A bad torque file is an error naming its line.
  r = armkin("simulate " + kPanda + " --torque " + quoted(write("bad.csv", "0,1,2\n")));
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "bad.csv");
}

TEST_F(CliDynamics, TorquesAlongATrajectoryAndASimulationLog) {
  // UR5: the torques along a trajectory log, read as it is (<joint>_vel, <joint>_acc, t, pose).
  Outcome r =
      armkin("trajectory " + kUr5 + " --rate 20 --to 0,-90,90,0,90,0 --to 30,-60,60,0,90,0");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto samples = lines_of(r.out);
  ASSERT_GT(samples.size(), 4u);
  r = armkin("dynamics " + kUr5 + " --csv " + quoted(write("traj.csv", r.out)));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto torques = lines_of(r.out);
  ASSERT_EQ(torques.size(), samples.size());  // a header and a row per sample
  const Model ur5 = load_urdf_file(kRobots + "ur5.urdf", {"", "tool0"});
  DynamicsData data(ur5);
  const size_t middle = samples.size() / 2;
  const std::vector<double> state = numbers_of(samples[middle]);  // t, q, qd, qdd, pose, status
  Eigen::VectorXd q(6), qd(6), qdd(6);
  for (int i = 0; i < 6; ++i) {
    q[i] = state[static_cast<size_t>(1 + i)] * kDeg;
    qd[i] = state[static_cast<size_t>(7 + i)] * kDeg;
    qdd[i] = state[static_cast<size_t>(13 + i)] * kDeg;
  }
  EXPECT_GT(qd.norm(), 0.1);  // the middle sample moves
  const Eigen::VectorXd tau = inverse_dynamics(ur5, data, q, qd, qdd);
  const std::vector<double> row = numbers_of(torques[middle]);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(row[static_cast<size_t>(i)], tau[i], 1e-9) << i;
  EXPECT_TRUE(torques[middle].ends_with(",ok"));

  // PUMA 560 falling under no torque: the inverse dynamics of every logged state is zero (the
  // log's qdd is forward dynamics of q, qd at zero torque).
  r = armkin("simulate --robot puma560 --q0 0 45 -180 0 45 0 --duration 0.05 --every 10");
  ASSERT_EQ(r.code, 0) << r.err;
  const size_t logged = lines_of(r.out).size();
  const std::string fall = write("fall.csv", r.out);
  // The log plots like a trajectory (qd_<joint>, qdd_<joint> for <joint>_vel, <joint>_acc).
  const std::string svg = path("fall.svg");
  const Outcome plot = armkin("plot --robot puma560 " + quoted(fall) + " -o " + quoted(svg));
  ASSERT_EQ(plot.code, 0) << plot.err;
  EXPECT_CONTAINS(slurp(svg), "<svg");
  r = armkin("dynamics --robot puma560 --csv " + quoted(fall));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto zero = lines_of(r.out);
  ASSERT_EQ(zero.size(), logged);
  for (size_t k = 1; k < zero.size(); ++k) {
    const std::vector<double> t = numbers_of(zero[k]);
    for (size_t i = 0; i < 6; ++i) EXPECT_NEAR(t[i], 0.0, 1e-6) << zero[k];
  }
  // Both aliases of one column is an error naming the two names.
  const std::string twice =
      "shoulder_pan_joint,shoulder_lift_joint,elbow_joint,wrist_1_joint,"
      "wrist_2_joint,wrist_3_joint,qd_shoulder_pan_joint,"
      "shoulder_pan_joint_vel\n0,0,0,0,0,0,0,0\n";
  r = armkin("dynamics " + kUr5 + " --csv " + quoted(write("twice.csv", twice)));
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "as 'qd_shoulder_pan_joint' or 'shoulder_pan_joint_vel'");
}

}  // namespace
}  // namespace armkin
