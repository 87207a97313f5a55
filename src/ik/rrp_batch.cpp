#include "armkin/ik/rrp_batch.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "../detail/sincos.hpp"
#include "armkin/error.hpp"
#include "rrp_batch_kernels.hpp"

namespace armkin {

namespace {

void check_sizes(std::size_t n, std::size_t m, std::size_t k, const char* what) {
  if (m != n || k != n) {
    throw Error(
        fmt::format("{}: expected columns of equal length, got {}, {} and {}", what, n, m, k));
  }
}

}  // namespace

void rrp_fk_batch(const RrpParameters& p, Columns3 q, MutableColumns3 out) {
  const std::size_t n = q.size();
  check_sizes(n, q.b.size(), q.c.size(), "rrp_fk_batch input");
  check_sizes(n, out.size(), out.b.size(), "rrp_fk_batch output");
  check_sizes(n, out.c.size(), n, "rrp_fk_batch output");
  if (!detail::rrp_fk_kernel(detail::rrp_simd_selected(), p, q.a.data(), q.b.data(), q.c.data(),
                             out.a.data(), out.b.data(), out.c.data(), n)) {
    return;
  }
  // Angles beyond the kernel's range (or not finite): libm, as rrp_tool_position.
  for (std::size_t i = 0; i < n; ++i) {
    if (std::abs(q.a[i]) <= detail::kSincosRangeLimit &&
        std::abs(q.b[i]) <= detail::kSincosRangeLimit) {
      continue;
    }
    const double reach = p.L2 + q.c[i];
    const double horizontal = reach * std::cos(q.b[i]);
    out.a[i] = -horizontal * std::sin(q.a[i]);
    out.b[i] = horizontal * std::cos(q.a[i]);
    out.c[i] = p.L1 + reach * std::sin(q.b[i]);
  }
}

void rrp_ik_batch(const RrpIk& ik, Columns3 target, MutableColumns3 q, std::span<IkStatus> status) {
  const std::size_t n = target.size();
  check_sizes(n, target.b.size(), target.c.size(), "rrp_ik_batch input");
  check_sizes(n, q.size(), q.b.size(), "rrp_ik_batch output");
  check_sizes(n, q.c.size(), status.size(), "rrp_ik_batch output");
  // Blocks of kBlock points: the kernel, then, while the block is still in cache, the scalar
  // solver for what it left (the axis, boundaries, limits, non-finite input). Non-canonical arms
  // go to the solver entirely.
  constexpr std::size_t kBlock = 4096;
  const detail::RrpSimd simd = detail::rrp_simd_selected();
  const detail::RrpIkFast fast = detail::rrp_ik_fast(ik.parameters());
  for (std::size_t begin = 0; begin < n; begin += kBlock) {
    const std::size_t end = std::min(n, begin + kBlock);
    if (ik.canonical() &&
        detail::rrp_ik_kernel(simd, fast, target.a.data() + begin, target.b.data() + begin,
                              target.c.data() + begin, q.a.data() + begin, q.b.data() + begin,
                              q.c.data() + begin, status.data() + begin, end - begin) == 0) {
      continue;
    }
    for (std::size_t i = begin; i < end; ++i) {
      if (ik.canonical() && status[i] != detail::kRrpIkPending) continue;
      const IkResult result = ik.solve(Eigen::Vector3d(target.a[i], target.b[i], target.c[i]));
      status[i] = result.status;
      if (result.solutions.empty()) {
        q.a[i] = q.b[i] = q.c[i] = 0.0;
      } else {
        const Eigen::VectorXd& s = result.solutions.front().q;
        q.a[i] = s[0];
        q.b[i] = s[1];
        q.c[i] = s[2];
      }
    }
  }
}

}  // namespace armkin
