#include "armkin/batch.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "armkin/data.hpp"
#include "armkin/error.hpp"
#include "armkin/ik/serial_chain.hpp"
#include "armkin/kinematics.hpp"

namespace armkin {

namespace {

/// Rows per worker below which starting a thread costs more than it saves (FK: ~0.2 us a row).
constexpr ParallelGrain kFkGrain{256, 1};

void check_frame(const Model& model, int frame, const char* what, const char* role) {
  const int frames = static_cast<int>(model.frames().size());
  if (frame < 0 || frame >= frames) {
    throw Error(fmt::format("{}: {} frame index {} is out of range (model '{}' has frames 0 to {})",
                            what, role, frame, model.name(), frames - 1));
  }
}

/// Checks the sizes and calls pose(i, T) for every row, a Data per worker.
template <class Store>
void fk_rows(const Model& model, int frame, int relative_to, std::span<const double> q,
             std::size_t n, const BatchOptions& options, const char* what, Store&& store) {
  check_frame(model, frame, what, "target");
  check_frame(model, relative_to, what, "relative_to");
  const std::size_t dof = static_cast<std::size_t>(model.dof());
  if (q.size() != n * dof) {
    throw Error(fmt::format("{}: expected {} x {} = {} joint values (row-major), got {}", what, n,
                            dof, n * dof, q.size()));
  }
  parallel_for(n, options, kFkGrain, [&](std::size_t begin, std::size_t end, int) {
    Data data(model);
    for (std::size_t i = begin; i < end; ++i) {
      const Eigen::Map<const Eigen::VectorXd> qi(q.data() + i * dof,
                                                 static_cast<Eigen::Index>(dof));
      if (!qi.allFinite()) {
        throw Error(fmt::format("{}: row {} of q is not finite: [{}]", what, i,
                                fmt::join(qi.data(), qi.data() + qi.size(), ", ")));
      }
      forward_kinematics(model, data, qi);
      store(i, relative_pose(data, relative_to, frame));
    }
  });
}

}  // namespace

void fk_batch(const Model& model, int frame, std::span<const double> q,
              std::span<Eigen::Isometry3d> T_out, const BatchOptions& options, int relative_to) {
  fk_rows(model, frame, relative_to, q, T_out.size(), options, "fk_batch",
          [&](std::size_t i, const Eigen::Isometry3d& T) { T_out[i] = T; });
}

void fk_position_batch(const Model& model, int frame, std::span<const double> q,
                       std::span<double> p_out, const BatchOptions& options, int relative_to) {
  if (p_out.size() % 3 != 0) {
    throw Error(
        fmt::format("fk_position_batch: expected an output of n x 3 values, got {}", p_out.size()));
  }
  fk_rows(model, frame, relative_to, q, p_out.size() / 3, options, "fk_position_batch",
          [&](std::size_t i, const Eigen::Isometry3d& T) {
            for (int k = 0; k < 3; ++k)
              p_out[3 * i + static_cast<std::size_t>(k)] = T.translation()[k];
          });
}

// ---------------------------------------------------------------------------------------------

struct BatchIk::Worker {
  explicit Worker(const Model& model) : data(model) {}
  Data data;                           ///< FK of the RRP pose check
  std::unique_ptr<NumericIk> numeric;  ///< built on the first target that needs it
};

BatchIk::BatchIk(const Model& model, int tip_frame, NumericIkOptions options)
    : model_(model), tip_frame_(tip_frame), options_(options) {
  check_frame(model_, tip_frame_, "BatchIk", "tip");
  if (auto structure = detect_rrp(model_, tip_frame_)) rrp_.emplace(*structure);
  try {
    const SerialChain chain(model_, tip_frame_);
  } catch (const Error& e) {
    no_numeric_reason_ = e.what();
  }
  // Worker 0's solver, built now so that bad options throw here; the other workers build theirs
  // on first use.
  workers_.push_back(std::make_unique<Worker>(model_));
  if (no_numeric_reason_.empty()) {
    workers_[0]->numeric = std::make_unique<NumericIk>(model_, tip_frame_, options_);
  }
}

BatchIk::~BatchIk() = default;
BatchIk::BatchIk(BatchIk&&) noexcept = default;
BatchIk& BatchIk::operator=(BatchIk&&) noexcept = default;

BatchIk::Worker& BatchIk::worker(int index) {
  std::unique_ptr<Worker>& w = workers_[static_cast<std::size_t>(index)];
  if (!w) w = std::make_unique<Worker>(model_);
  return *w;
}

ParallelGrain BatchIk::grain() const {
  // A closed-form solve takes ~0.2 us, a numerical one ~10 us: a worker needs enough of them to
  // pay for starting its thread (~20 us).
  return rrp_ ? ParallelGrain{512, 1} : ParallelGrain{8, 1};
}

void BatchIk::check(std::size_t n, std::size_t m, const Eigen::VectorXd* seed,
                    const char* what) const {
  if (m != n) {
    throw Error(fmt::format("{}: expected outputs for {} targets, got {}", what, n, m));
  }
  if (seed != nullptr && seed->size() != model_.dof()) {
    throw Error(fmt::format("{}: expected a seed of {} joint values ({}), got {}", what,
                            model_.dof(), fmt::join(model_.dof_names(), ", "), seed->size()));
  }
}

template <class PerTarget>
void BatchIk::for_each_target(std::size_t n, const BatchOptions& options, PerTarget&& per_target) {
  const ParallelPlan plan = plan_parallel(n, options, grain());
  if (workers_.size() < static_cast<std::size_t>(plan.workers)) {
    workers_.resize(static_cast<std::size_t>(plan.workers));
  }
  parallel_for(plan, [&](std::size_t begin, std::size_t end, int k) {
    Worker& w = worker(k);
    for (std::size_t i = begin; i < end; ++i) per_target(w, i);
  });
}

IkResult BatchIk::solve_with(Worker& w, const IkTarget& target, const Eigen::VectorXd* seed) {
  const bool unit_weights = (target.weights.array() == 1.0).all();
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
    return rrp_pose_ik(*rrp_, model_, w.data, tip_frame_, target.T_root_tip, seed3,
                       options_.orientation_tolerance);
  }
  if (!no_numeric_reason_.empty()) {
    throw Error(fmt::format(
        "BatchIk: no IK solver for model '{}' (tip frame '{}'): {}", model_.name(),
        model_.frames()[static_cast<std::size_t>(tip_frame_)].name, no_numeric_reason_));
  }
  if (!w.numeric) w.numeric = std::make_unique<NumericIk>(model_, tip_frame_, options_);
  return w.numeric->solve(target, seed);
}

IkResult BatchIk::solve_one(const IkTarget& target, const Eigen::VectorXd* seed) {
  check(1, 1, seed, "BatchIk::solve_one");
  return solve_with(worker(0), target, seed);
}

void BatchIk::solve(std::span<const IkTarget> targets, std::span<IkResult> results,
                    const BatchOptions& options, const Eigen::VectorXd* seed) {
  check(targets.size(), results.size(), seed, "BatchIk::solve");
  for_each_target(targets.size(), options,
                  [&](Worker& w, std::size_t i) { results[i] = solve_with(w, targets[i], seed); });
}

void BatchIk::solve(std::span<const IkTarget> targets, std::span<double> q,
                    std::span<IkStatus> status, const BatchOptions& options,
                    const Eigen::VectorXd* seed) {
  const std::size_t n = targets.size();
  const std::size_t dof = static_cast<std::size_t>(model_.dof());
  check(n, status.size(), seed, "BatchIk::solve");
  if (q.size() != n * dof) {
    throw Error(
        fmt::format("BatchIk::solve: expected {} x {} = {} joint values (row-major) for "
                    "q, got {}",
                    n, dof, n * dof, q.size()));
  }
  for_each_target(n, options, [&](Worker& w, std::size_t i) {
    const IkResult result = solve_with(w, targets[i], seed);
    status[i] = result.status;
    double* row = q.data() + i * dof;
    for (std::size_t j = 0; j < dof; ++j) {
      row[j] =
          result.solutions.empty() ? 0.0 : result.solutions.front().q[static_cast<Eigen::Index>(j)];
    }
  });
}

}  // namespace armkin
