#pragma once
// The jerk-limited benchmark problems shared by bench_motion and compare_ruckig: 256 pairs of
// random 7-DoF rest states (uniform in [-2.5, 2.5] rad, seed 7) under Panda-like limits.
#include <Eigen/Core>
#include <random>
#include <vector>

#include "armkin/motion/limits.hpp"

namespace armkin_bench {

inline constexpr int kJerkDof = 7;

struct JerkProblems {
  std::vector<std::vector<Eigen::VectorXd>> waypoints;  ///< {start, goal}, rad
  armkin::JointMotionLimits limits;
};

inline const JerkProblems& jerk_problems() {
  static const JerkProblems p = [] {
    JerkProblems out;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-2.5, 2.5);
    for (int k = 0; k < 256; ++k) {
      Eigen::VectorXd a(kJerkDof), b(kJerkDof);
      for (int i = 0; i < kJerkDof; ++i) {
        a[i] = u(rng);
        b[i] = u(rng);
      }
      out.waypoints.push_back({a, b});
    }
    out.limits.velocity.resize(kJerkDof);
    out.limits.velocity << 2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61;  // Panda, rad/s
    out.limits.acceleration = 7.5 * Eigen::VectorXd::Ones(kJerkDof);
    out.limits.jerk = 3750.0 * Eigen::VectorXd::Ones(kJerkDof);
    return out;
  }();
  return p;
}

}  // namespace armkin_bench
