#pragma once
// Robot: a Model with its workspace and its IK solvers, the C++ object behind Python's
// armkin.Robot. Plain C++ (no Python types), so the batch methods can run without the GIL.
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "armkin/data.hpp"
#include "armkin/ik/numeric.hpp"
#include "armkin/ik/rrp.hpp"
#include "armkin/ik/solver.hpp"
#include "armkin/jacobian.hpp"
#include "armkin/model.hpp"
#include "armkin/parallel.hpp"
#include "batch.hpp"

namespace armkin::python {

class Robot {
 public:
  /// Wraps `model` with `tool_frame` (a frame index) as the frame IK solves for. Throws Error for
  /// a bad frame index or bad options.
  Robot(Model model, int tool_frame, const NumericIkOptions& options = {});

  const Model& model() const { return model_; }
  int tool_frame() const { return tool_frame_; }
  const NumericIkOptions& ik_options() const { return options_; }
  /// The closed-form solver, when detect_rrp found an RRP arm from the root to the tool; or null.
  const RrpIk* rrp() const { return solver_->rrp(); }
  /// "rrp", "analytic", "numeric" or "none": the solver IkSolver picked (to_string(IkMethod)).
  std::string_view solver() const { return to_string(solver_->method()); }
  /// The solver in a few words (IkSolver::description).
  std::string solver_description() const { return solver_->description(); }

  /// Pose of `frame` in frame `relative_to` (T_relative_frame, m) at q (rad, m). Throws Error on
  /// a q of the wrong size or with a non-finite entry.
  Eigen::Isometry3d fk(const Eigen::Ref<const Eigen::VectorXd>& q, int frame, int relative_to);

  /// Geometric Jacobian of `frame` at q: 6 x dof, rows [v; w] (m/s, rad/s per unit of q).
  Jacobian jacobian(const Eigen::Ref<const Eigen::VectorXd>& q, int frame,
                    JacobianFrame expressed_in);

  /// IK of the tool frame through IkSolver (which picks the solver). `seed` has dof() entries
  /// (rad, m). With `all`, every solution (IkSolver::solve_all); else the preferred one only.
  /// `locks`: joints held at their values (IkSolverOptions::locks; solutions keep them).
  /// Throws Error when the robot has no solver for the target, or for a bad lock.
  IkResult ik(const IkTarget& target, const std::optional<Eigen::VectorXd>& seed, bool all,
              const std::vector<JointLock>& locks = {});

  /// Positions (out: N x 3, m) or poses (out: N x 16, row-major T_root_frame) of `frame` for
  /// each row of q (N x dof); the tool positions of a canonical RRP arm by rrp_fk_batch's closed
  /// form. A row of q with a non-finite value gives a NaN row (the batch goes on). Runs on
  /// options.threads threads (contiguous chunks of rows, the same bits for any count), each with
  /// its own workspace: safe to call without the GIL.
  void fk_rows(const ConstRows& q, int frame, const Rows& out,
               const BatchOptions& options = {}) const;

  /// Preferred IK solution of each target row (N x 3 positions, or N x 16 row-major poses, root
  /// frame, m) into q (N x dof) and its IkStatus code into status[i]; NaN where the status is not
  /// solved or singular. A row that is not finite or not a rigid transform gets invalid_input.
  /// `seeds`, when given, holds one row (for every target) or N rows of dof() values. Runs on
  /// options.threads threads by IkSolver's batch (the same answers for any count). Safe without the
  /// GIL: calls on one robot take turns.
  void ik_rows(const ConstRows& targets, const ConstRows* seeds, const Rows& q, std::int8_t* status,
               const BatchOptions& options = {}, const std::vector<JointLock>& locks = {}) const;

 private:
  /// Throws Error when no moving joint serves the tool frame.
  void require_solver() const;
  /// The solver holding `locks` (solver_ when none; the last locked one is kept for the next
  /// call). Call with solver_mutex_ held.
  IkSolver& solver_for(const std::vector<JointLock>& locks) const;

  Model model_;
  Data data_;
  int tool_frame_ = 0;
  NumericIkOptions options_;
  std::unique_ptr<IkSolver> solver_;
  mutable std::unique_ptr<IkSolver> locked_solver_;  ///< the last locks' solver, or null
  std::unique_ptr<std::mutex> solver_mutex_;  ///< one IK call at a time on solver_, locked_solver_
};

}  // namespace armkin::python
