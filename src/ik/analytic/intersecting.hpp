#pragma once
// The arm of the "spherical wrist, intersecting shoulder" family (solve_intersecting.cpp): the
// first three joints that put the wrist centre at a point. The wrist (joints 4, 5, 6) is the
// spherical family's (families.cpp).
#include <Eigen/Core>
#include <limits>

#include "armkin/ik/analytic.hpp"
#include "subproblems.hpp"

namespace armkin::detail {

/// Up to four (q1, q2, q3), as their cosines and sines.
struct ArmBranches {
  double c[4][3] = {}, s[4][3] = {};
  int count = 0;
  double gap = std::numeric_limits<double>::infinity();  ///< smallest miss when none is exact, m
  bool shoulder_free = false;  ///< some branch's joint 1 or 2 took the seed's value (W on its axis)
  bool free[4] = {};           ///< per branch: its joint 1 or 2 took the seed's value
};

/// Every (q1, q2, q3) with e1 e2 e3 (centre) = W_root (m, root frame), s.family
/// intersecting_shoulder: q3 from |W - shoulder| (subproblem 3), then q1, q2 (subproblem 2).
/// `ref` gives the free joints their values.
void solve_intersecting_arm(const AnalyticStructure& s, const Eigen::Vector3d& W_root,
                            const Reference& ref, ArmBranches& out);

}  // namespace armkin::detail
