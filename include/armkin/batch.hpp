#pragma once
// Batch FK and IK of any model over many configurations or targets, threaded (parallel.hpp):
// row-major spans in, preallocated results out, in input order, the same bits for any thread count.
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "armkin/ik/numeric.hpp"
#include "armkin/ik/result.hpp"
#include "armkin/ik/rrp.hpp"
#include "armkin/model.hpp"
#include "armkin/parallel.hpp"

namespace armkin {

/// Pose of `frame` in frame `relative_to` (T_relative_frame, m) for each of the n configurations
/// in q (row-major n x model.dof(): rad, m) into T_out[i], n = T_out.size(). Throws Error for a
/// frame out of range, q.size() != n * dof, or a row with a non-finite value (naming the first).
/// One Data per worker; nothing is allocated per row.
void fk_batch(const Model& model, int frame, std::span<const double> q,
              std::span<Eigen::Isometry3d> T_out, const BatchOptions& options = {},
              int relative_to = 0);

/// Position of `frame` in frame `relative_to` (m) for each row of q into p_out (row-major n x 3:
/// x, y, z), n = p_out.size() / 3. Errors as fk_batch.
void fk_position_batch(const Model& model, int frame, std::span<const double> q,
                       std::span<double> p_out, const BatchOptions& options = {},
                       int relative_to = 0);

/// IK of many targets for the chain root -> tip_frame of one model, threaded. The solver is picked
/// per target as `armkin ik` picks it: when the chain is a spherical RRP arm (detect_rrp), the
/// closed form for targets with unit weights (a position; a pose keeps the solutions whose
/// orientation matches within the numerical tolerance, see rrp_pose_ik); NumericIk for every
/// other target and chain. Each worker thread gets its own NumericIk and Data, built on first use
/// and kept for later calls, so a result does not depend on the thread count.
/// Not thread-safe itself: one BatchIk per calling thread.
class BatchIk {
 public:
  /// Copies the model. Throws Error for a tip frame out of range or bad options; a chain with no
  /// moving joint is accepted, and solving a target then throws Error saying why.
  BatchIk(const Model& model, int tip_frame, NumericIkOptions options = {});
  ~BatchIk();
  BatchIk(BatchIk&&) noexcept;
  BatchIk& operator=(BatchIk&&) noexcept;

  /// Preferred solution of each target into row i of q (row-major n x dof: rad, m; solutions
  /// .front(), valid or not, and 0 where the solver returned none) and its status into status[i],
  /// n = targets.size(). `seed` (dof values, or null) is the seed of every target, as in
  /// NumericIk::solve and RrpIk::solve. Throws Error for sizes that disagree or a seed of the wrong
  /// size (before any work), or when a target needs the numerical solver and the chain has none.
  void solve(std::span<const IkTarget> targets, std::span<double> q, std::span<IkStatus> status,
             const BatchOptions& options = {}, const Eigen::VectorXd* seed = nullptr);
  /// Every result in full (all solutions, message, iterations) into results[i].
  void solve(std::span<const IkTarget> targets, std::span<IkResult> results,
             const BatchOptions& options = {}, const Eigen::VectorXd* seed = nullptr);

  /// One target on the caller's thread (worker 0's solvers): the same answer as a batch gives.
  IkResult solve_one(const IkTarget& target, const Eigen::VectorXd* seed = nullptr);

  const Model& model() const { return model_; }
  int tip_frame() const { return tip_frame_; }
  const NumericIkOptions& options() const { return options_; }
  /// The closed-form solver when the chain is an RRP arm, else null.
  const RrpIk* rrp() const { return rrp_ ? &*rrp_ : nullptr; }

 private:
  struct Worker;
  Worker& worker(int index);
  IkResult solve_with(Worker& w, const IkTarget& target, const Eigen::VectorXd* seed);
  void check(std::size_t n, std::size_t m, const Eigen::VectorXd* seed, const char* what) const;
  ParallelGrain grain() const;
  /// Runs per_target(worker, i) for every i < n, cut by grain() over the workers (one each).
  template <class PerTarget>
  void for_each_target(std::size_t n, const BatchOptions& options, PerTarget&& per_target);

  Model model_;
  int tip_frame_ = 0;
  NumericIkOptions options_;
  std::optional<RrpIk> rrp_;
  std::string no_numeric_reason_;  ///< why the chain has no numerical solver; "" when it has one
  std::vector<std::unique_ptr<Worker>> workers_;
};

}  // namespace armkin
