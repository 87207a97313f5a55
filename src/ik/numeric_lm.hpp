#pragma once
// The Levenberg-Marquardt core of NumericIk: one attempt from one start, on the chain variables.
// Internal to armkin (src/ik/numeric*.cpp).
#include <Eigen/Geometry>
#include <memory>

#include "armkin/ik/serial_chain.hpp"

namespace armkin {

/// The target in the kernel's form.
struct LmTarget {
  Eigen::Matrix3d R_root_target = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_root_target = Eigen::Vector3d::Zero();                    ///< m
  Eigen::Matrix<double, 6, 1> weights = Eigen::Matrix<double, 6, 1>::Ones();  ///< effective
};

/// Tolerances of an attempt (m, rad).
struct LmTolerances {
  double position = 1e-5;
  double orientation = 1e-5;
  double convergence = 1e-10;
};

/// How one attempt ended.
struct LmReport {
  int iterations = 0;              ///< FK + Jacobian evaluations
  bool success = false;            ///< residuals within the success tolerances
  bool timed_out = false;          ///< stopped by the deadline
  double cost = 0.0;               ///< 0.5 |W r|^2 at the final point
  double position_error = 0.0;     ///< m, over the weighted position axes
  double orientation_error = 0.0;  ///< rad, over the weighted orientation axes
};

/// CPU time of the calling thread, s (POSIX CLOCK_THREAD_CPUTIME_ID; a monotonic wall clock
/// where that is missing). Time the thread spends preempted does not count.
double thread_cpu_seconds();

/// The CPU-time cap of one solve, cheap to poll. Reading the thread's CPU clock is a system call
/// (0.2 us measured, several per solve before); a thread's CPU time never runs ahead of the wall
/// time it has spent, so passed() reads it only once the monotonic clock (20 ns) says the budget
/// may be spent: the same answers as comparing CPU time alone, one system call per solve.
class CpuDeadline {
 public:
  /// Starts now; budget_s may be +infinity.
  explicit CpuDeadline(double budget_s);
  /// Whether the thread has used budget_s of CPU time since construction.
  bool passed() const;

 private:
  double budget_s_;
  double wall_start_s_;  // read before the CPU clock: wall time elapsed >= CPU time elapsed
  double cpu_start_s_;
};

/// One LM attempt. Implementations are sized at construction and do not allocate in run().
class NumericIkKernel {
 public:
  virtual ~NumericIkKernel() = default;
  /// Sets the target for the following runs.
  virtual void set_target(const LmTarget& target) = 0;
  /// Runs from x (chain variables; clamped into the bounds first) for at most max_iterations,
  /// stopping once the deadline has passed (checked every 32 iterations); x returns the final
  /// point.
  virtual LmReport run(Eigen::Ref<Eigen::VectorXd> x, int max_iterations,
                       const CpuDeadline& deadline) = 0;
};

/// A kernel for `chain`, specialised for 6 and 7 variables.
std::unique_ptr<NumericIkKernel> make_numeric_ik_kernel(const SerialChain& chain,
                                                        const LmTolerances& tolerances);

/// Rotation vector (axis * angle, angle in [0, pi]) of a rotation matrix; exact near 0 and pi.
Eigen::Vector3d rotation_log(const Eigen::Matrix3d& R);

}  // namespace armkin
