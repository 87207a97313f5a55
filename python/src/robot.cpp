#include "robot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <span>
#include <utility>
#include <vector>

#include "armkin/error.hpp"
#include "armkin/kinematics.hpp"
#include "arrays.hpp"

namespace armkin::python {

namespace {

/// Rows per worker of the RRP closed-form FK (as the threaded rrp_fk_batch), starting at
/// multiples of the 256-point blocks of batch.cpp.
constexpr ParallelGrain kRrpGrain{8192, 256};

}  // namespace

Robot::Robot(Model model, int tool_frame, const NumericIkOptions& options)
    : model_(std::move(model)),
      data_(model_),
      tool_frame_(tool_frame),
      options_(options),
      solver_mutex_(std::make_unique<std::mutex>()) {
  const int frames = static_cast<int>(model_.frames().size());
  if (tool_frame_ < 0 || tool_frame_ >= frames) {
    throw Error(fmt::format("robot '{}': tool frame index {} is out of range (expected 0 to {})",
                            model_.name(), tool_frame_, frames - 1));
  }
  IkSolverOptions solver_options;
  solver_options.numeric = options_;
  solver_ = std::make_unique<IkSolver>(model_, tool_frame_, solver_options);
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

void Robot::require_solver() const {
  if (solver_->method() == IkMethod::none) {
    throw Error(
        fmt::format("robot '{}' has no IK solver for its tool frame '{}': no moving joint "
                    "lies between the root and it",
                    model_.name(), model_.frames()[static_cast<size_t>(tool_frame_)].name));
  }
}

IkSolver& Robot::solver_for(const std::vector<JointLock>& locks) const {
  if (locks.empty()) return *solver_;
  const auto same = [&](const std::vector<JointLock>& held) {
    return std::equal(held.begin(), held.end(), locks.begin(), locks.end(),
                      [](const JointLock& a, const JointLock& b) {
                        return a.joint == b.joint && a.value == b.value;
                      });
  };
  if (!locked_solver_ || !same(locked_solver_->options().locks)) {
    IkSolverOptions options = solver_->options();
    options.locks = locks;
    locked_solver_ = std::make_unique<IkSolver>(model_, tool_frame_, options);
  }
  return *locked_solver_;
}

IkResult Robot::ik(const IkTarget& target, const std::optional<Eigen::VectorXd>& seed, bool all,
                   const std::vector<JointLock>& locks) {
  if (seed) check_configuration(model_, *seed, "ik seed");
  require_solver();
  const std::lock_guard lock(*solver_mutex_);
  IkSolver& solver = solver_for(locks);
  IkResult result = all ? solver.solve_all(target, seed) : solver.solve(target, seed);
  if (!all && result.solutions.size() > 1) result.solutions.resize(1);
  return result;
}

void Robot::fk_rows(const ConstRows& q, int frame, const Rows& out,
                    const BatchOptions& options) const {
  const std::size_t n = static_cast<std::size_t>(q.rows);
  // Tool positions of the canonical RRP arm: the closed form of rrp_fk_batch (a non-finite row
  // comes out NaN there).
  if (rrp() && rrp()->canonical() && frame == tool_frame_ && out.cols == 3) {
    parallel_for(n, options, kRrpGrain, [&](std::size_t begin, std::size_t end, int) {
      const auto b = static_cast<std::ptrdiff_t>(begin),
                 m = static_cast<std::ptrdiff_t>(end - begin);
      rrp_fk_rows(rrp()->parameters(), q.slice(b, m), out.slice(b, m));
    });
    return;
  }
  parallel_for(n, options, {256, 1}, [&](std::size_t begin, std::size_t end, int) {
    Data data(model_);
    Eigen::VectorXd qk(model_.dof());
    for (auto i = static_cast<std::ptrdiff_t>(begin); i < static_cast<std::ptrdiff_t>(end); ++i) {
      for (std::ptrdiff_t j = 0; j < q.cols; ++j) qk[j] = q(i, j);
      if (!qk.allFinite()) {  // a bad row: NaN, and the batch goes on
        nan_row(out, i);
        continue;
      }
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
                    std::int8_t* status, const BatchOptions& options,
                    const std::vector<JointLock>& locks) const {
  const std::size_t n = static_cast<std::size_t>(targets.rows);
  const std::size_t dof = static_cast<std::size_t>(model_.dof());
  require_solver();
  // Row-major copies for IkSolver (the arrays may be strided).
  std::vector<double> seed_values;
  if (seeds != nullptr) {
    seed_values.resize(static_cast<std::size_t>(seeds->rows) * dof);
    for (std::ptrdiff_t i = 0; i < seeds->rows; ++i) {
      for (std::ptrdiff_t j = 0; j < seeds->cols; ++j) {
        seed_values[static_cast<std::size_t>(i) * dof + static_cast<std::size_t>(j)] =
            (*seeds)(i, j);
      }
    }
  }
  std::vector<IkStatus> codes(n);
  const std::span<double> q_out(q.data, n * dof);
  if (targets.cols == 3) {
    std::vector<double> p(3 * n);
    for (std::size_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) p[3 * i + k] = targets(static_cast<std::ptrdiff_t>(i), k);
    }
    const std::lock_guard lock(*solver_mutex_);
    solver_for(locks).solve_positions(p, q_out, codes, options, seed_values);
  } else {
    // Poses: a row that is not a rigid transform is invalid_input here, the others are solved.
    std::vector<IkTarget> poses;
    std::vector<std::size_t> row_of;
    std::vector<double> pose_seeds;
    for (std::size_t i = 0; i < n; ++i) {
      Eigen::Matrix4d m;
      for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) m(r, c) = targets(static_cast<std::ptrdiff_t>(i), 4 * r + c);
      }
      if (!is_rigid_transform(m)) {
        codes[i] = IkStatus::invalid_input;
        continue;
      }
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.matrix() = m;
      poses.push_back(IkTarget::pose(T));
      row_of.push_back(i);
      if (seeds != nullptr && seeds->rows != 1) {
        pose_seeds.insert(pose_seeds.end(),
                          seed_values.begin() + static_cast<std::ptrdiff_t>(i * dof),
                          seed_values.begin() + static_cast<std::ptrdiff_t>((i + 1) * dof));
      }
    }
    std::vector<double> pose_q(poses.size() * dof);
    std::vector<IkStatus> pose_codes(poses.size());
    {
      const std::lock_guard lock(*solver_mutex_);
      solver_for(locks).solve(poses, pose_q, pose_codes, options,
                              seeds != nullptr && seeds->rows != 1 ? pose_seeds : seed_values);
    }
    for (std::size_t k = 0; k < poses.size(); ++k) {
      codes[row_of[k]] = pose_codes[k];
      std::copy_n(pose_q.begin() + static_cast<std::ptrdiff_t>(k * dof), dof,
                  q_out.begin() + static_cast<std::ptrdiff_t>(row_of[k] * dof));
    }
  }
  for (std::size_t i = 0; i < n; ++i) status[i] = static_cast<std::int8_t>(codes[i]);
  nan_failed_rows(q, status);
}

}  // namespace armkin::python
