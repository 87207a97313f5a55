// armkin trajectory and armkin plot end to end: the CSV log (header, units, FK columns, limits,
// waypoints) on the RRP built-in, a DH model and the UR5 URDF; Cartesian lines, arcs (--via, CSV
// via columns), blends (--blend) and their stops; the SVG plots.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "circle_fit.hpp"
#include "cli_fixture.hpp"
#include "robot_catalog.hpp"

namespace armkin {
namespace {

using namespace testing_cli;
using CliTrajectory = CliTest;

const std::string kUr5 = quoted(std::string(ARMKIN_SOURCE_DIR) + "/data/robots/ur5.urdf");
const std::string kUr5Dh = quoted(std::string(ARMKIN_SOURCE_DIR) + "/data/robots/ur5.dh");

/// The CSV as a header and rows of cells.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  double at(size_t row, const std::string& column) const {
    const auto it = std::find(header.begin(), header.end(), column);
    EXPECT_NE(it, header.end()) << column;
    return std::stod(rows[row][static_cast<size_t>(it - header.begin())]);
  }
};

Table table_of(const std::string& out) {
  Table t;
  const auto lines = lines_of(out);
  if (lines.empty()) return t;
  t.header = split(lines[0], ',');
  for (size_t k = 1; k < lines.size(); ++k) t.rows.push_back(split(lines[k], ','));
  return t;
}

std::string header_of(const std::vector<std::string>& joints) {
  std::string h = "t";
  for (const char* suffix : {"", "_vel", "_acc"}) {
    for (const auto& j : joints) h += "," + j + suffix;
  }
  return h + ",x,y,z,qx,qy,qz,qw,status";
}

TEST_F(CliTrajectory, RrpThroughWaypointsWithTheExactHeader) {
  const Outcome r = armkin("trajectory --to 0,0,0 --to 40,20,50 --to -10,5,0 --rate 50");
  ASSERT_EQ(r.code, 0) << r.err;
  const Table t = table_of(r.out);
  EXPECT_EQ(lines_of(r.out)[0], header_of({"theta1", "theta2", "d"}));
  ASSERT_GT(t.rows.size(), 10u);
  // Starts and ends at the waypoints, at rest; every row ok, within 1 rad/s = 57.2958 deg/s.
  EXPECT_EQ(t.at(0, "t"), 0.0);
  const size_t last = t.rows.size() - 1;
  EXPECT_DOUBLE_EQ(t.at(last, "theta1"), -10.0);
  EXPECT_DOUBLE_EQ(t.at(last, "theta2"), 5.0);
  EXPECT_DOUBLE_EQ(t.at(last, "d"), 0.0);
  for (size_t k = 0; k < t.rows.size(); ++k) {
    EXPECT_EQ(t.rows[k].back(), "ok");
    EXPECT_LE(std::abs(t.at(k, "theta1_vel")), 180.0 / std::numbers::pi * (1 + 1e-9));
    EXPECT_LE(std::abs(t.at(k, "d_vel")), 500.0 * (1 + 1e-9));  // 0.5 m/s in mm/s
    if (k > 0 && k < last) {
      EXPECT_NEAR(t.at(k, "t") - t.at(k - 1, "t"), 0.02, 1e-9);
    }
  }
  EXPECT_EQ(t.at(last, "theta1_vel"), 0.0);
  // The tool pose columns are FK of the joint columns, as fk --csv writes them.
  const size_t mid = last / 2;
  std::string csv =
      "theta1,theta2,d\n" + t.rows[mid][1] + "," + t.rows[mid][2] + "," + t.rows[mid][3] + "\n";
  const Outcome fk = armkin("fk --csv -", csv);
  ASSERT_EQ(fk.code, 0) << fk.err;
  const auto fk_cells = split(lines_of(fk.out)[1], ',');
  for (size_t c = 0; c < 7; ++c) EXPECT_EQ(fk_cells[c], t.rows[mid][10 + c]) << c;
}

TEST_F(CliTrajectory, DhModelInSiUnitsWithATrapezoid) {
  const Outcome r = armkin("trajectory --dh " + kUr5Dh +
                           " --length m --angle rad --profile trapezoid --vel 0.5 --acc 2 "
                           "--start 0,-1.5,1.5,-1.5,-1.5,0 --to 0.5,-1.2,1.0,-1.5,-1.2,0.3");
  ASSERT_EQ(r.code, 0) << r.err;
  const Table t = table_of(r.out);
  const std::string j = t.header[1];
  const size_t last = t.rows.size() - 1;
  EXPECT_DOUBLE_EQ(t.at(last, t.header[1]), 0.5);
  // The slowest joint moves 0.5 rad at 0.5 rad/s and 2 rad/s^2: 1 + 0.25 s.
  EXPECT_NEAR(t.at(last, "t"), 1.25, 1e-12);
  double peak = 0.0, peak_acc = 0.0;
  for (size_t k = 0; k <= last; ++k) {
    peak = std::max(peak, std::abs(t.at(k, j + "_vel")));
    peak_acc = std::max(peak_acc, std::abs(t.at(k, j + "_acc")));
  }
  EXPECT_NEAR(peak, 0.5, 1e-9);
  EXPECT_LE(peak_acc, 2.0 * (1 + 1e-9));
  EXPECT_GT(std::abs(t.at(last, "z")), 0.0);
  EXPECT_LT(std::abs(t.at(last, "z")), 2.0);  // metres
}

TEST_F(CliTrajectory, Ur5QuinticFromACsvWithTheUrdfSpeedLimits) {
  const std::string names =
      "shoulder_pan_joint,shoulder_lift_joint,elbow_joint,wrist_1_joint,wrist_2_joint,"
      "wrist_3_joint";
  const std::string csv = write("w.csv", names + "\n0,-90,90,-90,-90,0\n60,-60,45,-90,-60,30\n" +
                                             "60,-60,45,-90,-60,30\n-30,-80,100,-70,-90,0\n");
  Outcome r = armkin("trajectory --urdf " + kUr5 + " --tip tool0 --csv " + quoted(csv) +
                     " --profile quintic --duration 4 --rate 10");
  ASSERT_EQ(r.code, 0) << r.err;
  Table t = table_of(r.out);
  EXPECT_EQ(lines_of(r.out)[0].substr(0, 21), "t,shoulder_pan_joint,");
  EXPECT_EQ(t.at(t.rows.size() - 1, "t"), 4.0);
  EXPECT_DOUBLE_EQ(t.at(t.rows.size() - 1, "shoulder_pan_joint"), -30.0);
  // The time-optimal profile is bound by the URDF's 3.15 rad/s (180.48 deg/s).
  r = armkin("trajectory --urdf " + kUr5 + " --tip tool0 --to 0,-90,90,-90,-90,0 " +
             "--to 300,-90,90,-90,-90,0 --rate 200");
  ASSERT_EQ(r.code, 0) << r.err;
  t = table_of(r.out);
  double peak = 0.0;
  for (size_t k = 0; k < t.rows.size(); ++k) {
    peak = std::max(peak, std::abs(t.at(k, "shoulder_pan_joint_vel")));
  }
  EXPECT_NEAR(peak, 3.15 * 180.0 / std::numbers::pi, 1e-9);
}

TEST_F(CliTrajectory, BadInputIsOneClearError) {
  Outcome r = armkin("trajectory --to 0,0,0 --to 0,120,0");
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(
      r.err,
      "waypoint 1: joint 'theta2' = 120.0000 deg is outside its limits [-90.0000, 90.0000] deg");
  r = armkin("trajectory --to 0,0");
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "--to 0,0: expected 3 values (theta1, theta2, d), got 2");
  r = armkin("trajectory --to 0,0,0 --profile cubic");
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "expected quintic, trapezoid or jerk");
  r = armkin("trajectory");
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "no waypoints");
  r = armkin("trajectory --to 0,0,0 --to 10,0,0 --vel 0");
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "--vel of joint 'theta1' is 0, expected a value > 0");
  r = armkin("trajectory --cartesian --to 100,200,300");
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "expected --start");
  // Start = goal: one sample.
  r = armkin("trajectory --to 10,0,0 --to 10,0,0");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(lines_of(r.out).size(), 2u);
}

TEST_F(CliTrajectory, CartesianLinesOnTheUr5AndTheirStopsOnTheRrp) {
  // UR5 from a regular configuration 100 mm down and 80 mm sideways, orientation kept.
  const std::string start = "--start 10,-80,100,-110,-90,20";
  Outcome fk = armkin("fk --urdf " + kUr5 + " --tip tool0 --csv -", "10,-80,100,-110,-90,20\n");
  ASSERT_EQ(fk.code, 0) << fk.err;
  const auto p = split(lines_of(fk.out)[1], ',');
  const double x0 = std::stod(p[0]), y0 = std::stod(p[1]), z0 = std::stod(p[2]);
  const std::string goal = num(x0 + 80) + "," + num(y0) + "," + num(z0 - 100) + "," + p[3] + "," +
                           p[4] + "," + p[5] + "," + p[6];
  Outcome r = armkin("trajectory --urdf " + kUr5 + " --tip tool0 --cartesian " + start + " --to " +
                     goal + " --speed 100");
  ASSERT_EQ(r.code, 0) << r.err;
  const Table t = table_of(r.out);
  ASSERT_GT(t.rows.size(), 100u);  // 128 mm at 100 mm/s, 100 Hz
  for (size_t k = 0; k < t.rows.size(); ++k) {
    const double dx = t.at(k, "x") - x0, dy = t.at(k, "y") - y0, dz = t.at(k, "z") - z0;
    // On the line (x0, y0, z0) + s (80, 0, -100): 1e-9 m = 1e-6 mm.
    EXPECT_NEAR(dy, 0.0, 1e-6) << k;
    EXPECT_NEAR(dx * -100.0 - dz * 80.0, 0.0, 1e-6 * 128) << k;
    EXPECT_EQ(t.rows[k].back(), "ok");
  }
  // RRP, position only, straight through the base axis: stops with the reason, exit 1.
  r = armkin("trajectory --cartesian --start 0,53.13010235415598,200 --to 0,-300,710");
  EXPECT_EQ(r.code, 1) << r.err;
  const auto lines = lines_of(r.out);
  const std::string status = split(lines.back(), ',').back();
  EXPECT_TRUE(status == "singular" || status == "branch_change") << lines.back();
  EXPECT_CONTAINS(r.err, "stopped at t = ");
  EXPECT_CONTAINS(r.err, "sample ");
  // Out of reach along the boom.
  r = armkin("trajectory --cartesian --start 0,0,0 --to 0,3000,310");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(split(lines_of(r.out).back(), ',').back(), "unreachable");
}

/// The tool positions of the rows (x, y, z columns), in the file's length unit.
std::vector<Eigen::Vector3d> tool_positions(const Table& t) {
  std::vector<Eigen::Vector3d> p;
  for (size_t k = 0; k < t.rows.size(); ++k)
    p.emplace_back(t.at(k, "x"), t.at(k, "y"), t.at(k, "z"));
  return p;
}

/// The tool position in the first row of `fk --csv` output.
Eigen::Vector3d fk_position(const Outcome& fk) {
  EXPECT_EQ(fk.code, 0) << fk.err;
  const auto p = split(lines_of(fk.out)[1], ',');
  return {std::stod(p[0]), std::stod(p[1]), std::stod(p[2])};
}

std::string xyz(const Eigen::Vector3d& p) {
  return num(p.x()) + "," + num(p.y()) + "," + num(p.z());
}

TEST_F(CliTrajectory, ArcsFromArgumentsAndFromACsvLieOnTheirCircles) {
  // UR5 URDF: a line, then an arc through --via to the next --to (position only).
  const std::string q0 = "10,-80,100,-110,-90,20";
  const Eigen::Vector3d a =
      fk_position(armkin("fk --urdf " + kUr5 + " --tip tool0 --csv -", q0 + "\n"));
  const Eigen::Vector3d b = a + Eigen::Vector3d(60, 0, 0), via = b + Eigen::Vector3d(30, 40, -10),
                        c = b + Eigen::Vector3d(40, 90, -30);
  Outcome r = armkin("trajectory --urdf " + kUr5 + " --tip tool0 --cartesian --start " + q0 +
                     " --to " + xyz(b) + " --via " + xyz(via) + " --to " + xyz(c) + " --speed 100");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(lines_of(r.out)[0],
            header_of({"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint",
                       "wrist_2_joint", "wrist_3_joint"}));
  const testing::Circle circle = testing::circle_through(b, via, c);
  const std::vector<Eigen::Vector3d> p = tool_positions(table_of(r.out));
  int on_arc = 0;
  for (size_t k = 0; k < p.size(); ++k) {
    if ((p[k] - b).norm() > 1e-6 && std::abs((p[k] - a).cross(b - a).norm()) < 1e-6 * 60.0) {
      continue;  // on the line a-b
    }
    ++on_arc;  // on the circle within 1e-9 m = 1e-6 mm
    EXPECT_NEAR((p[k] - circle.center).norm(), circle.radius, 1e-6) << "row " << k;
    EXPECT_NEAR(circle.normal.dot(p[k] - circle.center), 0.0, 1e-6) << "row " << k;
  }
  EXPECT_GT(on_arc, 50);
  EXPECT_LT((p.back() - c).norm(), 1e-6);
  // A DH table in metres, from a CSV: an arc where via_x, via_y, via_z are filled, a line where
  // they are empty; the rows of the arc on its circle.
  const std::string start = "--start 10,45,-170,10,40,10";
  const std::string puma = quoted(std::string(ARMKIN_SOURCE_DIR) + "/data/robots/puma560.dh");
  const Eigen::Vector3d pa =
      fk_position(armkin("fk --dh " + puma + " --length m --csv -", "10,45,-170,10,40,10\n"));
  const Eigen::Vector3d pb = pa + Eigen::Vector3d(0.05, 0, 0),
                        pv = pb + Eigen::Vector3d(0.02, 0.03, 0.01),
                        pc = pb + Eigen::Vector3d(0.0, 0.06, 0.02);
  const std::string csv = write(
      "arc.csv", "x,y,z,via_x,via_y,via_z\n" + xyz(pb) + ",,,\n" + xyz(pc) + "," + xyz(pv) + "\n");
  r = armkin("trajectory --dh " + puma + " --length m --cartesian " + start + " --csv " +
             quoted(csv));
  ASSERT_EQ(r.code, 0) << r.err;
  const testing::Circle dh_circle = testing::circle_through(pb, pv, pc);
  const std::vector<Eigen::Vector3d> q = tool_positions(table_of(r.out));
  on_arc = 0;
  for (size_t k = 0; k < q.size(); ++k) {
    if (std::abs((q[k] - pa).cross(pb - pa).norm()) < 1e-9 * 0.05) continue;
    ++on_arc;
    EXPECT_NEAR((q[k] - dh_circle.center).norm(), dh_circle.radius, 1e-9) << "row " << k;
  }
  EXPECT_GT(on_arc, 20);
  EXPECT_LT((q.back() - pc).norm(), 1e-9);
}

TEST_F(CliTrajectory, BlendedCornersOnTheRrpStayWithinTheRadiusWithoutStopping) {
  // RRP, position only: a corner of 90 degrees blended with R = 20 mm.
  const std::string start = "--start 17.1887,11.4592,50";
  const Eigen::Vector3d a = fk_position(armkin("fk --csv -", "17.1887,11.4592,50\n"));
  const Eigen::Vector3d b = a + Eigen::Vector3d(-100, 50, 0), c = b + Eigen::Vector3d(0, 0, 80);
  const std::string cmd =
      "trajectory --cartesian " + start + " --to " + xyz(b) + " --to " + xyz(c) + " --rate 250";
  Outcome r = armkin(cmd + " --blend 20");
  ASSERT_EQ(r.code, 0) << r.err;
  Table t = table_of(r.out);
  const std::vector<Eigen::Vector3d> p = tool_positions(t);
  size_t near_corner = 0;
  for (size_t k = 0; k < p.size(); ++k) {
    const double to_ab = (p[k] - a).cross(b - a).norm() / (b - a).norm();
    const double to_bc = (p[k] - b).cross(c - b).norm() / (c - b).norm();
    EXPECT_LE(std::min(to_ab, to_bc), 20.0) << "row " << k;
    if ((p[k] - b).norm() <= 20.0) {
      ++near_corner;
      EXPECT_GT(to_ab, 1e-6) << "row " << k << ": the corner is cut";
      double speed = 0.0;  // never at rest in the blend
      for (const char* j : {"theta1_vel", "theta2_vel", "d_vel"}) speed += std::abs(t.at(k, j));
      EXPECT_GT(speed, 0.0) << "row " << k;
    }
    EXPECT_EQ(t.rows[k].back(), "ok");
  }
  EXPECT_GT(near_corner, 10u);
  const double blended = t.at(t.rows.size() - 1, "t");
  // Without --blend: through the corner, at rest there, and slower.
  r = armkin(cmd);
  ASSERT_EQ(r.code, 0) << r.err;
  t = table_of(r.out);
  EXPECT_GT(t.at(t.rows.size() - 1, "t"), blended + 0.1);
  double nearest = 1e9;
  for (const Eigen::Vector3d& q : tool_positions(t)) nearest = std::min(nearest, (q - b).norm());
  EXPECT_LT(nearest, 1e-6);
  // The README's command: an arc to (0, 300, 450), at rest there, then a corner rounded within
  // 20 mm of (80, 300, 450).
  r = armkin(
      "trajectory --cartesian --start 0,30,100 --via 40,330,480 --to 0,300,450 --to 80,300,450 "
      "--to 80,300,380 --blend 20");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<Eigen::Vector3d> readme = tool_positions(table_of(r.out));
  double to_arc_end = 1e9, to_corner = 1e9;
  for (const Eigen::Vector3d& q : readme) {
    to_arc_end = std::min(to_arc_end, (q - Eigen::Vector3d(0, 300, 450)).norm());
    to_corner = std::min(to_corner, (q - Eigen::Vector3d(80, 300, 450)).norm());
  }
  EXPECT_LT(to_arc_end, 1e-6);
  EXPECT_GT(to_corner, 1.0);
  EXPECT_LT(to_corner, 20.0);
  EXPECT_LT((readme.back() - Eigen::Vector3d(80, 300, 380)).norm(), 1e-6);
}

TEST_F(CliTrajectory, ArcAndBlendInputErrorsAreClear) {
  const std::string start = "trajectory --cartesian --start 0,30,100 ";
  Outcome r = armkin(start + "--to 0,300,450 --via 10,300,450");
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "--via 10,300,450: expected a --to after it");
  // The start is (0, 346.41, 510) mm: a via halfway to the end is on the line.
  r = armkin(start + "--via 0,323.2050807568877,480 --to 0,300,450");
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "waypoint 0 (an arc from");
  EXPECT_CONTAINS(r.err, "the via point lies on the line between the start and the end");
  r = armkin(start + "--via 1,2,3 --via 4,5,6 --to 0,300,450");
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "--via 4,5,6 follows --via 1,2,3: expected one --via per --to");
  r = armkin(start + "--via 1,2 --to 0,300,450");
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "--via 1,2: expected 3 values (x, y, z), got 2");
  r = armkin(start + "--to 0,300,450 --blend -5");
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "--blend -5: expected a length >= 0 (mm)");
  r = armkin("trajectory --to 0,0,0 --blend 5");
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "expected --cartesian");
  const std::string csv = write("bad.csv", "x,y,z,via_x,via_y,via_z\n0,300,450,1,,\n");
  r = armkin(start + "--csv " + quoted(csv));
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "line 2: expected via_x, via_y, via_z all filled");
  const std::string half = write("half.csv", "x,y,z,via_x\n0,300,450,1\n");
  r = armkin(start + "--csv " + quoted(half));
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "expected the columns via_x, via_y, via_z together");
}

TEST_F(CliTrajectory, PlotWritesTheThreePanelsWithLimits) {
  Outcome r = armkin("trajectory --to 0,0,0 --to 90,30,100 --to -45,-20,20");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = write("traj.csv", r.out);
  r = armkin("plot " + quoted(csv) + " -o " + quoted(path("joints.svg")));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string svg = slurp(path("joints.svg"));
  EXPECT_CONTAINS(svg, "<svg");
  EXPECT_CONTAINS(svg, "joint positions");
  EXPECT_CONTAINS(svg, "joint speeds");
  EXPECT_CONTAINS(svg, "joint accelerations");
  EXPECT_CONTAINS(svg, "theta1 (deg)");
  EXPECT_CONTAINS(svg, "d (mm)");
  EXPECT_CONTAINS(svg, "stroke-dasharray");
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  // Three panels, one polyline per joint each.
  size_t polylines = 0;
  for (size_t at = svg.find("<polyline"); at != std::string::npos;
       at = svg.find("<polyline", at + 1)) {
    ++polylines;
  }
  EXPECT_EQ(polylines, 9u);
  r = armkin("plot " + quoted(csv) + " --urdf " + kUr5 + " --tip tool0");
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "shoulder_pan_joint");
}

TEST_F(CliTrajectory, PlotLeavesOutTheStopRowAndRefusesABadRowByLine) {
  // A Cartesian trajectory that stops: its last row has empty cells, left out with a note.
  Outcome r = armkin("trajectory --cartesian --start 0,0,0 --to 0,3000,310");
  ASSERT_EQ(r.code, 1);
  const std::string stopped = write("stopped.csv", r.out);
  r = armkin("plot " + quoted(stopped) + " -o " + quoted(path("stopped.svg")));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_CONTAINS(r.err, "1 row(s) without values left out");
  // A bad number is an error naming the file and the line.
  r = armkin("trajectory --to 0,0,0 --to 20,10,30");
  ASSERT_EQ(r.code, 0);
  auto lines = lines_of(r.out);
  auto cells = split(lines[3], ',');
  cells[2] = "abc";
  std::string text;
  for (size_t k = 0; k < lines.size(); ++k) {
    std::string line = lines[k];
    if (k == 3) {
      line = cells[0];
      for (size_t c = 1; c < cells.size(); ++c) line += "," + cells[c];
    }
    text += line + "\n";
  }
  const std::string bad = write("bad.csv", text);
  r = armkin("plot " + quoted(bad));
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err,
                  "plot: " + bad + ": line 4, column 'theta2': expected a number, got 'abc'");
}

/// `armkin serve --trajectory FILE`: exit 2 with a message naming the file and line, and no URL
/// printed (it does not listen).
TEST_F(CliTrajectory, ServeRefusesABadTrajectoryFileBeforeListening) {
  Outcome good = armkin("trajectory --to 0,0,0 --to 20,10,30");
  ASSERT_EQ(good.code, 0);
  const auto lines = lines_of(good.out);
  const std::string header = lines[0];
  const auto expect_refused = [&](const std::string& name, const std::string& text,
                                  const std::string& message, const std::string& options = "") {
    const std::string file = write(name, text);
    const Outcome r = armkin("serve --port 0 " + options + " --trajectory " + quoted(file));
    EXPECT_EQ(r.code, 2) << name << ": " << r.err;
    EXPECT_EQ(r.out, "") << name;  // no URL: it never listened
    EXPECT_CONTAINS(r.err, "serve: --trajectory: " + file + message);
  };
  expect_refused("short.csv", header + "\n" + lines[1] + "\n0.5,1,2\n",
                 ": line 3: expected 18 cells as in the header, got 3");
  expect_refused("nan.csv",
                 header + "\n" + lines[1] + "\n" + lines[2].substr(0, lines[2].find(',')) + ",x" +
                     lines[2].substr(lines[2].find(',', lines[2].find(',') + 1)) + "\n",
                 ": line 3, column 'theta1': expected a number, got 'x'");
  expect_refused("backwards.csv", header + "\n" + lines[2] + "\n" + lines[1] + "\n",
                 ": line 3: t = 0 s comes before the previous sample's 0.01 s");
  expect_refused("noheader.csv", lines[1] + "\n", ": line 1: expected a header naming the columns");
  expect_refused("empty.csv", header + "\n", ": no samples");
  // Another model's file: the header names other joints.
  expect_refused("other.csv", good.out,
                 ": line 1: unknown column 'theta1': expected the columns t, shoulder_pan_joint",
                 "--urdf " + kUr5 + " --tip tool0");
  // A row with empty cells is a Cartesian stop: only the last row may be one.
  const std::string stop = "0.02" + std::string(9, ',') + ",,,,,,,,unreachable";
  expect_refused(
      "stop.csv", header + "\n" + lines[1] + "\n" + stop + "\n" + lines[2] + "\n",
      ": line 3, column 'theta1': expected a number, got an empty cell (only the last row");
  const Outcome missing = armkin("serve --port 0 --trajectory " + quoted(path("none.csv")));
  EXPECT_EQ(missing.code, 2);
  EXPECT_CONTAINS(missing.err, "serve: --trajectory: cannot open '" + path("none.csv") + "'");
  // More samples than the player takes (20000): refused at the first one too many.
  Outcome long_run = armkin("trajectory --to 0,0,0 --to 90,30,100 --rate 12000");
  ASSERT_EQ(long_run.code, 0);
  ASSERT_GT(lines_of(long_run.out).size(), 20001u);
  expect_refused("long.csv", long_run.out, ": line 20002: more than 20000 samples");
}

}  // namespace
}  // namespace armkin
