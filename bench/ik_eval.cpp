// ik_eval: armkin's NumericIk against KDL's ChainIkSolverPos_NR_JL and ChainIkSolverPos_LMA on the
// same seeded random reachable targets (FK of random in-limit configurations), in one run.
// Every answer is checked by the same test with armkin FK: tip within 1e-5 m and 1e-5 rad of the
// target, every joint within its limits. Times are per solve, one thread. armkin runs with its
// default options (no seed: mid-limits); KDL starts at mid-limits (0 for unbounded joints) with
// the loosest stop that still implies the test: NR_JL (pinv velocity solver, 100 iterations) at
// 5e-6 per twist component, LMA (unit weights, 500 iterations) at 1e-5 on the twist norm.
#include <fmt/format.h>
#include <time.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "armkin/error.hpp"
#include "armkin/ik/numeric.hpp"
#include "armkin/ik/random.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/pose.hpp"

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kPi = std::numbers::pi;
constexpr double kPositionTolerance = 1e-5;     // m
constexpr double kOrientationTolerance = 1e-5;  // rad

struct Robot {
  std::string name, urdf, base, tip;
};

// The six arms of the comparison (chains from data/robots/SOURCES.md).
std::vector<Robot> default_robots() {
  const std::string dir = std::string(ARMKIN_DATA_DIR) + "/robots/";
  return {{"ur5", dir + "ur5.urdf", "base_link", "tool0"},
          {"panda", dir + "panda.urdf", "panda_link0", "panda_hand_tcp"},
          {"iiwa14", dir + "iiwa14.urdf", "base", "iiwa_link_7"},
          {"kinova_gen3", dir + "kinova_gen3.urdf", "base_link", "end_effector_link"},
          {"kuka_kr210", dir + "kuka_kr210.urdf", "base_link", "tool0"},
          {"jaco2_j2s7s300", dir + "jaco2_j2s7s300.urdf", "base", "j2s7s300_link_7"}};
}

/// Success rate and time figures of one solver on one robot.
struct Figures {
  int solved = 0, count = 0;
  std::vector<double> times_us;  // wall clock per solve
  double cpu_us = 0.0;           // CPU time of the thread over all solves (and their timing)
  double mean() const {
    double s = 0.0;
    for (double t : times_us) s += t;
    return times_us.empty() ? 0.0 : s / static_cast<double>(times_us.size());
  }
  double quantile(double p) {
    if (times_us.empty()) return 0.0;
    std::sort(times_us.begin(), times_us.end());
    const auto i = static_cast<size_t>(std::ceil(p * static_cast<double>(times_us.size()))) - 1;
    return times_us[std::min(i, times_us.size() - 1)];
  }
};

/// CPU time of this thread, s: unlike the wall clock, it does not count time spent preempted.
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// The comparison's test: armkin FK of q within tolerance of the target and q within limits.
bool meets_target(const armkin::Model& model, armkin::Data& data, int tip, const Eigen::VectorXd& q,
                  const Eigen::Isometry3d& T_target) {
  if (!q.allFinite() || !armkin::within_limits(model, q)) return false;
  armkin::forward_kinematics(model, data, q);
  const Eigen::Isometry3d& T = data.T_root_frame[static_cast<size_t>(tip)];
  return (T.translation() - T_target.translation()).norm() <= kPositionTolerance &&
         armkin::rotation_distance(T.linear(), T_target.linear()) <= kOrientationTolerance;
}

/// Moves revolute values by whole turns into their limits when that is possible (same pose):
/// KDL's solvers do not, and this keeps their answers from failing on that alone.
void normalise_turns(const armkin::Model& model, Eigen::VectorXd& q) {
  for (int i = 0; i < model.dof(); ++i) {
    const armkin::Joint& joint = model.joints()[static_cast<size_t>(model.dof_joint(i))];
    if (joint.type == armkin::JointType::prismatic || !std::isfinite(joint.lower)) continue;
    const double k = std::ceil((joint.lower - q[i]) / (2.0 * kPi));
    const double moved = q[i] + 2.0 * kPi * k;
    if (moved <= joint.upper) q[i] = moved;
  }
}

KDL::Frame to_kdl(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d& R = T.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                  R(2, 1), R(2, 2)),
                    KDL::Vector(T.translation().x(), T.translation().y(), T.translation().z()));
}

struct Row {
  std::string robot;
  int dof;
  Figures armkin, nr_jl, lma;
  double mean_iterations = 0.0, mean_restarts = 0.0;
};

Row evaluate(const Robot& robot, int count, std::uint64_t seed) {
  const armkin::Model model = armkin::load_urdf_file(robot.urdf, {robot.base, robot.tip});
  const int tip = model.tool_frame();
  const int n = model.dof();
  KDL::Tree tree;
  KDL::Chain chain;
  if (!kdl_parser::treeFromFile(robot.urdf, tree) || !tree.getChain(robot.base, robot.tip, chain)) {
    throw armkin::Error(fmt::format("{}: KDL could not read the chain {} -> {}", robot.urdf,
                                    robot.base, robot.tip));
  }
  if (static_cast<int>(chain.getNrOfJoints()) != n) {
    throw armkin::Error(fmt::format("{}: KDL has {} joints on the chain, armkin {}", robot.urdf,
                                    chain.getNrOfJoints(), n));
  }
  const Eigen::VectorXd lower = model.lower_limits(), upper = model.upper_limits();
  KDL::JntArray q_min(static_cast<unsigned>(n)), q_max(static_cast<unsigned>(n)),
      q_mid(static_cast<unsigned>(n)), q_out(static_cast<unsigned>(n));
  armkin::NumericIk ik(model, tip);
  const Eigen::VectorXd mid = ik.default_seed();
  for (int i = 0; i < n; ++i) {
    q_min(static_cast<unsigned>(i)) = std::isfinite(lower[i]) ? lower[i] : -1e9;
    q_max(static_cast<unsigned>(i)) = std::isfinite(upper[i]) ? upper[i] : 1e9;
    q_mid(static_cast<unsigned>(i)) = mid[i];
  }
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainIkSolverVel_pinv ik_vel(chain);
  KDL::ChainIkSolverPos_NR_JL nr_jl(chain, q_min, q_max, fk, ik_vel, 100, 5e-6);
  Eigen::Matrix<double, 6, 1> L = Eigen::Matrix<double, 6, 1>::Ones();
  KDL::ChainIkSolverPos_LMA lma(chain, L, 1e-5, 500);

  // Targets: FK of random in-limit configurations (unbounded joints in [-pi, pi]).
  armkin::Xoshiro256 rng(seed);
  armkin::Data data(model);
  std::vector<Eigen::Isometry3d> targets;
  for (int t = 0; t < count; ++t) {
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i) {
      q[i] = std::isfinite(lower[i]) ? rng.uniform(lower[i], upper[i]) : rng.uniform(-kPi, kPi);
    }
    armkin::forward_kinematics(model, data, q);
    targets.push_back(data.T_root_frame[static_cast<size_t>(tip)]);
    if (t < 10) {  // the two models must agree before their IK is compared
      KDL::JntArray qk(static_cast<unsigned>(n));
      for (int i = 0; i < n; ++i) qk(static_cast<unsigned>(i)) = q[i];
      KDL::Frame F;
      fk.JntToCart(qk, F);
      const double d =
          (Eigen::Vector3d(F.p.x(), F.p.y(), F.p.z()) - targets.back().translation()).norm();
      if (d > 1e-9)
        throw armkin::Error(fmt::format("{}: KDL and armkin FK differ by {} m", robot.name, d));
    }
  }

  Row row{robot.name, n, {}, {}, {}};
  std::vector<Eigen::VectorXd> answers(targets.size());
  long iterations = 0, restarts = 0;
  double cpu0 = thread_cpu_s();
  for (size_t t = 0; t < targets.size(); ++t) {
    const auto t0 = Clock::now();
    const armkin::IkResult r = ik.solve(armkin::IkTarget::pose(targets[t]));
    const auto t1 = Clock::now();
    row.armkin.times_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    if (r.ok()) answers[t] = r.solutions.front().q;
    iterations += r.iterations;
    restarts += r.restarts;
  }
  row.armkin.cpu_us = 1e6 * (thread_cpu_s() - cpu0);
  for (size_t t = 0; t < targets.size(); ++t) {
    row.armkin.solved +=
        answers[t].size() == n && meets_target(model, data, tip, answers[t], targets[t]);
  }
  for (int which = 0; which < 2; ++which) {
    Figures& f = which == 0 ? row.nr_jl : row.lma;
    cpu0 = thread_cpu_s();
    for (size_t t = 0; t < targets.size(); ++t) {
      const KDL::Frame F = to_kdl(targets[t]);
      const auto t0 = Clock::now();
      if (which == 0) {
        nr_jl.CartToJnt(q_mid, F, q_out);
      } else {
        lma.CartToJnt(q_mid, F, q_out);
      }
      const auto t1 = Clock::now();
      f.times_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      answers[t].resize(n);
      for (int i = 0; i < n; ++i) answers[t][i] = q_out(static_cast<unsigned>(i));
    }
    f.cpu_us = 1e6 * (thread_cpu_s() - cpu0);
    for (size_t t = 0; t < targets.size(); ++t) {
      normalise_turns(model, answers[t]);
      f.solved += meets_target(model, data, tip, answers[t], targets[t]);
    }
  }
  row.armkin.count = row.nr_jl.count = row.lma.count = count;
  row.mean_iterations = static_cast<double>(iterations) / count;
  row.mean_restarts = static_cast<double>(restarts) / count;
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"armkin NumericIk vs KDL NR_JL and LMA on seeded random reachable targets"};
  std::string robot_name, urdf, base, tip;
  int count = 10000;
  std::uint64_t seed = 1;
  app.add_option("--robot", robot_name,
                 "one of the default arms (ur5, panda, iiwa14, kinova_gen3, "
                 "kuka_kr210, jaco2_j2s7s300); default: all six");
  app.add_option("--urdf", urdf, "a URDF file instead of the six arms");
  app.add_option("--base", base, "base link of the chain (with --urdf; default: the root link)");
  app.add_option("--tip", tip, "tip link of the chain (with --urdf; default: the default tip)");
  app.add_option("--count", count, "targets per robot")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "seed of the target generator");
  CLI11_PARSE(app, argc, argv);

  std::vector<Robot> robots;
  if (!urdf.empty()) {
    try {  // empty base or tip: the URDF's root and default tip, named for KDL
      const armkin::ChainSelection chain = armkin::inspect_urdf_file(urdf).resolve({base, tip});
      const std::string name =
          robot_name.empty() ? std::filesystem::path(urdf).stem().string() : robot_name;
      robots.push_back({name, urdf, chain.base, chain.tip});
    } catch (const armkin::Error& e) {
      fmt::print(stderr, "{}\n", e.what());
      return 2;
    }
  } else {
    for (const auto& r : default_robots()) {
      if (robot_name.empty() || r.name == robot_name) robots.push_back(r);
    }
    if (robots.empty()) {
      fmt::print(stderr, "unknown robot '{}'\n", robot_name);
      return 2;
    }
  }
  fmt::print(
      "{} targets per robot, seed {}; success = within {} m and {} rad (armkin FK) and "
      "within limits; times per solve in us (mean, median, p99: wall clock; cpu_mean: thread CPU "
      "time)\n\n",
      count, seed, kPositionTolerance, kOrientationTolerance);
  fmt::print("{:<16} {:>3}  {:<10} {:>9} {:>8} {:>8} {:>8} {:>8}   {}\n", "robot", "dof", "solver",
             "success%", "mean", "median", "p99", "cpu_mean", "notes");
  for (const auto& robot : robots) {
    try {
      Row row = evaluate(robot, count, seed);
      auto line = [&](const char* solver, Figures& f, const std::string& note) {
        fmt::print("{:<16} {:>3}  {:<10} {:>9.2f} {:>8.1f} {:>8.1f} {:>8.1f} {:>8.1f}   {}\n",
                   row.robot, row.dof, solver, 100.0 * f.solved / f.count, f.mean(),
                   f.quantile(0.5), f.quantile(0.99), f.cpu_us / f.count, note);
      };
      line("armkin", row.armkin,
           fmt::format("{:.1f} iterations, {:.2f} restarts on average", row.mean_iterations,
                       row.mean_restarts));
      line("kdl_nr_jl", row.nr_jl, "");
      line("kdl_lma", row.lma, "");
    } catch (const armkin::Error& e) {
      fmt::print(stderr, "{}: {}\n", robot.name, e.what());
      return 2;
    }
  }
  return 0;
}
