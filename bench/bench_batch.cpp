// The threaded batch APIs on 1 and 2 threads (BatchOptions::threads = the benchmark argument),
// wall-clock items per second: UR5 and KR210 IK of many pose targets (IkSolver, numerical and
// closed form: its batch lanes), UR5 FK of one frame (fk_batch), and the RRP closed-form IK kernel
// (threaded rrp_ik_batch). The ratio of the /2 and /1 lines is the 2-thread speed-up; run it when
// the machine is otherwise idle.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "armkin/batch.hpp"
#include "armkin/data.hpp"
#include "armkin/ik/rrp_batch.hpp"
#include "armkin/ik/solver.hpp"
#include "armkin/io/urdf.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/robots/rrp.hpp"

namespace {

const armkin::Model& ur5() {
  static const armkin::Model model = armkin::load_urdf_file(
      std::string(ARMKIN_DATA_DIR) + "/robots/ur5.urdf", {.base = "", .tip = "tool0"});
  return model;
}

const armkin::Model& kr210() {
  static const armkin::Model model = armkin::load_urdf_file(
      std::string(ARMKIN_DATA_DIR) + "/robots/kuka_kr210.urdf", {.base = "", .tip = "tool0"});
  return model;
}

/// n random in-limit configurations of the model, row-major (rad).
std::vector<double> configurations(const armkin::Model& model, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> q;
  q.reserve(n * 6);
  for (std::size_t i = 0; i < n; ++i) {
    for (int j = 0; j < 6; ++j) {
      const armkin::Joint& joint = model.joints()[static_cast<size_t>(model.dof_joint(j))];
      q.push_back(std::uniform_real_distribution<double>(std::max(joint.lower, -3.1),
                                                         std::min(joint.upper, 3.1))(rng));
    }
  }
  return q;
}

armkin::BatchOptions threads_of(const benchmark::State& state) {
  armkin::BatchOptions options;
  options.threads = static_cast<int>(state.range(0));
  return options;
}

/// IK of 4,000 random pose targets of the model through IkSolver's batch entry point, with the
/// solver `choice`: items per second over the whole batch (the closed form gives each target's
/// preferred solution, as the numerical solver does).
void batch_ik(benchmark::State& state, const armkin::Model& model, armkin::IkSolverChoice choice) {
  constexpr std::size_t n = 4000;
  const std::vector<double> configuration = configurations(model, n, 1);
  std::vector<armkin::IkTarget> targets;
  armkin::Data data(model);
  for (std::size_t i = 0; i < n; ++i) {
    armkin::forward_kinematics(model, data,
                               Eigen::Map<const Eigen::VectorXd>(&configuration[6 * i], 6));
    targets.push_back(
        armkin::IkTarget::pose(data.T_root_frame[static_cast<size_t>(model.tool_frame())]));
  }
  armkin::IkSolverOptions solver_options;
  solver_options.choice = choice;
  armkin::IkSolver ik(model, model.tool_frame(), solver_options);
  std::vector<double> q(n * 6);
  std::vector<armkin::IkStatus> status(n);
  const armkin::BatchOptions options = threads_of(state);
  for (auto _ : state) {
    ik.solve(targets, q, status, options);
    benchmark::DoNotOptimize(q.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * n));
}

void BM_BatchIkUr5Numeric(benchmark::State& state) {
  batch_ik(state, ur5(), armkin::IkSolverChoice::numeric);
}
void BM_BatchIkUr5Analytic(benchmark::State& state) {
  batch_ik(state, ur5(), armkin::IkSolverChoice::analytic);
}
void BM_BatchIkKr210Numeric(benchmark::State& state) {
  batch_ik(state, kr210(), armkin::IkSolverChoice::numeric);
}
void BM_BatchIkKr210Analytic(benchmark::State& state) {
  batch_ik(state, kr210(), armkin::IkSolverChoice::analytic);
}
BENCHMARK(BM_BatchIkUr5Numeric)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BatchIkUr5Analytic)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BatchIkKr210Numeric)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BatchIkKr210Analytic)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_BatchFkUr5Pose(benchmark::State& state) {
  constexpr std::size_t n = 200'000;
  const armkin::Model& model = ur5();
  static const std::vector<double> q = configurations(ur5(), n, 2);
  std::vector<Eigen::Isometry3d> T(n);
  const armkin::BatchOptions options = threads_of(state);
  for (auto _ : state) {
    armkin::fk_batch(model, model.tool_frame(), q, T, options);
    benchmark::DoNotOptimize(T.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * n));
}
BENCHMARK(BM_BatchFkUr5Pose)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_RrpIkBatch(benchmark::State& state) {
  constexpr std::size_t n = 2'000'000;
  const armkin::RrpParameters p;
  static std::vector<double> x(n), y(n), z(n);
  static const bool ready = [&] {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<double> t1(n), t2(n), d(n);
    for (std::size_t i = 0; i < n; ++i) {
      t1[i] = -3.1 + 6.2 * u(rng), t2[i] = -1.5 + 3.0 * u(rng), d[i] = 0.3 * u(rng);
    }
    armkin::rrp_fk_batch(p, {t1, t2, d}, {x, y, z});
    return true;
  }();
  benchmark::DoNotOptimize(ready);
  const armkin::RrpIk ik(p);
  std::vector<double> a(n), b(n), c(n);
  std::vector<armkin::IkStatus> status(n);
  const armkin::BatchOptions options = threads_of(state);
  for (auto _ : state) {
    armkin::rrp_ik_batch(ik, {x, y, z}, {a, b, c}, status, options);
    benchmark::DoNotOptimize(a.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * n));
}
BENCHMARK(BM_RrpIkBatch)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
