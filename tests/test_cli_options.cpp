// CLI options that --help documents and no other test drove, each checked for its effect (not
// only for exit 0): jacobian --frame/--local, dynamics --gravity (and fixed-count options
// followed by joint values), simulate --dt/--qd0/--gravity/--integrator/--damping/--no-stops/
// --controller/--kp/--kd, trajectory --speed/--accel/--angular-speed/--angular-accel, render
// --width/--height/--output and plot --output; on the UR5 URDF, the Panda URDF and the built-in
// PUMA 560.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "armkin/data.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/jacobian.hpp"
#include "armkin/kinematics.hpp"
#include "cli_fixture.hpp"
#include "robot_catalog.hpp"

namespace armkin {
namespace {

using namespace testing_cli;
using nlohmann::json;

constexpr double kDeg = std::numbers::pi / 180.0;
const std::string kRobots = std::string(ARMKIN_SOURCE_DIR) + "/data/robots/";
const std::string kUr5 = "--urdf " + quoted(kRobots + "ur5.urdf") + " --tip tool0";
const std::string kPanda =
    "--urdf " + quoted(kRobots + "panda.urdf") + " --base panda_link0 --tip panda_hand_tcp";

/// The CSV's rows after the header, as numbers (a non-numeric cell reads as NaN).
std::vector<std::vector<double>> rows_of(const std::string& csv) {
  std::vector<std::vector<double>> rows;
  const std::vector<std::string> lines = lines_of(csv);
  for (std::size_t i = 1; i < lines.size(); ++i) rows.push_back(numbers_of(lines[i]));
  return rows;
}

class CliOptions : public CliTest {
 protected:
  /// `armkin simulate ARGS` rows: t, q, qd, qdd, tau, the tool pose.
  std::vector<std::vector<double>> simulate(const std::string& args) const {
    const Outcome r = armkin("simulate " + args);
    EXPECT_EQ(r.code, 0) << args << ": " << r.err;
    return rows_of(r.out);
  }
};

TEST_F(CliOptions, JacobianOfAnotherFrameAndInItsOwnAxes) {
  const Model model = load_urdf_file(kRobots + "ur5.urdf", {"", "tool0"});
  Data data(model);
  Eigen::VectorXd q(6);
  q << 0.1, -0.7, 1.2, -0.4, 1.3, 0.2;
  forward_kinematics(model, data, q);
  const int frame = model.frame_index("wrist_2_link");
  for (const bool local : {false, true}) {
    const Outcome r =
        armkin("jacobian --json --length m --angle rad --frame wrist_2_link " +
               std::string(local ? "--local " : "") + kUr5 + " 0.1 -0.7 1.2 -0.4 1.3 0.2");
    ASSERT_EQ(r.code, 0) << r.err;
    const json j = json::parse(r.out);
    const Jacobian J =
        frame_jacobian(model, data, frame, local ? JacobianFrame::local : JacobianFrame::root);
    double largest = 0.0;
    for (int row = 0; row < 6; ++row) {
      for (int c = 0; c < 6; ++c) {
        EXPECT_NEAR(j["jacobian"][row][c].get<double>(), J(row, c), 1e-12) << row << " " << c;
        largest = std::max(largest, std::abs(J(row, c)));
      }
    }
    EXPECT_GT(largest, 0.1);
    EXPECT_EQ(J.col(5).norm(), 0.0);  // wrist 3 does not move the wrist 2 link
  }
  const Outcome bad = armkin("jacobian --frame no_such_link " + kUr5 + " 0 0 0 0 0 0");
  EXPECT_EQ(bad.code, 2);
  EXPECT_CONTAINS(bad.err, "no_such_link");
}

TEST_F(CliOptions, DynamicsGravityScalesTheTorquesAndCountOptionsLeaveTheJointValues) {
  auto tau = [&](const std::string& options) {
    const Outcome r = armkin("dynamics --json " + kUr5 + " " + options);
    EXPECT_EQ(r.code, 0) << options << ": " << r.err;
    return r.code == 0 ? json::parse(r.out)["tau"] : json::array();
  };
  const json earth = tau("0 -90 90 0 90 0");
  const json doubled = tau("--gravity 0 0 -19.62 0 -90 90 0 90 0");  // before the joint values
  const json none = tau("0 -90 90 0 90 0 --gravity 0 0 0");
  ASSERT_EQ(earth.size(), 6u);
  ASSERT_EQ(doubled.size(), 6u);
  ASSERT_EQ(none.size(), 6u);
  EXPECT_GT(std::abs(earth[1].get<double>()), 1.0);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(doubled[i].get<double>(), 2.0 * earth[i].get<double>(), 1e-9) << i;
    EXPECT_NEAR(none[i].get<double>(), 0.0, 1e-12) << i;
  }
  // --wrench's six values before the joint values: 20 N down adds to the lift joints' torques.
  const json pushed = tau("--wrench 0 0 -20 0 0 0 0 -90 90 0 90 0");
  ASSERT_EQ(pushed.size(), 6u);
  EXPECT_GT(std::abs(pushed[1].get<double>() - earth[1].get<double>()), 1.0);
}

TEST_F(CliOptions, SimulateStepSpeedsGravityAndIntegrator) {
  // --dt and --every: one row per step of 0.01 s.
  const auto steps = simulate("--robot puma560 --q0 0 45 -180 0 45 0 --duration 0.1 --dt 0.01");
  ASSERT_EQ(steps.size(), 11u);
  for (std::size_t i = 0; i < steps.size(); ++i)
    EXPECT_NEAR(steps[i][0], 0.01 * static_cast<double>(i), 1e-12);
  // No gravity and no speed: the arm stays where it is. With --qd0 joint 1 turns (deg/s).
  const auto still =
      simulate("--robot puma560 --q0 0 45 -180 0 45 0 --duration 0.2 --gravity 0 0 0 --every 20");
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(still.back()[1 + j], still.front()[1 + j], 1e-9) << j;
  const std::string spinning =
      "--robot puma560 --q0 0 45 -180 0 45 0 --qd0 30 0 0 0 0 0 --duration 0.5 --gravity 0 0 0";
  const auto rk4 = simulate(spinning);
  const auto euler = simulate(spinning + " --integrator euler");
  ASSERT_FALSE(rk4.empty());
  ASSERT_FALSE(euler.empty());
  EXPECT_NEAR(rk4.front()[7], 30.0, 1e-12);  // qd of joint 1 at t = 0
  EXPECT_GT(rk4.back()[1], 10.0);            // about 15 deg after 0.5 s
  EXPECT_LT(rk4.back()[1], 20.0);
  EXPECT_NEAR(euler.back()[1], rk4.back()[1], 0.05);  // the two integrators agree closely
  EXPECT_NE(euler.back()[1], rk4.back()[1]);          // but are not the same computation
  // --damping slows the turning joint (the UR5's joint 1, 0.5 N m s/rad).
  const std::string ur5_spinning =
      kUr5 + " --q0 0 -90 90 0 90 0 --qd0 30 0 0 0 0 0 --duration 0.5 --gravity 0 0 0";
  const auto coasting = simulate(ur5_spinning);
  const auto damped = simulate(ur5_spinning + " --damping 0.5");
  ASSERT_FALSE(coasting.empty());
  ASSERT_FALSE(damped.empty());
  EXPECT_LT(damped.back()[7], 0.95 * coasting.back()[7]);
  EXPECT_GT(damped.back()[7], 0.5 * coasting.back()[7]);
  // So much damping on the PUMA's light wrist that the explicit step diverges: an error that
  // says so, not a NaN.
  const Outcome stiff = armkin(
      "simulate --robot puma560 --q0 0 45 -180 0 45 0 --qd0 0 0 0 0 0 "
      "30 --duration 0.5 --damping 2");
  EXPECT_EQ(stiff.code, 2);
  EXPECT_CONTAINS(stiff.err, "the state is no longer finite at t = ");
  EXPECT_CONTAINS(stiff.err, "expected a smaller step than 0.001 s (or less damping)");
}

TEST_F(CliOptions, SimulateStopsAtTheLimitsUnlessTold) {
  // The Panda's joint 4 (limits -176 to -4 deg) driven up at 100 deg/s from -20 deg.
  const std::string args = kPanda +
                           " --q0 0 0 0 -20 0 90 0 --qd0 0 0 0 100 0 0 0 --duration 0.5 "
                           "--gravity 0 0 0 --every 50";
  const auto stopped = simulate(args);
  const auto free = simulate(args + " --no-stops");
  ASSERT_FALSE(stopped.empty());
  ASSERT_FALSE(free.empty());
  double highest = -1e9;
  for (const auto& row : stopped) highest = std::max(highest, row[4]);
  EXPECT_LE(highest, -3.9999);  // the upper limit, -0.0698 rad
  EXPECT_GT(free.back()[4], 0.0);
  // With stops, a start outside the limits is an error that offers the in-limit copy.
  const Outcome outside = armkin("simulate --robot puma560 --q0 0 45 180 0 45 0 --duration 0.1");
  EXPECT_EQ(outside.code, 2);
  EXPECT_CONTAINS(outside.err,
                  "simulation: initial q: joint 'joint3' = 3.14159 rad lies outside "
                  "its limits [-3.92699, 0.785398] (-3.14159 rad is the same angle "
                  "within them)");
  EXPECT_EQ(armkin("simulate --robot puma560 --q0 0 45 180 0 45 0 --duration 0.01 --no-stops").code,
            0);
}

TEST_F(CliOptions, SimulateControllerAndGainsTrack) {
  // Track a slow motion of the UR5 from q0: computed torque and PD both follow it; weak gains
  // fall behind.
  std::string ref =
      "t,shoulder_pan_joint,shoulder_lift_joint,elbow_joint,wrist_1_joint,"
      "wrist_2_joint,wrist_3_joint\n";
  for (int k = 0; k <= 10; ++k) {
    const double s = 0.1 * k;
    ref += std::to_string(s) + "," + std::to_string(30 * s) + ",-60,60,-30," +
           std::to_string(45 * s) + ",0\n";
  }
  const std::string file = quoted(write("ref.csv", ref));
  const std::string base = kUr5 + " --q0 0 -60 60 -30 0 0 --duration 1 --every 100 --track " + file;
  auto end_error = [&](const std::string& options) {
    const auto rows = simulate(base + " " + options);
    if (rows.empty()) return 1e9;
    return std::max(std::abs(rows.back()[1] - 30.0), std::abs(rows.back()[5] - 45.0));
  };
  EXPECT_LT(end_error(""), 0.5);
  EXPECT_LT(end_error("--controller pd --kp 400 --kd 40"), 2.0);
  EXPECT_GT(end_error("--controller pd --kp 1 --kd 1"), 5.0);
  EXPECT_GT(end_error("--kp 0.5 --kd 0.5"), 2.0 * end_error(""));
}

/// Largest finite-difference speed (length or angle per s) of consecutive tool samples.
double largest_speed(const std::vector<std::vector<double>>& rows, int column, int width) {
  double largest = 0.0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    double d2 = 0.0;
    for (int c = 0; c < width; ++c) {
      d2 += std::pow(rows[i][column + c] - rows[i - 1][column + c], 2);
    }
    largest = std::max(largest, std::sqrt(d2) / (rows[i][0] - rows[i - 1][0]));
  }
  return largest;
}

TEST_F(CliOptions, CartesianSpeedAndAccelerationLimitsTakeEffect) {
  const std::string move =
      "trajectory " + kUr5 + " --cartesian --start 0,-90,90,-90,-90,0 --to 400,100,300 --rate 200";
  auto run = [&](const std::string& options) {
    const Outcome r = armkin(move + " " + options);
    EXPECT_EQ(r.code, 0) << options << ": " << r.err;
    return rows_of(r.out);
  };
  const int x_column = 1 + 3 * 6;  // t, q, qd, qdd, then x y z
  const auto fast = run("");
  const auto slow = run("--speed 50");
  const auto gentle = run("--accel 100");
  ASSERT_FALSE(fast.empty());
  EXPECT_LE(largest_speed(slow, x_column, 3), 50.0 * 1.01);
  EXPECT_GT(largest_speed(fast, x_column, 3), 100.0);
  EXPECT_GT(slow.back()[0], 2.0 * fast.back()[0]);
  EXPECT_GT(gentle.back()[0], 1.5 * fast.back()[0]);
  // A turn of the tool in place: its duration follows --angular-speed and --angular-accel.
  const std::string turn = "trajectory " + kUr5 +
                           " --cartesian --start 0,-90,90,-90,-90,0 --rate 100 --to "
                           "486.9,109.15,431.859,0,1,0,0";
  auto duration = [&](const std::string& options) {
    const Outcome r = armkin(turn + " " + options);
    EXPECT_EQ(r.code, 0) << options << ": " << r.err;
    const auto rows = rows_of(r.out);
    return rows.empty() ? 0.0 : rows.back()[0];
  };
  const double quick = duration("");
  EXPECT_GT(duration("--angular-speed 10"), 3.0 * quick);
  EXPECT_GT(duration("--angular-accel 20"), 1.5 * quick);
}

TEST_F(CliOptions, RenderAndPlotWriteTheirFiles) {
  const Outcome render =
      armkin("render " + kUr5 + " --width 640 --height 300 --output " + quoted(path("pose.svg")));
  ASSERT_EQ(render.code, 0) << render.err;
  const std::string svg = slurp(path("pose.svg"));
  EXPECT_CONTAINS(svg, "<svg");
  EXPECT_CONTAINS(svg, "width=\"640\"");
  EXPECT_CONTAINS(svg, "height=\"300\"");
  const Outcome move =
      armkin("trajectory " + kUr5 + " --to 0,-90,90,0,90,0 --to 30,-60,45,-90,-60,30");
  ASSERT_EQ(move.code, 0) << move.err;
  const Outcome plot = armkin("plot " + kUr5 + " " + quoted(write("move.csv", move.out)) +
                              " --output " + quoted(path("plot.svg")));
  ASSERT_EQ(plot.code, 0) << plot.err;
  EXPECT_CONTAINS(slurp(path("plot.svg")), "<svg");
}

}  // namespace
}  // namespace armkin
