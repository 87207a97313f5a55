#include "armkin/ik/solver.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

#include "armkin/data.hpp"
#include "armkin/error.hpp"
#include "armkin/ik/analytic.hpp"
#include "armkin/ik/joint_lock.hpp"
#include "armkin/ik/rrp_batch.hpp"
#include "armkin/ik/serial_chain.hpp"

namespace armkin {

std::string_view to_string(IkSolverChoice choice) {
  switch (choice) {
    case IkSolverChoice::automatic:
      return "auto";
    case IkSolverChoice::analytic:
      return "analytic";
    case IkSolverChoice::numeric:
      return "numeric";
  }
  return "auto";
}

IkSolverChoice parse_ik_solver_choice(std::string_view text, std::string_view where) {
  if (text == "auto") return IkSolverChoice::automatic;
  if (text == "analytic") return IkSolverChoice::analytic;
  if (text == "numeric") return IkSolverChoice::numeric;
  throw Error(fmt::format("{}: expected auto, analytic or numeric, got '{}'", where, text));
}

std::string_view to_string(IkMethod method) {
  switch (method) {
    case IkMethod::rrp:
      return "rrp";
    case IkMethod::analytic:
      return "analytic";
    case IkMethod::numeric:
      return "numeric";
    case IkMethod::none:
      return "none";
  }
  return "none";
}

namespace {

/// A full pose with unit weights: what a 6R closed form answers.
bool closed_form_pose(const IkTarget& target) {
  return !target.position_only && (target.weights.array() == 1.0).all();
}

}  // namespace

/// One thread's solvers and scratch.
struct IkSolver::Worker {
  explicit Worker(const Model& model) : data(model) {}
  Data data;                               ///< FK of the RRP pose check
  std::unique_ptr<NumericIk> numeric;      ///< first-solution solver, built on first use
  std::unique_ptr<NumericIk> numeric_all;  ///< all_solutions solver, built on first use
  Eigen::VectorXd seed;                    ///< the running target's seed (batches)
  IkResult result;                         ///< the running target's answer (q/status batches)
  Eigen::VectorXd chain_seed;              ///< the seed in the locked chain's q
  IkResult chain_result;                   ///< the answer in the locked chain's q
};

IkSolver::IkSolver(const Model& model, int tip_frame, IkSolverOptions options)
    : model_(model), tip_frame_(tip_frame), options_(options) {
  const int frames = static_cast<int>(model_.frames().size());
  if (tip_frame_ < 0 || tip_frame_ >= frames) {
    throw Error(
        fmt::format("IkSolver: tip frame index {} is out of range (model '{}' has frames "
                    "0 to {})",
                    tip_frame_, model_.name(), frames - 1));
  }
  options_.numeric.all_solutions = false;
  if (!options_.locks.empty()) locked_.emplace(lock_joints(model_, options_.locks));
  const Model& chain_model = this->chain_model();
  try {
    const SerialChain chain(chain_model, tip_frame_);
  } catch (const Error& e) {
    no_numeric_reason_ = e.what();
  }
  if (locked_ && !no_numeric_reason_.empty()) {
    throw Error(fmt::format("lock: model '{}' with its locked joints has no chain to solve: {}",
                            model_.name(), no_numeric_reason_));
  }
  const bool forced_numeric = options_.choice == IkSolverChoice::numeric;
  std::optional<RrpStructure> rrp = detect_rrp(chain_model, tip_frame_);
  if (rrp && !forced_numeric) rrp_.emplace(*rrp);
  if (!rrp && no_numeric_reason_.empty()) {
    AnalyticDetection detection = detect_analytic(chain_model, tip_frame_);
    analytic_reason_ = std::move(detection.reason);
    if (detection.structure && !forced_numeric) {
      analytic_ = std::make_shared<const AnalyticIk>(chain_model, *detection.structure);
    } else if (detection.structure) {
      analytic_reason_ = fmt::format(
          "the numerical solver was asked for, although the chain has a closed form: {}",
          AnalyticIk(chain_model, *detection.structure).description());
    }
  } else if (rrp && forced_numeric) {
    analytic_reason_ =
        "the numerical solver was asked for, although the chain has a closed form: closed form "
        "(spherical RRP arm)";
  }
  if (rrp_) {
    method_ = IkMethod::rrp;
  } else if (analytic_) {
    method_ = IkMethod::analytic;
  } else if (no_numeric_reason_.empty()) {
    method_ = IkMethod::numeric;
  }
  if (options_.choice == IkSolverChoice::analytic && method_ != IkMethod::rrp &&
      method_ != IkMethod::analytic) {
    throw Error(
        fmt::format("--solver analytic: model '{}' (tip frame '{}') has no closed-form "
                    "IK: {}",
                    model_.name(), model_.frames()[static_cast<size_t>(tip_frame_)].name,
                    !no_numeric_reason_.empty() ? no_numeric_reason_
                    : analytic_reason_.empty()  ? "it is not a spherical RRP arm"
                                                : analytic_reason_));
  }
  // Worker 0's solver, built now so that bad options throw here.
  workers_.push_back(std::make_unique<Worker>(chain_model));
  if (no_numeric_reason_.empty()) {
    workers_[0]->numeric = std::make_unique<NumericIk>(chain_model, tip_frame_, options_.numeric);
  }
}

IkSolver::~IkSolver() = default;
IkSolver::IkSolver(IkSolver&&) noexcept = default;
IkSolver& IkSolver::operator=(IkSolver&&) noexcept = default;

std::string IkSolver::description() const {
  switch (method_) {
    case IkMethod::rrp:
      return "closed form (spherical RRP arm)";
    case IkMethod::analytic:
      return analytic_->description();
    case IkMethod::numeric:
      return "numerical (Levenberg-Marquardt with joint limits and restarts)";
    case IkMethod::none:
      return "none";
  }
  return "none";
}

IkSolver::Worker& IkSolver::worker(int index) {
  std::unique_ptr<Worker>& w = workers_[static_cast<std::size_t>(index)];
  if (!w) w = std::make_unique<Worker>(chain_model());
  return *w;
}

ParallelGrain IkSolver::grain() const {
  // A closed-form solve takes ~0.2-1 us, a numerical one ~10 us: a worker needs enough of them to
  // pay for starting its thread (~20 us).
  return method_ == IkMethod::numeric ? ParallelGrain{8, 1} : ParallelGrain{512, 1};
}

void IkSolver::check_seeds(std::size_t n, std::span<const double> seeds, const char* what) const {
  const std::size_t dof = static_cast<std::size_t>(model_.dof());
  if (!seeds.empty() && seeds.size() != dof && seeds.size() != n * dof) {
    throw Error(
        fmt::format("{}: expected no seed, one seed of {} joint values ({}) or {} x {} "
                    "values (one per target), got {}",
                    what, dof, fmt::join(model_.dof_names(), ", "), n, dof, seeds.size()));
  }
}

const double* IkSolver::seed_row(std::span<const double> seeds, std::size_t i) const {
  if (seeds.empty()) return nullptr;
  const std::size_t dof = static_cast<std::size_t>(model_.dof());
  return seeds.data() + (seeds.size() == dof ? 0 : i * dof);
}

const Eigen::VectorXd* IkSolver::seed_of(Worker& w, std::span<const double> seeds,
                                         std::size_t i) const {
  const double* row = seed_row(seeds, i);
  if (row == nullptr) return nullptr;
  const std::size_t dof = static_cast<std::size_t>(model_.dof());
  w.seed.resize(static_cast<Eigen::Index>(dof));
  for (std::size_t j = 0; j < dof; ++j) w.seed[static_cast<Eigen::Index>(j)] = row[j];
  return &w.seed;
}

const Eigen::VectorXd* IkSolver::chain_seed(Worker& w, const Eigen::VectorXd* seed) const {
  if (seed == nullptr) return nullptr;
  reduce_locked_q(*locked_, *seed, w.chain_seed);
  return &w.chain_seed;
}

void IkSolver::to_full(const IkResult& chain, IkResult& full) const {
  full.status = chain.status;
  full.message = chain.message;
  full.distance_outside = chain.distance_outside;
  full.iterations = chain.iterations;
  full.restarts = chain.restarts;
  full.solutions.resize(chain.solutions.size());
  for (std::size_t i = 0; i < chain.solutions.size(); ++i) {
    const IkSolution& c = chain.solutions[i];
    IkSolution& f = full.solutions[i];
    expand_locked_q(*locked_, c.q, f.q);
    f.valid = c.valid;
    f.position_error = c.position_error;
    f.orientation_error = c.orientation_error;
    f.limit_joint = c.limit_joint < 0 ? -1 : locked_->full_dof[static_cast<size_t>(c.limit_joint)];
    f.limit_excess = c.limit_excess;
    f.singular = c.singular;
  }
}

IkResult IkSolver::solve_with(Worker& w, const IkTarget& target, const Eigen::VectorXd* seed,
                              bool all) {
  if (!locked_) return solve_chain(w, target, seed, all);
  const IkResult chain = solve_chain(w, target, chain_seed(w, seed), all);
  IkResult full;
  to_full(chain, full);
  return full;
}

IkResult IkSolver::solve_chain(Worker& w, const IkTarget& target, const Eigen::VectorXd* seed,
                               bool all) {
  const Model& model = chain_model();
  const bool unit_weights = (target.weights.array() == 1.0).all();
  if (analytic_ && closed_form_pose(target)) {
    IkResult result;
    analytic_->solve(target.T_root_tip, seed, result);
    return result;
  }
  if (rrp_ && unit_weights) {
    std::optional<Eigen::Vector3d> seed3;
    if (seed != nullptr) seed3 = Eigen::Vector3d((*seed)[0], (*seed)[1], (*seed)[2]);
    if (target.position_only) return rrp_->solve(target.T_root_tip.translation(), seed3);
    if (!target.T_root_tip.matrix().allFinite()) {
      IkResult invalid;
      invalid.status = IkStatus::invalid_input;
      invalid.message = "IK target: the pose is not finite";
      return invalid;
    }
    return rrp_pose_ik(*rrp_, model, w.data, tip_frame_, target.T_root_tip, seed3,
                       options_.numeric.orientation_tolerance);
  }
  if (!no_numeric_reason_.empty()) {
    throw Error(fmt::format("no IK solver for model '{}' (tip frame '{}'): {}", model_.name(),
                            model_.frames()[static_cast<size_t>(tip_frame_)].name,
                            no_numeric_reason_));
  }
  std::unique_ptr<NumericIk>& solver = all ? w.numeric_all : w.numeric;
  if (!solver) {
    NumericIkOptions o = options_.numeric;
    o.all_solutions = all;
    solver = std::make_unique<NumericIk>(model, tip_frame_, o);
  }
  return solver->solve(target, seed);
}

const IkResult& IkSolver::solve_into(Worker& w, const IkTarget& target, const Eigen::VectorXd* seed,
                                     bool track) {
  // The closed forms into the worker's result, reusing its storage (no allocation once warm):
  // the preferred solution alone, or (track) the one on the seed's branch.
  if (analytic_ && closed_form_pose(target)) {
    const Eigen::VectorXd* chain_q = locked_ ? chain_seed(w, seed) : seed;
    IkResult& out = locked_ ? w.chain_result : w.result;
    if (track && chain_q != nullptr) {
      analytic_->solve_tracking(target.T_root_tip, *chain_q, out);
    } else {
      analytic_->solve_nearest(target.T_root_tip, chain_q, out);
    }
    if (locked_) to_full(w.chain_result, w.result);
  } else {
    w.result = solve_with(w, target, seed, false);
  }
  return w.result;
}

IkResult IkSolver::solve(const IkTarget& target, const std::optional<Eigen::VectorXd>& seed) {
  const std::span<const double> s =
      seed ? std::span<const double>(seed->data(), seed->size()) : std::span<const double>();
  if (seed && seed->size() != model_.dof()) check_seeds(0, s, "IK seed");
  return solve_with(worker(0), target, seed ? &*seed : nullptr, false);
}

const IkResult& IkSolver::solve_preferred(const IkTarget& target, const Eigen::VectorXd* seed) {
  if (seed != nullptr && seed->size() != model_.dof()) {
    check_seeds(0, std::span<const double>(seed->data(), seed->size()), "IK seed");
  }
  return solve_into(worker(0), target, seed, false);
}

const IkResult& IkSolver::solve_tracking(const IkTarget& target, const Eigen::VectorXd& seed) {
  if (seed.size() != model_.dof()) {
    check_seeds(0, std::span<const double>(seed.data(), seed.size()), "IK seed");
  }
  return solve_into(worker(0), target, &seed, true);
}

IkResult IkSolver::solve_all(const IkTarget& target, const std::optional<Eigen::VectorXd>& seed) {
  const std::span<const double> s =
      seed ? std::span<const double>(seed->data(), seed->size()) : std::span<const double>();
  if (seed && seed->size() != model_.dof()) check_seeds(0, s, "IK seed");
  return solve_with(worker(0), target, seed ? &*seed : nullptr, true);
}

template <class PerChunk>
void IkSolver::for_each_chunk(std::size_t n, const BatchOptions& options, PerChunk&& per_chunk) {
  const ParallelPlan plan = plan_parallel(n, options, grain());
  if (workers_.size() < static_cast<std::size_t>(plan.workers)) {
    workers_.resize(static_cast<std::size_t>(plan.workers));
  }
  parallel_for(
      plan, [&](std::size_t begin, std::size_t end, int k) { per_chunk(worker(k), begin, end); });
}

template <class PerTarget>
void IkSolver::for_each_target(std::size_t n, const BatchOptions& options, PerTarget&& per_target) {
  for_each_chunk(n, options, [&](Worker& w, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) per_target(w, i);
  });
}

void IkSolver::solve(std::span<const IkTarget> targets, std::span<IkResult> results,
                     const BatchOptions& options, std::span<const double> seeds, bool all) {
  if (results.size() != targets.size()) {
    throw Error(fmt::format("IkSolver::solve: expected outputs for {} targets, got {}",
                            targets.size(), results.size()));
  }
  check_seeds(targets.size(), seeds, "IkSolver::solve");
  for_each_target(targets.size(), options, [&](Worker& w, std::size_t i) {
    results[i] = solve_with(w, targets[i], seed_of(w, seeds, i), all);
  });
}

namespace {

void check_q_size(std::size_t n, std::size_t dof, std::size_t q_size, std::size_t status_size,
                  const char* what) {
  if (status_size != n) {
    throw Error(fmt::format("{}: expected statuses for {} targets, got {}", what, n, status_size));
  }
  if (q_size != n * dof) {
    throw Error(fmt::format("{}: expected {} x {} = {} joint values (row-major) for q, got {}",
                            what, n, dof, n * dof, q_size));
  }
}

void store_front(const IkResult& result, double* row, std::size_t dof) {
  for (std::size_t j = 0; j < dof; ++j) {
    row[j] =
        result.solutions.empty() ? 0.0 : result.solutions.front().q[static_cast<Eigen::Index>(j)];
  }
}

}  // namespace

void IkSolver::solve(std::span<const IkTarget> targets, std::span<double> q,
                     std::span<IkStatus> status, const BatchOptions& options,
                     std::span<const double> seeds) {
  const std::size_t n = targets.size();
  const std::size_t dof = static_cast<std::size_t>(model_.dof());
  check_q_size(n, dof, q.size(), status.size(), "IkSolver::solve");
  check_seeds(n, seeds, "IkSolver::solve");
  auto one_by_one = [&](Worker& w, std::size_t i) {
    const IkResult& result = solve_into(w, targets[i], seed_of(w, seeds, i));
    status[i] = result.status;
    store_front(result, q.data() + i * dof, dof);
  };
  if (!analytic_ || locked_ || !analytic_->has_lanes()) {
    for_each_target(n, options, one_by_one);
    return;
  }
  // The closed form's vector lanes, AnalyticIk::kLanes targets at a time; what they leave, one
  // at a time.
  for_each_chunk(n, options, [&](Worker& w, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; i += AnalyticIk::kLanes) {
      const int m = static_cast<int>(std::min<std::size_t>(AnalyticIk::kLanes, end - i));
      const Eigen::Isometry3d* T[AnalyticIk::kLanes];
      const double* seed[AnalyticIk::kLanes];
      double* row[AnalyticIk::kLanes];
      int index[AnalyticIk::kLanes];
      int lanes = 0;
      for (int j = 0; j < m; ++j) {
        const std::size_t t = i + static_cast<std::size_t>(j);
        if (!closed_form_pose(targets[t])) continue;
        T[lanes] = &targets[t].T_root_tip;
        seed[lanes] = seed_row(seeds, t);
        row[lanes] = q.data() + t * dof;
        index[lanes++] = j;
      }
      const unsigned solved = analytic_->solve_nearest_lanes(T, seed, row, lanes);
      unsigned done = 0;
      for (int l = 0; l < lanes; ++l) {
        if ((solved >> l) & 1u) done |= 1u << index[l];
      }
      for (int j = 0; j < m; ++j) {
        if ((done >> j) & 1u) {
          status[i + static_cast<std::size_t>(j)] = IkStatus::solved;
        } else {
          one_by_one(w, i + static_cast<std::size_t>(j));
        }
      }
    }
  });
}

void IkSolver::solve_positions(std::span<const double> p_root_tip, std::span<double> q,
                               std::span<IkStatus> status, const BatchOptions& options,
                               std::span<const double> seeds) {
  if (p_root_tip.size() % 3 != 0) {
    throw Error(fmt::format("IkSolver::solve_positions: expected n x 3 target values, got {}",
                            p_root_tip.size()));
  }
  const std::size_t n = p_root_tip.size() / 3;
  const std::size_t dof = static_cast<std::size_t>(model_.dof());
  check_q_size(n, dof, q.size(), status.size(), "IkSolver::solve_positions");
  check_seeds(n, seeds, "IkSolver::solve_positions");
  if (rrp_ && !locked_ && seeds.empty() && dof == 3) {
    // The vectorised kernel works on columns: transpose in blocks of its SIMD-friendly size.
    constexpr std::size_t kBlock = 256;
    parallel_for(n, options, ParallelGrain{8192, kBlock},
                 [&](std::size_t begin, std::size_t end, int) {
                   double in[3][kBlock], out[3][kBlock];
                   for (std::size_t b = begin; b < end; b += kBlock) {
                     const std::size_t m = std::min(kBlock, end - b);
                     for (std::size_t i = 0; i < m; ++i) {
                       for (int k = 0; k < 3; ++k) in[k][i] = p_root_tip[3 * (b + i) + k];
                     }
                     rrp_ik_batch(*rrp_, {{in[0], m}, {in[1], m}, {in[2], m}},
                                  {{out[0], m}, {out[1], m}, {out[2], m}}, status.subspan(b, m));
                     for (std::size_t i = 0; i < m; ++i) {
                       for (int k = 0; k < 3; ++k) q[3 * (b + i) + k] = out[k][i];
                     }
                   }
                 });
    return;
  }
  for_each_target(n, options, [&](Worker& w, std::size_t i) {
    const Eigen::Vector3d p(p_root_tip[3 * i], p_root_tip[3 * i + 1], p_root_tip[3 * i + 2]);
    const IkResult result = solve_with(w, IkTarget::position(p), seed_of(w, seeds, i), false);
    status[i] = result.status;
    store_front(result, q.data() + i * dof, dof);
  });
}

}  // namespace armkin
