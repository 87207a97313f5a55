#pragma once
// IkSolver: the one front door of inverse kinematics. It picks the solver of a model's chain
// (a closed form when the structure has one, else the numerical solver), answers single targets,
// all-solutions requests and threaded batches, the same way for the CLI, the viewer and Python.
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "armkin/ik/joint_lock.hpp"
#include "armkin/ik/numeric.hpp"
#include "armkin/ik/result.hpp"
#include "armkin/ik/rrp.hpp"
#include "armkin/model.hpp"
#include "armkin/parallel.hpp"

namespace armkin {

class AnalyticIk;

/// Which solver a caller asks for.
enum class IkSolverChoice {
  automatic,  ///< the closed form when the chain has one, else numerical
  analytic,   ///< the closed form; IkSolver's constructor throws when the chain has none
  numeric,    ///< always the numerical solver
};

/// "auto", "analytic" or "numeric".
std::string_view to_string(IkSolverChoice choice);
/// Parses "auto", "analytic" or "numeric"; throws Error naming `where` for anything else.
IkSolverChoice parse_ik_solver_choice(std::string_view text, std::string_view where);

/// The solver IkSolver uses for the chain.
enum class IkMethod {
  rrp,       ///< the closed form of a spherical RRP arm (detect_rrp)
  analytic,  ///< the closed form of a 6R family (AnalyticIk)
  numeric,   ///< NumericIk
  none,      ///< no moving joint between the root and the tip
};

/// "rrp", "analytic", "numeric" or "none".
std::string_view to_string(IkMethod method);

struct IkSolverOptions {
  IkSolverChoice choice = IkSolverChoice::automatic;
  NumericIkOptions numeric;  ///< budgets of the numerical solver (its all_solutions is ignored)
  /// Joints held at fixed values (lock_joint() resolves names): IK solves the chain of the model
  /// with them locked (lock_joints(); detection of a closed form included), and every solution
  /// is full model q with the locked values in place. Empty: every joint moves.
  std::vector<JointLock> locks;
};

/// IK of the chain root -> tip_frame of one model. Targets are IkTarget (a pose, or a position;
/// unit weights for a closed form: weighted targets always go to the numerical solver). Seeds are
/// model q (dof values: rad, m): free joints take their values and solutions are ordered by
/// distance to them. Workers (one Data and solvers each) are owned and reused, built on first use:
/// a result depends on its target and seed only, never on the thread count.
/// Not thread-safe itself: one IkSolver per calling thread (or a lock around it).
class IkSolver {
 public:
  /// Copies the model. Throws Error for a tip frame out of range, bad numerical options, a bad
  /// lock (see lock_joints) or choice == analytic on a chain without a closed form (saying why). A
  /// chain with no moving joint is accepted (method() none); solving a target then throws Error
  /// saying why.
  IkSolver(const Model& model, int tip_frame, IkSolverOptions options = {});
  ~IkSolver();
  IkSolver(IkSolver&&) noexcept;
  IkSolver& operator=(IkSolver&&) noexcept;

  /// The solver's answer for one target: every branch of a closed form, the first solution the
  /// numerical solver finds. Throws Error for a seed of the wrong size or method() none.
  IkResult solve(const IkTarget& target, const std::optional<Eigen::VectorXd>& seed = {});
  /// solve()'s preferred solution as solutions.front(), into storage the solver reuses (valid
  /// until its next call): a 6R closed form computes that one alone, with the same values,
  /// without listing the other branches and copies (AnalyticIk::solve_nearest); the other
  /// solvers answer as solve(). For paths and batches that follow one branch: once warm, a
  /// closed-form call allocates nothing. Throws as solve().
  const IkResult& solve_preferred(const IkTarget& target, const Eigen::VectorXd* seed = nullptr);
  /// For paths: the solution on the seed's branch as solutions.front(), in reused storage like
  /// solve_preferred. A 6R closed form follows the seed root by root (AnalyticIk::solve_tracking:
  /// one branch, not all of them); the other solvers answer as solve_preferred.
  const IkResult& solve_tracking(const IkTarget& target, const Eigen::VectorXd& seed);
  /// Every solution: the closed form's, or the distinct ones the numerical solver collects within
  /// its budget (NumericIkOptions::all_solutions). Throws as solve().
  IkResult solve_all(const IkTarget& target, const std::optional<Eigen::VectorXd>& seed = {});

  /// Many targets on options.threads threads into results[i] (in full; solve_all's answer when
  /// `all`). `seeds` holds nothing (no seed), dof values (one seed for every target) or
  /// n x dof values (row-major, one per target). Throws Error for sizes that disagree, before any
  /// work.
  void solve(std::span<const IkTarget> targets, std::span<IkResult> results,
             const BatchOptions& options = {}, std::span<const double> seeds = {},
             bool all = false);
  /// Preferred solution of each target into row i of q (row-major n x dof; solutions.front(),
  /// valid or not, and 0 where there is none) and its status into status[i]. Seeds as above.
  void solve(std::span<const IkTarget> targets, std::span<double> q, std::span<IkStatus> status,
             const BatchOptions& options = {}, std::span<const double> seeds = {});
  /// Position targets p (row-major n x 3, m, root frame): as the overload above with
  /// IkTarget::position, through the vectorised rrp_ik_batch kernel when the chain is an RRP arm
  /// and no seed is given (its answers agree with RrpIk::solve within 1e-12, see rrp_batch.hpp).
  void solve_positions(std::span<const double> p_root_tip, std::span<double> q,
                       std::span<IkStatus> status, const BatchOptions& options = {},
                       std::span<const double> seeds = {});

  /// The model as given: seeds and solutions are its q (locked joints included).
  const Model& model() const { return model_; }
  /// The model IK solves: model() with options().locks applied (lock_joints), else model().
  /// rrp() and analytic() work on its q.
  const Model& chain_model() const { return locked_ ? locked_->model : model_; }
  int tip_frame() const { return tip_frame_; }
  const IkSolverOptions& options() const { return options_; }
  IkMethod method() const { return method_; }
  /// A few words naming the solver: "closed form (spherical RRP arm)", "analytic (spherical
  /// wrist ...)", "numerical (Levenberg-Marquardt ...)" or "none".
  std::string description() const;
  /// Why the chain has no 6R closed form (which axes failed which test, by how much), or, when
  /// the numerical solver was asked for (IkSolverChoice::numeric), the closed form it has; ""
  /// when a closed form serves it.
  const std::string& analytic_reason() const { return analytic_reason_; }
  /// The closed-form solver when the chain is an RRP arm (and the choice allows it), else null.
  const RrpIk* rrp() const { return rrp_ ? &*rrp_ : nullptr; }
  /// The 6R closed form when the chain has one (and the choice allows it), else null.
  const AnalyticIk* analytic() const { return analytic_.get(); }

 private:
  struct Worker;
  Worker& worker(int index);
  IkResult solve_with(Worker& w, const IkTarget& target, const Eigen::VectorXd* seed, bool all);
  IkResult solve_chain(Worker& w, const IkTarget& target, const Eigen::VectorXd* seed, bool all);
  const Eigen::VectorXd* chain_seed(Worker& w, const Eigen::VectorXd* seed) const;
  void to_full(const IkResult& chain, IkResult& full) const;
  const IkResult& solve_into(Worker& w, const IkTarget& target, const Eigen::VectorXd* seed,
                             bool track = false);
  void check_seeds(std::size_t n, std::span<const double> seeds, const char* what) const;
  const double* seed_row(std::span<const double> seeds, std::size_t i) const;
  const Eigen::VectorXd* seed_of(Worker& w, std::span<const double> seeds, std::size_t i) const;
  ParallelGrain grain() const;
  template <class PerChunk>
  void for_each_chunk(std::size_t n, const BatchOptions& options, PerChunk&& per_chunk);
  template <class PerTarget>
  void for_each_target(std::size_t n, const BatchOptions& options, PerTarget&& per_target);

  Model model_;
  int tip_frame_ = 0;
  IkSolverOptions options_;
  std::optional<LockedModel> locked_;  ///< the reduced model when options_.locks is not empty
  IkMethod method_ = IkMethod::none;
  std::optional<RrpIk> rrp_;
  std::shared_ptr<const AnalyticIk> analytic_;
  std::string analytic_reason_;
  std::string no_numeric_reason_;  ///< why the chain has no numerical solver; "" when it has one
  std::vector<std::unique_ptr<Worker>> workers_;
};

}  // namespace armkin
