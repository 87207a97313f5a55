#include "robot.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <utility>

#include "armkin/error.hpp"
#include "armkin/ik/serial_chain.hpp"
#include "armkin/kinematics.hpp"

namespace armkin::python {

namespace {

/// Rows per worker of the RRP closed forms (as the threaded rrp_*_batch), starting at multiples
/// of the 256-point blocks of batch.cpp.
constexpr ParallelGrain kRrpGrain{8192, 256};

/// Writes the preferred solution of `result` (or zeros) into row i of q.
void store(const IkResult& result, std::ptrdiff_t i, const Rows& q) {
  for (std::ptrdiff_t j = 0; j < q.cols; ++j) {
    q(i, j) = result.solutions.empty() ? 0.0 : result.solutions.front().q[j];
  }
}

}  // namespace

Robot::Robot(Model model, int tool_frame, const NumericIkOptions& options)
    : model_(std::move(model)), data_(model_), tool_frame_(tool_frame), options_(options) {
  const int frames = static_cast<int>(model_.frames().size());
  if (tool_frame_ < 0 || tool_frame_ >= frames) {
    throw Error(fmt::format("robot '{}': tool frame index {} is out of range (expected 0 to {})",
                            model_.name(), tool_frame_, frames - 1));
  }
  if (auto structure = detect_rrp(model_, tool_frame_)) rrp_.emplace(*structure);
  try {
    const SerialChain chain(model_, tool_frame_);
  } catch (const Error& e) {
    no_numeric_reason_ = e.what();
  }
  if (no_numeric_reason_.empty()) {
    numeric_ = std::make_unique<NumericIk>(model_, tool_frame_, options_);
  }
}

std::string_view Robot::solver() const {
  if (rrp_) return "rrp";
  return numeric_ ? "numeric" : "none";
}

Eigen::Isometry3d Robot::fk(const Eigen::Ref<const Eigen::VectorXd>& q, int frame,
                            int relative_to) {
  forward_kinematics(model_, data_, q);
  if (relative_to == 0) return data_.T_root_frame[static_cast<size_t>(frame)];
  return relative_pose(data_, relative_to, frame);
}

Jacobian Robot::jacobian(const Eigen::Ref<const Eigen::VectorXd>& q, int frame,
                         JacobianFrame expressed_in) {
  forward_kinematics(model_, data_, q);
  return frame_jacobian(model_, data_, frame, expressed_in);
}

void Robot::require_numeric() const {
  if (!numeric_) {
    throw Error(fmt::format("robot '{}' has no IK solver for its tool frame '{}': {}",
                            model_.name(), model_.frames()[static_cast<size_t>(tool_frame_)].name,
                            no_numeric_reason_));
  }
}

NumericIk& Robot::numeric(bool all) {
  require_numeric();
  if (!all) return *numeric_;
  if (!numeric_all_) {
    NumericIkOptions options = options_;
    options.all_solutions = true;
    numeric_all_ = std::make_unique<NumericIk>(model_, tool_frame_, options);
  }
  return *numeric_all_;
}

IkResult Robot::ik(const IkTarget& target, const std::optional<Eigen::VectorXd>& seed, bool all) {
  if (seed) check_configuration(model_, *seed, "ik seed");
  IkResult result;
  // The closed form answers plain position targets; weighted ones need the numerical solver.
  const bool plain_position = target.position_only && (target.weights.array() == 1.0).all();
  if (plain_position && rrp_) {
    std::optional<Eigen::Vector3d> seed3;
    if (seed) seed3 = Eigen::Vector3d(*seed);
    result = rrp_->solve(target.T_root_tip.translation(), seed3);
  } else {
    result = numeric(all).solve(target, seed ? &*seed : nullptr);
  }
  if (!all && result.solutions.size() > 1) result.solutions.resize(1);
  return result;
}

void Robot::fk_rows(const ConstRows& q, int frame, const Rows& out,
                    const BatchOptions& options) const {
  Eigen::VectorXd qi(model_.dof());
  for (std::ptrdiff_t i = 0; i < q.rows; ++i) {
    for (std::ptrdiff_t j = 0; j < q.cols; ++j) qi[j] = q(i, j);
    if (!qi.allFinite()) {
      throw Error(fmt::format("fk_batch: row {} of q is not finite: [{}]", i,
                              fmt::join(qi.data(), qi.data() + qi.size(), ", ")));
    }
  }
  const std::size_t n = static_cast<std::size_t>(q.rows);
  // Tool positions of the canonical RRP arm: the closed form of rrp_fk_batch.
  if (rrp_ && rrp_->canonical() && frame == tool_frame_ && out.cols == 3) {
    parallel_for(n, options, kRrpGrain, [&](std::size_t begin, std::size_t end, int) {
      const auto b = static_cast<std::ptrdiff_t>(begin), m = static_cast<std::ptrdiff_t>(end - begin);
      rrp_fk_rows(rrp_->parameters(), q.slice(b, m), out.slice(b, m));
    });
    return;
  }
  parallel_for(n, options, {256, 1}, [&](std::size_t begin, std::size_t end, int) {
    Data data(model_);
    Eigen::VectorXd qk(model_.dof());
    for (auto i = static_cast<std::ptrdiff_t>(begin); i < static_cast<std::ptrdiff_t>(end); ++i) {
      for (std::ptrdiff_t j = 0; j < q.cols; ++j) qk[j] = q(i, j);
      forward_kinematics(model_, data, qk);
      const Eigen::Isometry3d& T = data.T_root_frame[static_cast<size_t>(frame)];
      if (out.cols == 3) {
        for (int k = 0; k < 3; ++k) out(i, k) = T.translation()[k];
      } else {
        for (int r = 0; r < 4; ++r) {
          for (int c = 0; c < 4; ++c) out(i, 4 * r + c) = T.matrix()(r, c);
        }
      }
    }
  });
}

void Robot::ik_rows(const ConstRows& targets, const ConstRows* seeds, const Rows& q,
                    std::int8_t* status, const BatchOptions& options) const {
  const bool positions = targets.cols == 3;
  const std::size_t n = static_cast<std::size_t>(targets.rows);
  if (positions && rrp_ && seeds == nullptr) {
    parallel_for(n, options, kRrpGrain, [&](std::size_t begin, std::size_t end, int) {
      const auto b = static_cast<std::ptrdiff_t>(begin), m = static_cast<std::ptrdiff_t>(end - begin);
      rrp_ik_rows(*rrp_, targets.slice(b, m), q.slice(b, m), status + b);
    });
    return;
  }
  if (!(positions && rrp_)) require_numeric();
  // Each worker its own solver: ik_rows runs without the GIL, next to other calls on this robot.
  const ParallelGrain grain = positions && rrp_ ? ParallelGrain{512, 1} : ParallelGrain{8, 1};
  parallel_for(n, options, grain, [&](std::size_t begin, std::size_t end, int) {
    std::unique_ptr<NumericIk> solver;
    if (!(positions && rrp_)) solver = std::make_unique<NumericIk>(model_, tool_frame_, options_);
    Eigen::VectorXd seed(model_.dof());
    for (auto i = static_cast<std::ptrdiff_t>(begin); i < static_cast<std::ptrdiff_t>(end); ++i) {
      if (seeds != nullptr) {
        const std::ptrdiff_t row = seeds->rows == 1 ? 0 : i;
        for (std::ptrdiff_t j = 0; j < seeds->cols; ++j) seed[j] = (*seeds)(row, j);
      }
      const Eigen::VectorXd* seed_ptr = seeds != nullptr ? &seed : nullptr;
      IkResult result;
      if (positions) {
        const Eigen::Vector3d p(targets(i, 0), targets(i, 1), targets(i, 2));
        if (rrp_) {
          result = rrp_->solve(p, seed_ptr ? std::optional<Eigen::Vector3d>(seed) : std::nullopt);
        } else {
          result = solver->solve(IkTarget::position(p), seed_ptr);
        }
      } else {
        Eigen::Matrix4d m;
        for (int r = 0; r < 4; ++r) {
          for (int c = 0; c < 4; ++c) m(r, c) = targets(i, 4 * r + c);
        }
        if (!is_rigid_transform(m)) {
          status[i] = static_cast<std::int8_t>(IkStatus::invalid_input);
          for (std::ptrdiff_t j = 0; j < q.cols; ++j) q(i, j) = 0.0;
          continue;
        }
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.matrix() = m;
        result = solver->solve(IkTarget::pose(T), seed_ptr);
      }
      status[i] = static_cast<std::int8_t>(result.status);
      store(result, i, q);
    }
  });
}

}  // namespace armkin::python
