#pragma once
// From the polished branches of a closed form to its solutions: the +-2 pi copies of each joint
// within its limits, statuses, and one deterministic order (valid first, then nearest the
// reference, then lexicographic). Either every copy, or only the first of that order, found
// without listing the others. Internal to armkin.
#include <Eigen/Core>
#include <span>
#include <vector>

#include "armkin/ik/result.hpp"

namespace armkin::detail {

/// One distinct branch of a closed form, polished on the exact model (chain order, rad). No
/// default values: solve_impl keeps up to 32 on its stack, and zeroing them cost 5% of a solve.
struct PolishedBranch {
  double x[6];
  double position_error;     ///< m
  double orientation_error;  ///< rad
  bool singular;             ///< a free joint took the reference's value
};

/// The six chain joints: limits (rad; +-inf for a continuous joint) and model q indices.
struct ChainJoints {
  const double* lower = nullptr;
  const double* upper = nullptr;
  const int* q_index = nullptr;
};

/// Every copy of every branch into `out` (resized to their number; storage reused), in the
/// order above. `ref` (chain order, rad) is the seed or mid-limits; `base` (model q) gives the
/// joints off the chain. Thread-safe; allocates only to grow its per-thread scratch. The q
/// storage of solutions dropped from `out` is kept per thread (up to 4096 vectors) for the
/// solutions a later call adds, here or in write_nearest_solution.
void write_all_solutions(std::span<const PolishedBranch> branches, const ChainJoints& joints,
                         const double* ref, const Eigen::VectorXd& base,
                         std::vector<IkSolution>& out);

/// The first solution of write_all_solutions' order alone (out resized to 1), with the same
/// values, in time linear in the number of branches.
void write_nearest_solution(std::span<const PolishedBranch> branches, const ChainJoints& joints,
                            const double* ref, const Eigen::VectorXd& base,
                            std::vector<IkSolution>& out);

}  // namespace armkin::detail
