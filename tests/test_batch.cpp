// The threaded batch APIs: parallel_for's chunks, exceptions and inline runs; fk_batch and the
// threaded RRP kernels (IkSolver's batches: test_ik_solver.cpp) give the one-row answers, in input
// order, bit for bit the same for 1, 2 and 7 threads.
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

Model ur5() {
  return load_urdf_file(robot_file("ur5.urdf"), {.base = "", .tip = "tool0"});
}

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
  EXPECT_EQ(resolve_threads({}),
            static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  EXPECT_NE(error_of([] {
              (void)resolve_threads({-1, 0});
            }).find("expected threads >= 0"),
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
    EXPECT_NE(error_of([&] {
                fk_batch(model, model.tool_frame(), q, T, options);
              }).find("fk_batch: row 1500 of q is not finite"),
              std::string::npos);
  }
  EXPECT_NE(error_of([&] {
              fk_batch(model, model.tool_frame(), std::span<const double>(q).first(10), T);
            }).find("expected 2000 x 6 = 12000 joint values"),
            std::string::npos);
  EXPECT_NE(error_of([&] { fk_batch(model, 99, q, T); }).find("frame index 99 is out of range"),
            std::string::npos);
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
  EXPECT_NE(error_of([&] {
              rrp_fk_batch(p, {x, y, z}, {shorter, fy0, fz0}, BatchOptions{});
            }).find("expected spans of equal length"),
            std::string::npos);
}

}  // namespace
}  // namespace armkin
