#include "armkin/parallel.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

#include "armkin/error.hpp"

namespace armkin {

int resolve_threads(const BatchOptions& options) {
  if (options.threads < 0) {
    throw Error(fmt::format("batch options: expected threads >= 0 (0: every core), got {}",
                            options.threads));
  }
  if (options.threads > 0) return options.threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

ParallelPlan plan_parallel(std::size_t n, const BatchOptions& options, ParallelGrain grain) {
  ParallelPlan plan;
  plan.n = n;
  if (n == 0) return plan;
  const std::size_t align = std::max<std::size_t>(1, grain.align);
  const std::size_t min_items = std::max<std::size_t>(
      1, options.min_per_thread > 0 ? options.min_per_thread : grain.min_per_worker);
  const std::size_t threads = static_cast<std::size_t>(resolve_threads(options));
  const std::size_t workers = std::clamp<std::size_t>(n / min_items, 1, threads);
  // Equal chunks rounded up to the alignment; the last worker takes what is left.
  std::size_t chunk = (n + workers - 1) / workers;
  chunk = (chunk + align - 1) / align * align;
  plan.chunk = chunk;
  plan.workers = static_cast<int>((n + chunk - 1) / chunk);
  return plan;
}

namespace detail {

void run_parallel(const ParallelPlan& plan, ChunkFn body) {
  if (plan.workers <= 0) return;
  if (plan.workers == 1) {
    body.call(body.object, plan.begin(0), plan.end(0), 0);
    return;
  }
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(plan.workers));
  auto run = [&](int k) {
    try {
      body.call(body.object, plan.begin(k), plan.end(k), k);
    } catch (...) {
      errors[static_cast<std::size_t>(k)] = std::current_exception();
    }
  };
  std::vector<std::thread> threads;
  threads.reserve(static_cast<std::size_t>(plan.workers - 1));
  try {
    for (int k = 1; k < plan.workers; ++k) threads.emplace_back(run, k);
  } catch (...) {
    // No thread could be started (resources): the chunks without one run here, in order.
    for (int k = static_cast<int>(threads.size()) + 1; k < plan.workers; ++k) run(k);
  }
  run(0);
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace detail

}  // namespace armkin
