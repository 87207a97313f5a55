#pragma once
// Batch kinematics of the RRP arm over structure-of-arrays inputs: no allocation per point.
#include <cstddef>
#include <span>

#include "armkin/ik/rrp.hpp"

namespace armkin {

/// Structure-of-arrays view of n points or configurations: three columns of equal length.
struct Columns3 {
  std::span<const double> a, b, c;
  std::size_t size() const { return a.size(); }
};
struct MutableColumns3 {
  std::span<double> a, b, c;
  std::size_t size() const { return a.size(); }
};

/// Tool positions (x, y, z in m, root frame) of n configurations (theta1 rad, theta2 rad, d m):
/// rrp_tool_position's, within 1e-12 of |L1| + |L2 + d| (vectorised sin/cos for |angle| <= 1e5,
/// libm beyond; docs/ik.md). Throws Error when the columns differ in length.
void rrp_fk_batch(const RrpParameters& parameters, Columns3 q, MutableColumns3 p_root_tool);

/// Preferred IK solution of each of n targets (x, y, z in m) into q (theta1, theta2, d) and its
/// status: RrpIk::solve(target)'s status and branch always, its solutions.front() within 1e-12
/// (angles relative to themselves, d to max(|d|, |L2 + d|); bit for bit where the vectorised fast
/// path leaves the point to solve()), and 0 where there is no solution (status unreachable or
/// invalid_input). Throws Error when the spans differ in length.
void rrp_ik_batch(const RrpIk& ik, Columns3 p_root_tool, MutableColumns3 q,
                  std::span<IkStatus> status);

}  // namespace armkin

// Threaded overloads (src/ik/rrp_batch_parallel.cpp).
#include "armkin/parallel.hpp"

namespace armkin {

/// rrp_fk_batch on options.threads threads: the columns cut into contiguous chunks (starting at
/// multiples of 64 points), each run by the one-thread kernel above; in input order, the same bits
/// for any thread count. Batches below 2 x 8192 points (by default) run on the caller's thread.
void rrp_fk_batch(const RrpParameters& parameters, Columns3 q, MutableColumns3 p_root_tool,
                  const BatchOptions& options);

/// rrp_ik_batch on options.threads threads, cut as the threaded rrp_fk_batch.
void rrp_ik_batch(const RrpIk& ik, Columns3 p_root_tool, MutableColumns3 q,
                  std::span<IkStatus> status, const BatchOptions& options);

}  // namespace armkin
