#pragma once
// The closed forms of the 6R families (subproblem decomposition): the candidate branches of one
// target, as each joint's cosine and sine, before the residual check. Internal to armkin.
#include <Eigen/Geometry>
#include <algorithm>
#include <limits>

#include "armkin/ik/analytic.hpp"
#include "branch_residuals.hpp"
#include "subproblems.hpp"

namespace armkin::detail {

/// Below this |h6 x R5^T h2| the UR family's wrist is singular: a joint angle that subproblem 4
/// gave comes near 0 from a square root (cos q = 1 - e), so rounding of 1e-16 in the target puts
/// it ~1e-8 away from the singularity.
inline constexpr double kSingularFromRoot = 1e-7;

/// Most branches of one target (2 x 2 x 2, plus the singular ones).
inline constexpr int kMaxBranches = kMaxResidualBranches;

/// The branches of one target (each joint's cosine and sine, what the closed forms compute, then
/// its angle, rad in [-pi, pi], taken for all branches at once), with the smallest gaps of the
/// subproblems that had no exact answer.
struct Branches {
  double c[kMaxBranches][6], s[kMaxBranches][6], x[kMaxBranches][6];
  bool singular[kMaxBranches];
  int count = 0;
  double position_gap = std::numeric_limits<double>::infinity();
  double orientation_gap = std::numeric_limits<double>::infinity();
  bool shoulder_free = false;  ///< the target on axis 1: joint 1 took the seed's value
  bool track = false;          ///< follow only the roots nearest the reference (solve_tracking)
  void add(const double* cosines, const double* sines, bool is_singular) {
    if (count == kMaxBranches) return;
    std::copy(cosines, cosines + 6, c[count]);
    std::copy(sines, sines + 6, s[count]);
    singular[count] = is_singular || shoulder_free;
    ++count;
  }
};

/// The branches of the pose G = T_root_tip M^-1 on the chain f (its family's closed form), the
/// free joints taking the reference's values; with out.track, only the roots nearest it.
void solve_family(const AnalyticStructure& f, const Eigen::Isometry3d& G, const Reference& ref,
                  Branches& out);

/// x := atan2(s, c) of every branch (one vector pass).
void take_angles(Branches& br);

}  // namespace armkin::detail
