#pragma once
// Deterministic parallel-for over an index range: static contiguous chunks, one per worker, the
// first on the caller's thread. Each output element depends only on its input, so a batch built on
// it gives the same bits for any thread count.
#include <cstddef>
#include <type_traits>
#include <utility>

namespace armkin {

/// How a batch API spreads its work over threads.
struct BatchOptions {
  /// Worker threads, the caller's included: 0 = std::thread::hardware_concurrency(), 1 = the
  /// caller's thread only. Fewer are used when the batch is small (see min_per_thread).
  int threads = 0;
  /// Fewest items a worker gets; 0 = the batch API's own default (set per kernel by its cost).
  /// A batch below twice this runs inline on the caller's thread.
  std::size_t min_per_thread = 0;
};

/// How a kernel wants its range cut: chunks hold at least `min_per_worker` items (unless
/// BatchOptions::min_per_thread says otherwise) and start at multiples of `align` (e.g. a SIMD
/// block, so that chunk boundaries never move an element between a vector body and a tail).
struct ParallelGrain {
  std::size_t min_per_worker = 1;
  std::size_t align = 1;
};

/// The thread count options.threads asks for: hardware_concurrency() for 0 (at least 1).
/// Throws Error for a negative count.
int resolve_threads(const BatchOptions& options);

/// The contiguous chunks of [0, n) that parallel_for runs: `workers` chunks of `chunk` items
/// (the last one shorter), chunk k = [k * chunk, min(n, (k + 1) * chunk)).
struct ParallelPlan {
  std::size_t n = 0;
  std::size_t chunk = 0;
  int workers = 0;  ///< 0 for an empty range
  std::size_t begin(int k) const { return static_cast<std::size_t>(k) * chunk; }
  std::size_t end(int k) const {
    const std::size_t e = begin(k) + chunk;
    return e < n ? e : n;
  }
};

/// The plan for n items: as many workers as resolve_threads(options) allows while each gets at
/// least the minimum; chunk boundaries multiples of grain.align.
ParallelPlan plan_parallel(std::size_t n, const BatchOptions& options, ParallelGrain grain = {});

namespace detail {
/// A non-owning reference to a callable void(begin, end, worker).
struct ChunkFn {
  void* object;
  void (*call)(void* object, std::size_t begin, std::size_t end, int worker);
};
void run_parallel(const ParallelPlan& plan, ChunkFn body);
}  // namespace detail

/// Runs body(begin, end, worker) once per chunk of `plan`, worker = 0 .. plan.workers - 1; chunk
/// 0 on the caller's thread, the others on threads started for this call, all joined before it
/// returns. An exception thrown by a chunk is rethrown here (the lowest chunk's when several
/// throw), after every chunk has finished. Allocates nothing per element.
template <class Body>
void parallel_for(const ParallelPlan& plan, Body&& body) {
  using B = std::remove_reference_t<Body>;
  detail::ChunkFn fn{const_cast<void*>(static_cast<const void*>(&body)),
                     [](void* object, std::size_t begin, std::size_t end, int worker) {
                       (*static_cast<B*>(object))(begin, end, worker);
                     }};
  detail::run_parallel(plan, fn);
}

/// parallel_for over [0, n) cut by plan_parallel(n, options, grain).
template <class Body>
void parallel_for(std::size_t n, const BatchOptions& options, ParallelGrain grain, Body&& body) {
  parallel_for(plan_parallel(n, options, grain), std::forward<Body>(body));
}

}  // namespace armkin
