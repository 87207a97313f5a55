// RRP arm: forward and inverse kinematics, one call and batches of 1e6 points (ns per point).
// The batch lines report items_per_second and ns_per_point (CPU time); the label names the
// instruction set of the kernel that ran. BM_RrpFkKernel / BM_RrpIkKernel time each compiled
// variant of the branch-free kernels alone (argument 0 = baseline, 1 = AVX2, 2 = AVX-512F).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "armkin/ik/rrp.hpp"
#include "armkin/ik/rrp_batch.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/robots/rrp.hpp"
#include "ik/rrp_batch_kernels.hpp"

namespace {

using armkin::RrpParameters;

constexpr size_t kBatch = 1'000'000;

struct Points {
  std::vector<double> t1, t2, d;  // random in-limit configurations
  std::vector<double> x, y, z;    // the IK workspace mix below
  size_t reachable = 0, unreachable = 0, on_axis = 0;
};

// FK input: random in-limit configurations of the default arm (theta1 in (-3.1, 3.1), theta2 in
// (-1.5, 1.5), d in (0, 0.3) m). IK input, a realistic workspace mix of the default arm: 98% the
// tool positions of those configurations (solved), 1% beyond the outer sphere and 1% inside the
// inner one (unreachable), and 1 in 10,000 on the base axis (singular: solved by RrpIk::solve).
const Points& points() {
  static const Points p = [] {
    Points out;
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const RrpParameters params;
    for (size_t i = 0; i < kBatch; ++i) {
      out.t1.push_back(-3.1 + 6.2 * u(rng));
      out.t2.push_back(-1.5 + 3.0 * u(rng));
      out.d.push_back(0.3 * u(rng));
    }
    out.x.resize(kBatch), out.y.resize(kBatch), out.z.resize(kBatch);
    armkin::rrp_fk_batch(params, {out.t1, out.t2, out.d}, {out.x, out.y, out.z});
    const double reach_lo = params.L2 + params.d_lower, reach_hi = params.L2 + params.d_upper;
    for (size_t i = 0; i < kBatch; ++i) {
      const double kind = u(rng);
      if (kind < 0.0001) {
        out.x[i] = 0.0, out.y[i] = 0.0, ++out.on_axis;
      } else if (kind < 0.02) {
        // Same direction from the shoulder, a radius outside [reach_lo, reach_hi].
        const double scale =
            (kind < 0.01 ? reach_hi * (1.0 + u(rng)) : reach_lo * u(rng)) / (params.L2 + out.d[i]);
        out.x[i] *= scale, out.y[i] *= scale;
        out.z[i] = params.L1 + (out.z[i] - params.L1) * scale;
        ++out.unreachable;
      } else {
        ++out.reachable;
      }
    }
    return out;
  }();
  return p;
}

void per_point(benchmark::State& state) {
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kBatch));
  state.counters["ns_per_point"] =
      benchmark::Counter(static_cast<double>(state.iterations() * kBatch),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_RrpFkModel(benchmark::State& state) {
  const armkin::Model model = armkin::make_rrp_model();
  armkin::Data data(model);
  const Points& p = points();
  size_t i = 0;
  for (auto _ : state) {
    armkin::forward_kinematics(model, data, Eigen::Vector3d(p.t1[i], p.t2[i], p.d[i]));
    benchmark::DoNotOptimize(data.T_root_frame.back());
    i = (i + 1) % kBatch;
  }
}
BENCHMARK(BM_RrpFkModel);

// The scalar solver on the IK mix, one target per call.
void BM_RrpIkSolve(benchmark::State& state) {
  const armkin::RrpIk ik{RrpParameters{}};
  const Points& p = points();
  size_t i = 0;
  for (auto _ : state) {
    armkin::IkResult r = ik.solve(Eigen::Vector3d(p.x[i], p.y[i], p.z[i]));
    benchmark::DoNotOptimize(r);
    i = (i + 1) % kBatch;
  }
}
BENCHMARK(BM_RrpIkSolve);

// The scalar closed form with libm, as rrp_fk_batch computed it before the kernels (reference).
void BM_RrpFkScalarLibm(benchmark::State& state) {
  const RrpParameters params;
  const Points& p = points();
  std::vector<double> x(kBatch), y(kBatch), z(kBatch);
  for (auto _ : state) {
    for (size_t i = 0; i < kBatch; ++i) {
      const double reach = params.L2 + p.d[i];
      const double horizontal = reach * std::cos(p.t2[i]);
      x[i] = -horizontal * std::sin(p.t1[i]);
      y[i] = horizontal * std::cos(p.t1[i]);
      z[i] = params.L1 + reach * std::sin(p.t2[i]);
    }
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
  }
  per_point(state);
}
BENCHMARK(BM_RrpFkScalarLibm)->Unit(benchmark::kMillisecond);

void BM_RrpFkBatch(benchmark::State& state) {
  const Points& p = points();
  std::vector<double> x(kBatch), y(kBatch), z(kBatch);
  for (auto _ : state) {
    armkin::rrp_fk_batch(RrpParameters{}, {p.t1, p.t2, p.d}, {x, y, z});
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
  }
  per_point(state);
  state.SetLabel(std::string(to_string(armkin::detail::rrp_simd_selected())));
}
BENCHMARK(BM_RrpFkBatch)->Unit(benchmark::kMillisecond);

void BM_RrpIkBatch(benchmark::State& state) {
  const armkin::RrpIk ik{RrpParameters{}};
  const Points& p = points();
  std::vector<double> t1(kBatch), t2(kBatch), d(kBatch);
  std::vector<armkin::IkStatus> status(kBatch);
  for (auto _ : state) {
    armkin::rrp_ik_batch(ik, {p.x, p.y, p.z}, {t1, t2, d}, status);
    benchmark::DoNotOptimize(t1.data());
    benchmark::ClobberMemory();
  }
  per_point(state);
  state.SetLabel(std::string(to_string(armkin::detail::rrp_simd_selected())) + ", " +
                 std::to_string(p.reachable) + " reachable, " + std::to_string(p.unreachable) +
                 " unreachable, " + std::to_string(p.on_axis) + " on the axis");
}
BENCHMARK(BM_RrpIkBatch)->Unit(benchmark::kMillisecond);

void BM_RrpFkKernel(benchmark::State& state) {
  const auto simd = static_cast<armkin::detail::RrpSimd>(state.range(0));
  if (!armkin::detail::rrp_simd_supported(simd)) {
    state.SkipWithError("not supported by this processor");
    return;
  }
  const Points& p = points();
  const RrpParameters params;
  std::vector<double> x(kBatch), y(kBatch), z(kBatch);
  for (auto _ : state) {
    benchmark::DoNotOptimize(armkin::detail::rrp_fk_kernel(
        simd, params, p.t1.data(), p.t2.data(), p.d.data(), x.data(), y.data(), z.data(), kBatch));
    benchmark::ClobberMemory();
  }
  per_point(state);
  state.SetLabel(std::string(to_string(simd)));
}
BENCHMARK(BM_RrpFkKernel)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

// The kernel alone on the IK mix (the on-axis points stay pending: no solve() here).
void BM_RrpIkKernel(benchmark::State& state) {
  const auto simd = static_cast<armkin::detail::RrpSimd>(state.range(0));
  if (!armkin::detail::rrp_simd_supported(simd)) {
    state.SkipWithError("not supported by this processor");
    return;
  }
  const Points& p = points();
  const armkin::detail::RrpIkFast fast = armkin::detail::rrp_ik_fast(RrpParameters{});
  std::vector<double> t1(kBatch), t2(kBatch), d(kBatch);
  std::vector<armkin::IkStatus> status(kBatch);
  for (auto _ : state) {
    benchmark::DoNotOptimize(armkin::detail::rrp_ik_kernel(simd, fast, p.x.data(), p.y.data(),
                                                           p.z.data(), t1.data(), t2.data(),
                                                           d.data(), status.data(), kBatch));
    benchmark::ClobberMemory();
  }
  per_point(state);
  state.SetLabel(std::string(to_string(simd)));
}
BENCHMARK(BM_RrpIkKernel)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

}  // namespace
