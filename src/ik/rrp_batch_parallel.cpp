// The threaded overloads of rrp_fk_batch and rrp_ik_batch: contiguous chunks of the columns, each
// given to the one-thread kernel of rrp_batch.cpp.
#include <fmt/format.h>

#include <initializer_list>

#include "armkin/error.hpp"
#include "armkin/ik/rrp_batch.hpp"

namespace armkin {

namespace {

/// Chunks start at multiples of 64 points, so that whatever SIMD width the kernels use, the same
/// points fall in a vector body or a tail for any thread count; a worker gets at least 8192 points
/// (~0.1 ms of work) so that starting its thread pays.
constexpr ParallelGrain kRrpGrain{8192, 64};

Columns3 slice(Columns3 c, std::size_t begin, std::size_t n) {
  return {c.a.subspan(begin, n), c.b.subspan(begin, n), c.c.subspan(begin, n)};
}
MutableColumns3 slice(MutableColumns3 c, std::size_t begin, std::size_t n) {
  return {c.a.subspan(begin, n), c.b.subspan(begin, n), c.c.subspan(begin, n)};
}

void check_equal(std::size_t n, std::initializer_list<std::size_t> sizes, const char* what) {
  for (std::size_t m : sizes) {
    if (m != n) {
      throw Error(fmt::format("{}: expected spans of equal length, got {} and {}", what, n, m));
    }
  }
}

}  // namespace

void rrp_fk_batch(const RrpParameters& parameters, Columns3 q, MutableColumns3 p_root_tool,
                  const BatchOptions& options) {
  const std::size_t n = q.size();
  check_equal(
      n, {q.b.size(), q.c.size(), p_root_tool.a.size(), p_root_tool.b.size(), p_root_tool.c.size()},
      "rrp_fk_batch");
  parallel_for(n, options, kRrpGrain, [&](std::size_t begin, std::size_t end, int) {
    rrp_fk_batch(parameters, slice(q, begin, end - begin), slice(p_root_tool, begin, end - begin));
  });
}

void rrp_ik_batch(const RrpIk& ik, Columns3 p_root_tool, MutableColumns3 q,
                  std::span<IkStatus> status, const BatchOptions& options) {
  const std::size_t n = p_root_tool.size();
  check_equal(n,
              {p_root_tool.b.size(), p_root_tool.c.size(), q.a.size(), q.b.size(), q.c.size(),
               status.size()},
              "rrp_ik_batch");
  parallel_for(n, options, kRrpGrain, [&](std::size_t begin, std::size_t end, int) {
    rrp_ik_batch(ik, slice(p_root_tool, begin, end - begin), slice(q, begin, end - begin),
                 status.subspan(begin, end - begin));
  });
}

}  // namespace armkin
