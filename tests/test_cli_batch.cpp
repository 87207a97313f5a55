// fk --csv and ik --csv in blocks on several threads: the same output (stdout and stderr, byte for
// byte) for --threads 1, 2 and 7, bad rows named by their line across block boundaries, the
// preferred solution of each six-axis pose, and the progress line on stderr only when stderr is a
// terminal.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <random>
#include <string>

#include "armkin/data.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/pose.hpp"
#include "cli_fixture.hpp"

namespace armkin {
namespace {

using namespace testing_cli;
using CliBatch = CliTest;

const std::string kUr5 = std::string(ARMKIN_SOURCE_DIR) + "/data/robots/ur5.urdf";
const std::string kUr5Options = "--urdf " + quoted(kUr5) + " --tip tool0";

/// RRP joint rows (deg, deg, mm): most in limits, some outside, some bad, one past each block
/// boundary (rows of 4096).
std::string rrp_joint_rows(int n) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::string text = "theta1,theta2,d\n";
  for (int i = 0; i < n; ++i) {
    if (i == 4095 || i == 4096 || i == 9000) {
      text += "1,x,2\n";
    } else if (i % 997 == 5) {
      text += "10,20,400\n";  // d outside its limits: computed, warned about
    } else {
      text +=
          num(-180 + 360 * u(rng)) + "," + num(-90 + 180 * u(rng)) + "," + num(300 * u(rng)) + "\n";
    }
  }
  return text;
}

TEST_F(CliBatch, FkOutputIsTheSameForAnyThreadCount) {
  const std::string in = write("joints.csv", rrp_joint_rows(10000));
  const Outcome one = armkin("fk --csv " + quoted(in) + " --threads 1");
  ASSERT_EQ(one.code, 2) << one.err.substr(0, 2000);
  const auto lines = lines_of(one.out);
  ASSERT_EQ(lines.size(), 10001u);
  // Line numbers count the header: row i is on line i + 2.
  EXPECT_EQ(lines[4095 + 1], ",,,,,,,invalid_input");  // the last row of the first block
  EXPECT_EQ(lines[4096 + 1], ",,,,,,,invalid_input");  // the first of the second
  EXPECT_NE(one.err.find("joints.csv: line 4097, column 'theta2': expected a number, got 'x'"),
            std::string::npos);
  EXPECT_NE(one.err.find("line 4098, column 'theta2'"), std::string::npos);
  EXPECT_NE(one.err.find("line 9002, column 'theta2'"), std::string::npos);
  EXPECT_NE(one.err.find("line 7: joint 'd' = 400.0000 mm is outside its limits"),
            std::string::npos);
  EXPECT_NE(one.err.find("10000 rows: 9986 ok, 11 outside_limits (computed anyway), 3 "
                         "invalid_input"),
            std::string::npos)
      << one.err.substr(one.err.size() - 300);
  for (const char* threads : {"2", "7", "0"}) {
    const Outcome r = armkin("fk --csv " + quoted(in) + " --threads " + threads);
    EXPECT_EQ(r.code, one.code);
    EXPECT_EQ(r.out, one.out) << threads << " threads";
    EXPECT_EQ(r.err, one.err) << threads << " threads";
  }
  // The messages come where one row at a time puts them: with stdout and stderr merged, a bad
  // row's message follows its row.
  const Outcome merged = shell(cli() + " fk --csv " + quoted(in) + " --threads 2 2>&1");
  const auto merged_lines = lines_of(merged.out);
  ASSERT_GT(merged_lines.size(), 5000u);
  bool found = false;
  for (size_t i = 0; i + 1 < merged_lines.size(); ++i) {
    if (merged_lines[i + 1].find("line 4097, column") != std::string::npos) {
      EXPECT_EQ(merged_lines[i], ",,,,,,,invalid_input");
      found = true;
    }
  }
  EXPECT_TRUE(found);
}

TEST_F(CliBatch, IkOutputIsTheSameForAnyThreadCount) {
  // The RRP arm (closed form): positions, poses, bad rows, unreachable targets, --all.
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-700, 700);
  std::string rows;
  for (int i = 0; i < 9000; ++i) {
    if (i == 4096)
      rows += "1,2\n";
    else if (i == 5000)
      rows += "0,450,310,0,0,0,0\n";  // zero quaternion
    else
      rows += num(u(rng)) + "," + num(u(rng)) + "," + num(u(rng)) + "\n";
  }
  const std::string in = write("targets.csv", rows);
  for (const std::string& extra :
       {std::string(), std::string(" --all"), std::string(" --seed=10,20,30")}) {
    const Outcome one = armkin("ik --csv " + quoted(in) + extra + " --threads 1");
    ASSERT_EQ(one.code, 2) << one.err.substr(0, 1000);
    EXPECT_NE(one.err.find("targets.csv: line 4097: expected 3 or 7 cells"), std::string::npos);
    EXPECT_NE(one.err.find("line 5001: expected a non-zero quaternion"), std::string::npos);
    for (const char* threads : {"2", "7"}) {
      const Outcome r = armkin("ik --csv " + quoted(in) + extra + " --threads " + threads);
      EXPECT_EQ(r.code, one.code);
      EXPECT_EQ(r.out, one.out) << threads << " threads" << extra;
      EXPECT_EQ(r.err, one.err) << threads << " threads" << extra;
    }
  }
  // UR5 (numerical), pose targets from fk --csv: the same answers on 1 and 2 threads.
  std::string joints =
      "shoulder_pan_joint,shoulder_lift_joint,elbow_joint,wrist_1_joint,"
      "wrist_2_joint,wrist_3_joint\n";
  std::uniform_real_distribution<double> angle(-170, 170);
  for (int i = 0; i < 300; ++i) {
    for (int j = 0; j < 6; ++j) joints += num(angle(rng)) + (j < 5 ? "," : "\n");
  }
  const std::string joints_file = write("ur5_joints.csv", joints);
  const Outcome poses = armkin("fk " + kUr5Options + " --csv " + quoted(joints_file));
  ASSERT_EQ(poses.code, 0) << poses.err;
  const std::string poses_file = write("ur5_poses.csv", poses.out);
  const Outcome one = armkin("ik " + kUr5Options + " --csv " + quoted(poses_file) + " --threads 1");
  ASSERT_EQ(one.code, 0) << one.err;
  EXPECT_EQ(lines_of(one.out).size(), 301u);
  const Outcome two = armkin("ik " + kUr5Options + " --csv " + quoted(poses_file) + " --threads 2");
  EXPECT_EQ(two.out, one.out);
  EXPECT_EQ(two.code, one.code);
}

TEST_F(CliBatch, IkCsvGivesEachPoseTheFirstOfItsSolutions) {
  // ik --csv of six-axis poses (the closed form's batch lanes, eight targets at once) gives each
  // target the first row of ik --csv --all (every solution, one target at a time): on the UR5
  // (three parallel axes) and the KR210 (spherical wrist).
  for (const std::string& file :
       {kUr5, std::string(ARMKIN_SOURCE_DIR) + "/data/robots/kuka_kr210.urdf"}) {
    const std::string options = "--urdf " + quoted(file) + " --tip tool0";
    const Model model = load_urdf_file(file, {.base = "", .tip = "tool0"});
    std::mt19937_64 rng(5);
    std::string joints;  // within the limits and +-80 deg
    for (int i = 0; i < 200; ++i) {
      for (int j = 0; j < 6; ++j) {
        const Joint& joint = model.joints()[static_cast<std::size_t>(model.dof_joint(j))];
        const double lo = std::max(joint.lower, -1.4), hi = std::min(joint.upper, 1.4);
        const double q = std::uniform_real_distribution<double>(lo, hi)(rng);
        joints += num(q * 180.0 / 3.141592653589793) + (j < 5 ? "," : "\n");
      }
    }
    const Outcome poses = armkin("fk " + options + " --csv -", joints);
    ASSERT_EQ(poses.code, 0) << poses.err;
    const std::string poses_file = write("poses.csv", poses.out);
    const Outcome first = armkin("ik " + options + " --csv " + quoted(poses_file));
    const Outcome all = armkin("ik " + options + " --csv " + quoted(poses_file) + " --all");
    ASSERT_EQ(first.code, 0) << first.err;
    ASSERT_EQ(all.code, 0) << all.err;
    const auto rows = lines_of(first.out);
    ASSERT_EQ(rows.size(), 201u);
    // The --all rows of one target start at solution 0.
    std::vector<std::vector<std::string>> firsts;
    for (const std::string& line : lines_of(all.out)) {
      const auto cells = split(line, ',');
      if (cells.size() > 1 && cells[1] == "0") firsts.push_back(cells);
    }
    ASSERT_EQ(firsts.size(), 200u) << options;
    for (std::size_t i = 0; i < 200; ++i) {
      const auto cells = split(rows[i + 1], ',');
      ASSERT_EQ(cells.size(), 7u);
      EXPECT_EQ(cells[0], firsts[i][0]) << options << " target " << i;
      for (std::size_t j = 1; j < 7; ++j) {
        EXPECT_NEAR(std::stod(cells[j]), std::stod(firsts[i][j + 1]), 1e-9)
            << options << " target " << i << " joint " << j;
      }
    }
  }
}

TEST_F(CliBatch, ThreadsMustBeANonNegativeCount) {
  const Outcome r = armkin("fk --csv - --threads -1", "0,0,0\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--threads"), std::string::npos) << r.err;
  EXPECT_NE(armkin("ik --help").out.find("--threads N"), std::string::npos);
  EXPECT_NE(armkin("fk --help").out.find("progress line"), std::string::npos);
}

TEST_F(CliBatch, ProgressGoesToATerminalOnlyAndIsClearedAtTheEnd) {
  if (std::system("command -v script > /dev/null 2>&1") != 0) GTEST_SKIP() << "no `script`";
  const std::string in = write("joints.csv", rrp_joint_rows(20000));
  const std::string piped_out = path("piped.csv");
  // Not a terminal (a file): no progress, whatever the interval.
  const Outcome piped = shell("ARMKIN_PROGRESS_INTERVAL=0 " + cli() + " fk --csv " + quoted(in));
  EXPECT_EQ(piped.err.find("rows/s"), std::string::npos) << piped.err.substr(0, 500);
  EXPECT_EQ(piped.err.find('\r'), std::string::npos);
  // stderr on a pseudo-terminal (`script`), stdout to a file: a progress line per block, with
  // the share of the file read and the time left, redrawn in place and erased at the end.
  const std::string command = "ARMKIN_PROGRESS_INTERVAL=0 " + std::string(ARMKIN_CLI) +
                              " fk --csv " + in + " > " + path("tty.csv");
  const Outcome tty = shell("script -qec " + quoted(command) + " /dev/null");
  EXPECT_EQ(slurp(path("tty.csv")), piped.out);
  const std::string& screen = tty.out;
  EXPECT_NE(screen.find("\r\033[Karmkin: fk: 4096 rows, "), std::string::npos)
      << screen.substr(0, 800);
  EXPECT_NE(screen.find("rows/s, "), std::string::npos);
  EXPECT_NE(screen.find("%, ETA "), std::string::npos);
  EXPECT_NE(screen.find("armkin: fk: 16384 rows"), std::string::npos);
  // The messages about bad rows are still there, each on a line of its own.
  EXPECT_NE(screen.find("\r\033[Karmkin: " + in + ": line 4098, column 'theta2'"),
            std::string::npos);
  // The summary (after the last block) comes after the line was cleared; nothing follows it.
  const size_t summary = screen.rfind("armkin: " + in + ": 20000 rows");
  ASSERT_NE(summary, std::string::npos)
      << screen.substr(screen.size() > 800 ? screen.size() - 800 : 0);
  EXPECT_EQ(screen.find("rows/s", summary), std::string::npos);
  EXPECT_GE(summary, 4u);
  EXPECT_EQ(screen.substr(summary - 4, 4), "\r\033[K") << "the progress line is erased first";
  // Default interval (0.25 s): a short batch finishes before the first redraw.
  const std::string quick =
      "printf '1,2,3\\n' | " + std::string(ARMKIN_CLI) + " ik --csv - > " + path("quick.csv");
  const Outcome short_run = shell("script -qec " + quoted(quick) + " /dev/null");
  EXPECT_EQ(short_run.out.find("rows/s"), std::string::npos) << short_run.out;
}

}  // namespace
}  // namespace armkin
