// The closed forms' batch lanes (AnalyticIk::solve_nearest_lanes: eight targets at once,
// src/ik/analytic/batch_kernels.hpp) against solve_nearest, on UR arms and spherical-wrist arms
// from URDF, DH and built-in models: random targets, wrist singular, elbow stretched,
// unreachable, rounded and weighted ones among them, with and without seeds, through IkSolver's
// q/status batch.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "armkin/data.hpp"
#include "armkin/ik/analytic.hpp"
#include "armkin/ik/solver.hpp"
#include "armkin/io/dh.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/robots/dh_arms.hpp"
#include "armkin/robots/registry.hpp"
#include "ik/analytic/batch_kernels.hpp"
#include "robot_catalog.hpp"

namespace armkin {
namespace {

using testing::robot_file;

struct Arm {
  std::string name;
  Model model;
};

/// Arms of both families the lanes serve: three parallel axes, spherical wrist.
std::vector<Arm> lane_arms() {
  std::vector<Arm> arms;
  for (const char* file : {"ur5.urdf", "ur10.urdf", "ur5e.urdf", "kuka_kr210.urdf",
                           "abb_irb2400.urdf", "fanuc_lrmate200ic.urdf"}) {
    arms.push_back({file, load_urdf_file(robot_file(file), {.base = "", .tip = "tool0"})});
  }
  for (const char* file : {"ur5.dh", "puma560.dh"}) {
    arms.push_back({file, load_dh_file(robot_file(file))});
  }
  for (const char* name : {"ur5e", "puma560"}) {
    arms.push_back({std::string("builtin ") + name, make_builtin_robot(name)});
  }
  // Off its ideal geometry by rounding's size (axis 4 tilted by 1e-14 rad): the lanes still
  // answer (residuals within 1e-13), with a wider margin for the elbow's misses.
  DhTable tilted = ur5_dh_table();
  tilted.rows[2].alpha += 1e-14;
  arms.push_back({"ur5 tilted 1e-14 rad", make_dh_model(tilted)});
  return arms;
}

/// What kind of target n is: most regular, some at the closed form's special cases.
enum class Kind { regular, wrist_singular, stretched, unreachable, rounded, weighted };
Kind kind_of(int n) {
  switch (n % 16) {
    case 3:
      return Kind::wrist_singular;
    case 6:
      return Kind::stretched;
    case 9:
      return Kind::unreachable;
    case 12:
      return Kind::rounded;
    case 15:
      return Kind::weighted;
    default:
      return Kind::regular;
  }
}

TEST(IkBatchLanes, AgreeWithSolveNearestOnEveryArm) {
  const int count = testing::test_count(320);
  for (const Arm& arm : lane_arms()) {
    const Model& m = arm.model;
    const std::size_t dof = static_cast<std::size_t>(m.dof());
    // The weighted targets go to the numerical solver: no CPU-time cap, so that its answers
    // depend on the target and seed only, not on the machine's load (an ASan build under load
    // once ran out of the 5 ms cap on one of them, in one of the two thread counts).
    IkSolverOptions options;
    options.numeric.max_time_s = std::numeric_limits<double>::infinity();
    IkSolver solver(m, m.tool_frame(), options);
    ASSERT_EQ(solver.method(), IkMethod::analytic) << arm.name;
    ASSERT_TRUE(solver.analytic()->has_lanes()) << arm.name;
    Data data(m);
    std::mt19937_64 rng(testing::test_seed() + 17);
    std::normal_distribution<double> noise(0.0, 0.05);
    std::vector<IkTarget> targets;
    // Seeds near each generating q, and seeds beyond the limits (the copies nearest them are
    // clamped to the limits).
    std::vector<double> near_seeds, far_seeds;
    for (int n = 0; n < count; ++n) {
      Eigen::VectorXd q = testing::random_configuration(m, rng);
      const Kind kind = kind_of(n);
      if (kind == Kind::wrist_singular) q[4] = 0.0;
      if (kind == Kind::stretched) q[2] = 0.0;
      forward_kinematics(m, data, q);
      Eigen::Isometry3d T = data.T_root_frame[static_cast<std::size_t>(m.tool_frame())];
      if (kind == Kind::unreachable) T.translation() += Eigen::Vector3d(50.0, 0.0, 0.0);
      if (kind == Kind::rounded) T.linear()(0, 1) += 1e-9;
      IkTarget target = IkTarget::pose(T);
      if (kind == Kind::weighted) target.weights[5] = 0.5;
      targets.push_back(target);
      for (std::size_t j = 0; j < dof; ++j) {
        near_seeds.push_back(q[static_cast<Eigen::Index>(j)] + noise(rng));
        const Joint& joint = m.joints()[static_cast<std::size_t>(m.dof_joint(static_cast<int>(j)))];
        far_seeds.push_back((n + j) % 2 == 0 ? joint.lower - 1.0 : joint.upper + 2.0);
      }
    }
    for (const std::vector<double>* seeds :
         {static_cast<std::vector<double>*>(nullptr), &near_seeds, &far_seeds}) {
      const bool seeded = seeds != nullptr;
      const std::string how = !seeded ? "" : seeds == &near_seeds ? " near seeds" : " far seeds";
      const std::span<const double> seed_rows =
          seeded ? std::span<const double>(*seeds) : std::span<const double>();
      std::vector<double> q(targets.size() * dof), q2(targets.size() * dof);
      std::vector<IkStatus> status(targets.size()), status2(targets.size());
      solver.solve(targets, q, status, {.threads = 1}, seed_rows);
      solver.solve(targets, q2, status2, {.threads = 2}, seed_rows);
      EXPECT_EQ(q, q2) << arm.name << ": the thread count changed an answer";
      EXPECT_EQ(status, status2) << arm.name;
      // The lanes alone, AnalyticIk::kLanes targets at a time: which they solve themselves.
      constexpr int width = AnalyticIk::kLanes;
      int in_lanes = 0;
      for (std::size_t i = 0; i < targets.size(); i += width) {
        const Eigen::Isometry3d* T[width];
        const double* seed[width];
        std::vector<double> rows(width * dof);
        double* row[width];
        for (int l = 0; l < width; ++l) {
          const std::size_t n = std::min(i + static_cast<std::size_t>(l), targets.size() - 1);
          T[l] = &targets[n].T_root_tip;
          seed[l] = seeded ? &(*seeds)[n * dof] : nullptr;
          row[l] = &rows[static_cast<std::size_t>(l) * dof];
        }
        const unsigned solved = solver.analytic()->solve_nearest_lanes(T, seed, row, width);
        for (int l = 0; l < width && i + static_cast<std::size_t>(l) < targets.size(); ++l) {
          if (((solved >> l) & 1u) == 0) continue;
          const Kind kind = kind_of(static_cast<int>(i) + l);
          if (kind == Kind::weighted) continue;  // the batch gives it to the numerical solver
          ++in_lanes;
          EXPECT_EQ(status[i + static_cast<std::size_t>(l)], IkStatus::solved)
              << arm.name << " target " << i + static_cast<std::size_t>(l)
              << ": the lanes solved a target solve_nearest calls otherwise";
          EXPECT_NE(kind, Kind::unreachable);
          EXPECT_NE(kind, Kind::rounded);
          for (std::size_t j = 0; j < dof; ++j) {
            EXPECT_EQ(rows[static_cast<std::size_t>(l) * dof + j],
                      q[(i + static_cast<std::size_t>(l)) * dof + j])
                << arm.name;
          }
        }
      }
      // Regular targets are 11 in 16: nearly all of them go through the lanes.
      EXPECT_GT(in_lanes, count * 10 / 16) << arm.name << how;
      // The same solution as solve_nearest's (branch and copies), reaching the target alike:
      // within 1e-12 rad but near singularities, where two closed forms' rounding grows apart
      // (8e-8 rad seen with the wrist 0.002 rad and the elbow 0.0009 rad from singular, both
      // within 1e-14 of the target; a polish of one at 1e-13 moves it by ~1e-11).
      int apart = 0;
      for (std::size_t n = 0; n < targets.size(); ++n) {
        Eigen::VectorXd seed;
        if (seeded) seed = Eigen::Map<const Eigen::VectorXd>(&(*seeds)[n * dof], m.dof());
        const IkResult& one = solver.solve_preferred(targets[n], seeded ? &seed : nullptr);
        ASSERT_EQ(status[n], one.status) << arm.name << " target " << n << how;
        double gap = 0.0;
        for (std::size_t j = 0; j < dof; ++j) {
          const double expected =
              one.solutions.empty() ? 0.0 : one.solutions.front().q[static_cast<Eigen::Index>(j)];
          gap = std::max(gap, std::abs(q[n * dof + j] - expected));
        }
        EXPECT_LT(gap, 1e-6) << arm.name << " target " << n << how;
        apart += gap > 1e-12 ? 1 : 0;
        const Kind kind = kind_of(static_cast<int>(n));
        if (status[n] == IkStatus::solved && kind != Kind::weighted && kind != Kind::rounded) {
          forward_kinematics(m, data, Eigen::Map<const Eigen::VectorXd>(&q[n * dof], m.dof()));
          const Eigen::Isometry3d& T = data.T_root_frame[static_cast<std::size_t>(m.tool_frame())];
          const double miss = (T.matrix() - targets[n].T_root_tip.matrix()).cwiseAbs().maxCoeff();
          EXPECT_LE(miss, 1e-9)  // solve_impl accepts a polish to 1e-9 (an elbow near its fold)
              << arm.name << " target " << n << how;
        }
      }
      EXPECT_LE(apart, 1 + count / 100) << arm.name << how;
    }
  }
}

TEST(IkBatchLanes, AnElbowAtItsFoldIsLeftToSolveNearest) {
  // Elbows stretched or folded (q3 = phi3 or phi3 + pi: cos a = +-1), on the UR arms next to a
  // singular wrist (q5 0.01 rad from pi), where the lanes' and solve_nearest's rounding of cos a
  // differ by up to 1e-12: solve_nearest may see one root where the lanes see two, 3e-6 rad
  // apart (seen on the built-in UR5e). The lanes give such a target to solve_nearest, or its
  // answer.
  for (const Arm& arm : lane_arms()) {
    const Model& m = arm.model;
    IkSolver solver(m, m.tool_frame());
    const detail::BatchChain chain =
        detail::batch_chain(*detect_analytic(m, m.tool_frame()).structure, 10.0, 1e-12);
    const double phi3 = chain.family == AnalyticFamily::three_parallel
                            ? chain.parallel.common.phi3
                            : chain.spherical.common.phi3;
    Data data(m);
    std::mt19937_64 rng(testing::test_seed() + 41);
    std::uniform_real_distribution<double> off(-0.01, 0.01);
    int answered = 0;
    for (int group = 0; group < 250; ++group) {
      Eigen::Isometry3d T[AnalyticIk::kLanes];
      const Eigen::Isometry3d* target[AnalyticIk::kLanes];
      const double* seed[AnalyticIk::kLanes] = {};
      double rows[AnalyticIk::kLanes][6];
      double* row[AnalyticIk::kLanes];
      for (int l = 0; l < AnalyticIk::kLanes; ++l) {
        Eigen::VectorXd q = testing::random_configuration(m, rng);
        q[2] = phi3 + (group % 2 == 0 ? 0.0 : std::numbers::pi);
        const double near_pi = (l % 2 == 0 ? std::numbers::pi : -std::numbers::pi) + off(rng);
        if (chain.family == AnalyticFamily::three_parallel) q[4] = near_pi;
        forward_kinematics(m, data, q);
        T[l] = data.T_root_frame[static_cast<std::size_t>(m.tool_frame())];
        target[l] = &T[l];
        row[l] = rows[l];
      }
      const unsigned solved =
          solver.analytic()->solve_nearest_lanes(target, seed, row, AnalyticIk::kLanes);
      for (int l = 0; l < AnalyticIk::kLanes; ++l) {
        if (((solved >> l) & 1u) == 0) continue;
        ++answered;
        const IkResult& one = solver.solve_preferred(IkTarget::pose(T[l]), nullptr);
        ASSERT_EQ(one.status, IkStatus::solved) << arm.name;
        for (int j = 0; j < 6; ++j) {
          EXPECT_NEAR(rows[l][j], one.solutions.front().q[j], 1e-9) << arm.name << " joint " << j;
        }
      }
    }
    RecordProperty(arm.name + " answered", answered);
  }
}

TEST(IkBatchLanes, EveryCompiledVariantGivesTheSameAnswers) {
  // The kernels are compiled for the baseline and, with GCC on x86-64, for x86-64-v3 and v4: each
  // this processor runs gives the answers of the baseline (to rounding, which the baseline does
  // without fused multiply-adds: 2e-12 rad seen) for the same lanes, on an arm of each family.
  const std::vector<detail::BatchVariant> variants = detail::batch_variants();
  ASSERT_EQ(std::string(variants.front().name), "baseline");
  for (const char* file : {"ur5.urdf", "kuka_kr210.urdf"}) {
    const Model m = load_urdf_file(robot_file(file), {.base = "", .tip = "tool0"});
    const AnalyticStructure s = *detect_analytic(m, m.tool_frame()).structure;
    const detail::BatchChain chain = detail::batch_chain(s, 10.0, 1e-12);
    ASSERT_TRUE(chain.usable) << file;
    auto solve = [&](const detail::BatchVariant& v, const detail::BatchTargets& in,
                     detail::BatchAnswers& out) {
      if (chain.family == AnalyticFamily::three_parallel) {
        v.parallel(chain.parallel, in, out);
      } else {
        v.spherical(chain.spherical, in, out);
      }
    };
    Data data(m);
    std::mt19937_64 rng(testing::test_seed() + 29);
    int solved = 0, differ = 0;
    for (int group = 0; group < 40; ++group) {
      detail::BatchTargets in;
      for (int l = 0; l < detail::kBatchLanes; ++l) {
        const Eigen::VectorXd q = testing::random_configuration(m, rng);
        forward_kinematics(m, data, q);
        const Eigen::Isometry3d& T = data.T_root_frame[static_cast<std::size_t>(m.tool_frame())];
        for (int r = 0; r < 3; ++r) {
          for (int c = 0; c < 3; ++c) in.R[3 * r + c][l] = T.linear()(r, c);
          in.t[r][l] = T.translation()[r];
        }
        for (int j = 0; j < 6; ++j) in.ref[j][l] = 0.0;
      }
      detail::BatchAnswers expected;
      solve(variants.front(), in, expected);
      solved += std::popcount(expected.solved);
      for (const detail::BatchVariant& v : variants) {
        detail::BatchAnswers out;
        solve(v, in, out);
        differ += std::popcount(out.solved ^ expected.solved);
        for (int l = 0; l < detail::kBatchLanes; ++l) {
          if (((out.solved & expected.solved) >> l & 1u) == 0) continue;
          for (int j = 0; j < 6; ++j) {
            EXPECT_NEAR(out.q[j][l], expected.q[j][l], 1e-10) << file << " " << v.name;
          }
        }
      }
    }
    EXPECT_GT(solved, 40 * detail::kBatchLanes * 3 / 4) << file;
    // A lane whose residual lies at solve_impl's 1e-13 (the KR210's URDF is within the detection
    // tolerance of its ideal geometry, not exactly ideal) may go either way.
    EXPECT_LE(differ, solved / 10) << file << ": variants disagree on which lanes they solve";
  }
}

}  // namespace
}  // namespace armkin
