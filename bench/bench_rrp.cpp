// RRP arm: forward and inverse kinematics, one call and batches of 1e6 points (ns per point).
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "armkin/ik/rrp.hpp"
#include "armkin/ik/rrp_batch.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/robots/rrp.hpp"

namespace {

using armkin::RrpParameters;

struct Points {
  std::vector<double> t1, t2, d, x, y, z;
};

// Random in-limit configurations and their tool positions.
const Points& points(size_t n) {
  static Points p = [n] {
    Points out;
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const RrpParameters params;
    for (size_t i = 0; i < n; ++i) {
      out.t1.push_back(-3.1 + 6.2 * u(rng));
      out.t2.push_back(-1.5 + 3.0 * u(rng));
      out.d.push_back(0.3 * u(rng));
    }
    out.x.resize(n), out.y.resize(n), out.z.resize(n);
    armkin::rrp_fk_batch(params, {out.t1, out.t2, out.d}, {out.x, out.y, out.z});
    return out;
  }();
  return p;
}

constexpr size_t kBatch = 1'000'000;

void BM_RrpFkModel(benchmark::State& state) {
  const armkin::Model model = armkin::make_rrp_model();
  armkin::Data data(model);
  const Points& p = points(kBatch);
  size_t i = 0;
  for (auto _ : state) {
    armkin::forward_kinematics(model, data, Eigen::Vector3d(p.t1[i], p.t2[i], p.d[i]));
    benchmark::DoNotOptimize(data.T_root_frame.back());
    i = (i + 1) % kBatch;
  }
}
BENCHMARK(BM_RrpFkModel);

void BM_RrpIkSolve(benchmark::State& state) {
  const armkin::RrpIk ik{RrpParameters{}};
  const Points& p = points(kBatch);
  size_t i = 0;
  for (auto _ : state) {
    armkin::IkResult r = ik.solve(Eigen::Vector3d(p.x[i], p.y[i], p.z[i]));
    benchmark::DoNotOptimize(r);
    i = (i + 1) % kBatch;
  }
}
BENCHMARK(BM_RrpIkSolve);

void BM_RrpFkBatch(benchmark::State& state) {
  const Points& p = points(kBatch);
  std::vector<double> x(kBatch), y(kBatch), z(kBatch);
  for (auto _ : state) {
    armkin::rrp_fk_batch(RrpParameters{}, {p.t1, p.t2, p.d}, {x, y, z});
    benchmark::DoNotOptimize(x.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kBatch));
  state.counters["ns_per_point"] = benchmark::Counter(
      static_cast<double>(state.iterations() * kBatch),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_RrpFkBatch)->Unit(benchmark::kMillisecond);

void BM_RrpIkBatch(benchmark::State& state) {
  const armkin::RrpIk ik{RrpParameters{}};
  const Points& p = points(kBatch);
  std::vector<double> t1(kBatch), t2(kBatch), d(kBatch);
  std::vector<armkin::IkStatus> status(kBatch);
  for (auto _ : state) {
    armkin::rrp_ik_batch(ik, {p.x, p.y, p.z}, {t1, t2, d}, status);
    benchmark::DoNotOptimize(t1.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kBatch));
  state.counters["ns_per_point"] = benchmark::Counter(
      static_cast<double>(state.iterations() * kBatch),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_RrpIkBatch)->Unit(benchmark::kMillisecond);

}  // namespace
