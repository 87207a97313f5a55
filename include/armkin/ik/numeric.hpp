#pragma once
// Numerical inverse kinematics of any serial chain: Levenberg-Marquardt with joint limits inside
// the step (bounded, active-set), seeded random restarts, iteration and restart budgets.
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "armkin/data.hpp"
#include "armkin/ik/result.hpp"
#include "armkin/ik/serial_chain.hpp"
#include "armkin/model.hpp"

namespace armkin {

/// What a numerical IK solve aims at: a pose of the tip frame in the model's root frame.
struct IkTarget {
  /// Target pose of the tip in the root frame (m); its rotation must be orthonormal.
  Eigen::Isometry3d T_root_tip = Eigen::Isometry3d::Identity();
  /// Reach the position only: the orientation weights count as 0.
  bool position_only = false;
  /// Weights of the residual [x, y, z, rx, ry, rz] along the axes of the target frame
  /// (T_root_tip's rotation): position in 1/m, orientation in 1/rad; 0 frees an axis. Finite, >= 0.
  Eigen::Matrix<double, 6, 1> weights = Eigen::Matrix<double, 6, 1>::Ones();

  /// A full pose target.
  static IkTarget pose(const Eigen::Isometry3d& T_root_tip);
  /// A position-only target at p_root_tip (m); the weights then act along the root axes.
  static IkTarget position(const Eigen::Vector3d& p_root_tip);
};

/// Budgets, tolerances and randomness of NumericIk. Iteration and restart budgets are the primary
/// stop; max_time_s is a safety cap for abnormal cases (a very slow or loaded machine).
struct NumericIkOptions {
  int max_iterations = 2000;         ///< total over all attempts; one iteration = one FK + Jacobian
  int max_restarts = 1000;           ///< random restarts after the first attempt
  int max_attempt_iterations = 100;  ///< iterations of one attempt before a restart
  /// Cap per solve on the calling thread's CPU time, s (checked every 32 iterations and between
  /// attempts; time spent preempted does not count); +inf for none.
  double max_time_s = 5e-3;
  double position_tolerance = 1e-5;     ///< m: success threshold on the position residual
  double orientation_tolerance = 1e-5;  ///< rad: success threshold on the orientation residual
  /// Once within the success thresholds, iterate on until both residuals are below this (m, rad)
  /// or a step no longer improves them.
  double convergence_tolerance = 1e-10;
  std::uint64_t rng_seed = 0x61726d6b696eULL;  ///< seed of the restart generator (Xoshiro256)
  /// Spend the whole budget collecting distinct solutions instead of stopping at the first.
  bool all_solutions = false;
  int max_solutions = 100;  ///< with all_solutions: stop after this many
  /// Two solutions are distinct when some chain variable differs by more than this (rad or m;
  /// wrapped joints compared modulo 2 pi).
  double distinct_distance = 1e-3;
};

class NumericIkKernel;  // the templated Levenberg-Marquardt core (src/ik/numeric_lm.hpp)

/// Numerical IK solver for the chain root -> tip_frame of a model. It copies the Model (and owns
/// its Data and all scratch, allocated at construction): nothing outside can change under it.
/// Not thread-safe: use one solver per thread. Solves do not allocate in their iterations; a
/// solve into a reused IkResult (the second overload) allocates nothing at all when it succeeds.
class NumericIk {
 public:
  /// Throws Error for a bad tip frame, a chain without moving joints or bad options.
  NumericIk(const Model& model, int tip_frame, NumericIkOptions options = {});
  ~NumericIk();
  NumericIk(NumericIk&&) noexcept;
  NumericIk& operator=(NumericIk&&) noexcept;
  NumericIk(const NumericIk&) = delete;
  NumericIk& operator=(const NumericIk&) = delete;

  /// Solves for `target`. q_seed (model.dof() values, rad/m) is the first start and gives the
  /// joints off the chain; without one the start is mid-limits (0 for unbounded joints). The same
  /// target, seed and options give the same result bit for bit (unless max_time_s cuts it short).
  /// Throws Error only for a seed of the wrong size; a non-finite target or seed is invalid_input.
  IkResult solve(const IkTarget& target, const Eigen::VectorXd* q_seed = nullptr);
  /// The same solve into `result`, reusing its storage (the solutions vector, each solution's q,
  /// the message's capacity); every field of `result` is overwritten. Once `result` has been
  /// solved into by this solver before (a warm-up), a solve that ends solved makes no heap
  /// allocation, provided it returns no more solutions than `result` held (always so without
  /// all_solutions, which returns one). Failures (not_converged, unreachable, invalid_input) may
  /// allocate for their messages. With all_solutions and max_solutions, max_restarts both above
  /// 4096, the pool of found solutions grows (allocates) beyond 4096.
  void solve(const IkTarget& target, IkResult& result, const Eigen::VectorXd* q_seed = nullptr);

  const Model& model() const { return model_; }
  const SerialChain& chain() const { return chain_; }
  const NumericIkOptions& options() const { return options_; }
  /// The default start: mid-limits per q entry, 0 for unbounded, the finite bound for one-sided.
  Eigen::VectorXd default_seed() const { return default_seed_; }

 private:
  /// Largest difference of two chain-variable vectors (wrapped joints modulo 2 pi).
  double variable_distance(const Eigen::Ref<const Eigen::VectorXd>& a,
                           const Eigen::Ref<const Eigen::VectorXd>& b) const;
  /// Into s: the model configuration of chain variables x over q_base_, with residuals from
  /// armkin's FK (s.q's storage is reused).
  void make_solution(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Isometry3d& T_target,
                     const Eigen::Matrix<double, 6, 1>& weights, IkSolution& s);

  Model model_;
  SerialChain chain_;
  NumericIkOptions options_;
  Data data_;
  std::unique_ptr<NumericIkKernel> kernel_;
  Eigen::VectorXd x_;                      ///< chain variables of the running attempt
  Eigen::VectorXd sample_lo_, sample_hi_;  ///< restart ranges per chain variable
  // Scratch of solve(), sized at construction so that a solve allocates nothing.
  Eigen::VectorXd default_seed_;  ///< model q: the start without a seed
  Eigen::VectorXd q_base_;        ///< model q: the seed (or default) of the running solve
  Eigen::VectorXd x_seed_;        ///< chain variables of q_base_
  Eigen::VectorXd best_x_;        ///< chain variables of the best failed attempt
  Eigen::MatrixXd found_;         ///< chain variables of the distinct solutions, one per column
  std::vector<double> found_distance_;  ///< distance of each found solution to x_seed_
  std::vector<int> order_;              ///< found solutions, closest to the seed first
};

}  // namespace armkin
