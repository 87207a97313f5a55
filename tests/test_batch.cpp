// The threaded batch APIs: parallel_for's chunks, exceptions and inline runs; fk_batch, BatchIk
// and the threaded RRP kernels give the one-row answers, in input order, bit for bit the same
// for 1, 2 and 7 threads.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include "armkin/batch.hpp"
#include "armkin/data.hpp"
#include "armkin/error.hpp"
#include "armkin/ik/rrp_batch.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/parallel.hpp"
#include "armkin/robots/rrp.hpp"
#include "robot_catalog.hpp"

namespace armkin {
namespace {

using testing::error_of;
using testing::random_configuration;
using testing::robot_file;

/// Thread counts whose results must agree; min_per_thread 1 so that each really starts threads.
std::vector<BatchOptions> thread_counts() {
  std::vector<BatchOptions> out;
  for (int threads : {1, 2, 7}) out.push_back(BatchOptions{threads, 1});
  return out;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

Model ur5() { return load_urdf_file(robot_file("ur5.urdf"), {.base = "", .tip = "tool0"}); }

TEST(Parallel, ChunksCoverTheRangeOnceInContiguousAlignedPieces) {
  for (std::size_t n : {0u, 1u, 5u, 63u, 64u, 1000u, 100003u}) {
    for (int threads : {1, 2, 3, 7}) {
      const ParallelGrain grain{1, 64};
      const ParallelPlan plan = plan_parallel(n, {threads, 1}, grain);
      std::vector<int> owner(n, -1);
      std::mutex mutex;
      std::vector<std::pair<std::size_t, std::size_t>> chunks(
          static_cast<std::size_t>(plan.workers));
      parallel_for(plan, [&](std::size_t begin, std::size_t end, int worker) {
        for (std::size_t i = begin; i < end; ++i) owner[i] = worker;
        std::lock_guard lock(mutex);
        chunks[static_cast<std::size_t>(worker)] = {begin, end};
      });
      for (std::size_t i = 0; i < n; ++i) {
        ASSERT_GE(owner[i], 0) << "n " << n << " index " << i;
      }
      EXPECT_LE(plan.workers, threads);
      for (int k = 0; k < plan.workers; ++k) {
        const auto [begin, end] = chunks[static_cast<std::size_t>(k)];
        EXPECT_EQ(begin % 64, 0u);
        EXPECT_LT(begin, end);  // no empty chunk
        EXPECT_EQ(begin, k == 0 ? 0u : chunks[static_cast<std::size_t>(k - 1)].second);
      }
      if (n > 0) {
        EXPECT_EQ(chunks.back().second, n);
      }
    }
  }
}

TEST(Parallel, SmallBatchesRunInlineOnTheCallersThread) {
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<int> elsewhere{0};
  parallel_for(100, {8, 0}, {64, 1}, [&](std::size_t, std::size_t, int) {
    if (std::this_thread::get_id() != caller) ++elsewhere;
  });
  EXPECT_EQ(elsewhere, 0);
  EXPECT_EQ(plan_parallel(100, {8, 0}, {64, 1}).workers, 1);
  EXPECT_EQ(plan_parallel(1000, {8, 0}, {64, 1}).workers, 8);
  EXPECT_EQ(plan_parallel(1000, {8, 500}, {64, 1}).workers, 2);  // min_per_thread overrides
  // threads = 1: the caller only, however large the batch.
  parallel_for(100000, {1, 1}, {}, [&](std::size_t, std::size_t, int) {
    if (std::this_thread::get_id() != caller) ++elsewhere;
  });
  EXPECT_EQ(elsewhere, 0);
  EXPECT_EQ(resolve_threads({}), static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  EXPECT_NE(error_of([] { (void)resolve_threads({-1, 0}); }).find("expected threads >= 0"),
            std::string::npos);
}

TEST(Parallel, AnExceptionInAWorkerReachesTheCallerAfterEveryChunkEnded) {
  std::atomic<int> finished{0};
  try {
    parallel_for(700, {7, 1}, {}, [&](std::size_t begin, std::size_t, int worker) {
      if (worker >= 3) throw std::runtime_error("chunk at " + std::to_string(begin));
      ++finished;
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "chunk at 300");  // the lowest failing chunk, whatever finished first
  }
  EXPECT_EQ(finished, 3);
  // An armkin::Error keeps its type.
  EXPECT_EQ(error_of([] {
              parallel_for(10, {2, 1}, {}, [](std::size_t, std::size_t, int worker) {
                if (worker == 1) throw Error("bad chunk");
              });
            }),
            "bad chunk");
}

TEST(BatchFk, EqualsOneRowFkForAnyThreadCount) {
  const Model model = ur5();
  const int tool = model.tool_frame();
  const std::size_t n = 1001, dof = static_cast<std::size_t>(model.dof());
  std::mt19937_64 rng(7);
  std::vector<double> q(n * dof);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::VectorXd qi = random_configuration(model, rng);
    for (std::size_t j = 0; j < dof; ++j) q[i * dof + j] = qi[static_cast<Eigen::Index>(j)];
  }
  Data data(model);
  std::vector<Eigen::Isometry3d> expected(n);
  std::vector<double> expected_p(3 * n);
  const int from = 2;
  for (std::size_t i = 0; i < n; ++i) {
    forward_kinematics(model, data, Eigen::Map<const Eigen::VectorXd>(&q[i * dof], 6));
    expected[i] = relative_pose(data, from, tool);
    for (int k = 0; k < 3; ++k) expected_p[3 * i + k] = data.T_root_frame[tool].translation()[k];
  }
  for (const BatchOptions& options : thread_counts()) {
    std::vector<Eigen::Isometry3d> T(n);
    fk_batch(model, tool, q, T, options, from);
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_TRUE(std::memcmp(T[i].data(), expected[i].data(), 16 * sizeof(double)) == 0)
          << "row " << i << ", " << options.threads << " threads";
    }
    std::vector<double> p(3 * n);
    fk_position_batch(model, tool, q, p, options);
    EXPECT_TRUE(same_bits(p, expected_p)) << options.threads << " threads";
  }
}

TEST(BatchFk, BadInputThrowsNamingTheFirstBadRow) {
  const Model model = ur5();
  std::vector<double> q(6 * 2000, 0.1);
  q[6 * 1500 + 2] = std::nan("");
  q[6 * 1700] = INFINITY;
  std::vector<Eigen::Isometry3d> T(2000);
  for (const BatchOptions& options : thread_counts()) {
    EXPECT_NE(error_of([&] { fk_batch(model, model.tool_frame(), q, T, options); })
                  .find("fk_batch: row 1500 of q is not finite"),
              std::string::npos);
  }
  EXPECT_NE(error_of([&] {
              fk_batch(model, model.tool_frame(), std::span<const double>(q).first(10), T);
            }).find("expected 2000 x 6 = 12000 joint values"),
            std::string::npos);
  EXPECT_NE(error_of([&] { fk_batch(model, 99, q, T); }).find("frame index 99 is out of range"),
            std::string::npos);
}

TEST(BatchIk, NumericResultsAreTheOneTargetAnswersForAnyThreadCount) {
  const Model model = ur5();
  const int tool = model.tool_frame();
  std::mt19937_64 rng(11);
  std::vector<IkTarget> targets;
  Data data(model);
  for (int i = 0; i < 60; ++i) {
    forward_kinematics(model, data, random_configuration(model, rng));
    targets.push_back(IkTarget::pose(data.T_root_frame[static_cast<size_t>(tool)]));
  }
  targets.push_back(IkTarget::position(Eigen::Vector3d(0.3, 0.2, 0.4)));
  targets.push_back(IkTarget::position(Eigen::Vector3d(5.0, 0.0, 0.0)));  // unreachable
  // No time cap: the answers must not depend on how busy the machine is.
  NumericIkOptions ik_options;
  ik_options.max_time_s = std::numeric_limits<double>::infinity();
  NumericIk one(model, tool, ik_options);
  const std::size_t n = targets.size(), dof = 6;
  std::vector<double> q_expected(n * dof, 0.0);
  std::vector<IkStatus> status_expected(n);
  for (std::size_t i = 0; i < n; ++i) {
    const IkResult r = one.solve(targets[i]);
    status_expected[i] = r.status;
    if (!r.solutions.empty()) {
      for (std::size_t j = 0; j < dof; ++j) q_expected[i * dof + j] = r.solutions.front().q[j];
    }
  }
  EXPECT_EQ(status_expected.back(), IkStatus::unreachable);
  BatchIk batch(model, tool, ik_options);
  EXPECT_EQ(batch.rrp(), nullptr);
  for (const BatchOptions& options : thread_counts()) {
    std::vector<double> q(n * dof, -1.0);
    std::vector<IkStatus> status(n);
    batch.solve(targets, q, status, options);
    EXPECT_TRUE(same_bits(q, q_expected)) << options.threads << " threads";
    EXPECT_EQ(status, status_expected) << options.threads << " threads";
    std::vector<IkResult> results(n);
    batch.solve(targets, results, options);
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(results[i].status, status_expected[i]);
      if (!results[i].solutions.empty()) {
        EXPECT_TRUE(std::memcmp(results[i].solutions.front().q.data(), &q_expected[i * dof],
                                dof * sizeof(double)) == 0);
      }
    }
  }
  const Eigen::VectorXd short_seed = Eigen::VectorXd::Zero(3);
  std::vector<double> q(n * dof);
  std::vector<IkStatus> status(n);
  EXPECT_NE(error_of([&] { batch.solve(targets, q, status, {}, &short_seed); })
                .find("expected a seed of 6 joint values"),
            std::string::npos);
  EXPECT_NE(error_of([&] { batch.solve(targets, std::span<double>(q).first(6), status); })
                .find("joint values (row-major)"),
            std::string::npos);
}

TEST(BatchIk, RrpArmUsesTheClosedFormForPositionsAndPoses) {
  const RrpParameters p;
  const Model model = make_rrp_model(p);
  const int tool = model.tool_frame();
  BatchIk batch(model, tool);
  ASSERT_NE(batch.rrp(), nullptr);
  const RrpIk ik(p);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.7, 0.7);
  std::vector<IkTarget> targets;
  Data data(model);
  for (int i = 0; i < 3000; ++i) targets.push_back(IkTarget::position({u(rng), u(rng), u(rng)}));
  targets.push_back(IkTarget::position({0.0, 0.0, 0.31 + 0.45}));  // on the base axis: singular
  for (int i = 0; i < 50; ++i) {
    forward_kinematics(model, data, random_configuration(model, rng));
    Eigen::Isometry3d T = data.T_root_frame[static_cast<size_t>(tool)];
    targets.push_back(IkTarget::pose(T));
    T.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()) * T.linear();
    targets.push_back(IkTarget::pose(T));  // an orientation this arm cannot take there
  }
  const Eigen::VectorXd seed = Eigen::Vector3d(0.5, 0.1, 0.1);
  std::vector<IkResult> reference(targets.size());
  for (const BatchOptions& options : thread_counts()) {
    std::vector<IkResult> results(targets.size());
    batch.solve(targets, results, options, &seed);
    for (std::size_t i = 0; i < targets.size(); ++i) {
      const IkTarget& t = targets[i];
      const IkResult expected =
          t.position_only
              ? ik.solve(t.T_root_tip.translation(), Eigen::Vector3d(seed))
              : rrp_pose_ik(ik, model, data, tool, t.T_root_tip, Eigen::Vector3d(seed), 1e-5);
      ASSERT_EQ(results[i].status, expected.status) << i;
      ASSERT_EQ(results[i].solutions.size(), expected.solutions.size()) << i;
      for (std::size_t s = 0; s < expected.solutions.size(); ++s) {
        ASSERT_TRUE(results[i].solutions[s].q == expected.solutions[s].q) << i;
        ASSERT_EQ(results[i].solutions[s].valid, expected.solutions[s].valid) << i;
      }
      EXPECT_EQ(results[i].message, expected.message);
    }
  }
  std::vector<IkResult> results(targets.size());
  batch.solve(targets, results, {2, 1}, &seed);
  int unreachable_poses = 0, singular = 0;
  for (const IkResult& r : results) {
    unreachable_poses += r.status == IkStatus::unreachable && !r.solutions.empty();
    singular += r.status == IkStatus::singular;
  }
  EXPECT_EQ(unreachable_poses, 50);
  EXPECT_GE(singular, 1);
}

TEST(RrpBatchThreaded, SameBitsAsTheOneThreadKernelForAnyThreadCount) {
  const RrpParameters p;
  const RrpIk ik(p);
  const std::size_t n = 100003;  // not a multiple of any SIMD width
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.7, 0.7);
  std::vector<double> x(n), y(n), z(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = u(rng), y[i] = u(rng), z[i] = u(rng);
  x[17] = std::nan("");
  std::vector<double> a0(n), b0(n), c0(n);
  std::vector<IkStatus> s0(n);
  rrp_ik_batch(ik, {x, y, z}, {a0, b0, c0}, s0);
  std::vector<double> fx0(n), fy0(n), fz0(n);
  rrp_fk_batch(p, {a0, b0, c0}, {fx0, fy0, fz0});
  for (const BatchOptions& options : thread_counts()) {
    std::vector<double> a(n), b(n), c(n);
    std::vector<IkStatus> s(n);
    rrp_ik_batch(ik, {x, y, z}, {a, b, c}, s, options);
    EXPECT_TRUE(same_bits(a, a0) && same_bits(b, b0) && same_bits(c, c0))
        << options.threads << " threads";
    EXPECT_EQ(s, s0);
    std::vector<double> fx(n), fy(n), fz(n);
    rrp_fk_batch(p, {a, b, c}, {fx, fy, fz}, options);
    EXPECT_TRUE(same_bits(fx, fx0) && same_bits(fy, fy0) && same_bits(fz, fz0))
        << options.threads << " threads";
  }
  EXPECT_EQ(s0[17], IkStatus::invalid_input);
  std::vector<double> shorter(n - 1);
  EXPECT_NE(error_of([&] { rrp_fk_batch(p, {x, y, z}, {shorter, fy0, fz0}, BatchOptions{}); })
                .find("expected spans of equal length"),
            std::string::npos);
}

}  // namespace
}  // namespace armkin
