// NumericIk: input checks, the reach test, the restart loop and the result.
#include "armkin/ik/numeric.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "armkin/error.hpp"
#include "armkin/ik/random.hpp"
#include "armkin/kinematics.hpp"
#include "numeric_lm.hpp"
#include "target_rotation.hpp"

namespace armkin {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

double wrap_angle(double a) {
  double w = std::remainder(a, 2.0 * kPi);
  if (w <= -kPi) w += 2.0 * kPi;
  return w;
}

const NumericIkOptions& checked(const NumericIkOptions& o) {
  auto fail = [](const char* what, double value) {
    throw Error(fmt::format("NumericIkOptions: expected {}, got {}", what, value));
  };
  if (o.max_iterations < 1) fail("max_iterations >= 1", o.max_iterations);
  if (o.max_restarts < 0) fail("max_restarts >= 0", o.max_restarts);
  if (o.max_attempt_iterations < 1) fail("max_attempt_iterations >= 1", o.max_attempt_iterations);
  if (!(o.max_time_s > 0.0)) fail("max_time_s > 0 (s)", o.max_time_s);
  if (!(o.position_tolerance > 0.0) || !std::isfinite(o.position_tolerance)) {
    fail("a finite position_tolerance > 0 (m)", o.position_tolerance);
  }
  if (!(o.orientation_tolerance > 0.0) || !std::isfinite(o.orientation_tolerance)) {
    fail("a finite orientation_tolerance > 0 (rad)", o.orientation_tolerance);
  }
  if (!(o.convergence_tolerance > 0.0) || !std::isfinite(o.convergence_tolerance)) {
    fail("a finite convergence_tolerance > 0", o.convergence_tolerance);
  }
  if (o.max_solutions < 1) fail("max_solutions >= 1", o.max_solutions);
  if (!(o.distinct_distance >= 0.0) || !std::isfinite(o.distinct_distance)) {
    fail("a finite distinct_distance >= 0", o.distinct_distance);
  }
  return o;
}

/// Clears `r` for a new solve, keeping the storage of its solutions and message.
void reset(IkResult& r) {
  r.status = IkStatus::invalid_input;
  r.message.clear();
  r.distance_outside = 0.0;
  r.iterations = 0;
  r.restarts = 0;
}

/// An invalid_input result: no solutions and the message.
void set_invalid(IkResult& r, std::string message) {
  r.status = IkStatus::invalid_input;
  r.solutions.clear();
  r.message = std::move(message);
}

/// Largest pool of found solutions allocated up front (all_solutions with huge budgets grows it).
constexpr int kMaxPool = 4096;

}  // namespace

IkTarget IkTarget::pose(const Eigen::Isometry3d& T_root_tip) {
  IkTarget t;
  t.T_root_tip = T_root_tip;
  return t;
}

IkTarget IkTarget::position(const Eigen::Vector3d& p_root_tip) {
  IkTarget t;
  t.T_root_tip.translation() = p_root_tip;
  t.position_only = true;
  return t;
}

NumericIk::NumericIk(const Model& model, int tip_frame, NumericIkOptions options)
    : model_(model),
      chain_(model_, tip_frame),
      options_(checked(options)),
      data_(model_),
      kernel_(make_numeric_ik_kernel(
          chain_,
          LmTolerances{options_.position_tolerance, options_.orientation_tolerance,
                       std::min({options_.convergence_tolerance, options_.position_tolerance,
                                 options_.orientation_tolerance})})),
      x_(chain_.variables()),
      sample_lo_(chain_.variables()),
      sample_hi_(chain_.variables()),
      default_seed_(model_.dof()),
      q_base_(model_.dof()),
      x_seed_(chain_.variables()),
      best_x_(chain_.variables()) {
  // Restart ranges: the limits; 2 pi (revolute) or 1 m (prismatic) from a one-sided limit;
  // [-pi, pi] for unbounded joints.
  for (int v = 0; v < chain_.variables(); ++v) {
    bool prismatic = false;
    for (const auto& link : chain_.links()) prismatic |= link.variable == v && link.prismatic;
    const double span = prismatic ? 1.0 : 2.0 * kPi;
    const double lo = chain_.lower()[v], hi = chain_.upper()[v];
    sample_lo_[v] = std::isfinite(lo) ? lo : (std::isfinite(hi) ? hi - span : -0.5 * span);
    sample_hi_[v] = std::isfinite(hi) ? hi : sample_lo_[v] + span;
  }
  // The default start: mid-limits per q entry, 0 for unbounded, the finite bound for one-sided.
  auto mid = [](double lo, double hi) {
    if (std::isfinite(lo) && std::isfinite(hi)) return 0.5 * (lo + hi);
    if (std::isfinite(lo)) return lo;
    if (std::isfinite(hi)) return hi;
    return 0.0;
  };
  const Eigen::VectorXd lo = model_.lower_limits(), hi = model_.upper_limits();
  for (int i = 0; i < model_.dof(); ++i) default_seed_[i] = mid(lo[i], hi[i]);
  for (int v = 0; v < chain_.variables(); ++v) {
    default_seed_[chain_.dofs()[static_cast<size_t>(v)]] =
        mid(chain_.lower()[v], chain_.upper()[v]);
  }
  // Pool of found solutions: one without all_solutions; else at most one per attempt.
  const int pool = options_.all_solutions
                       ? std::min({options_.max_solutions, options_.max_restarts + 1, kMaxPool})
                       : 1;
  found_.resize(chain_.variables(), pool);
  found_distance_.resize(static_cast<size_t>(pool));
  order_.resize(static_cast<size_t>(pool));
}

NumericIk::~NumericIk() = default;
NumericIk::NumericIk(NumericIk&&) noexcept = default;
NumericIk& NumericIk::operator=(NumericIk&&) noexcept = default;

double NumericIk::variable_distance(const Eigen::Ref<const Eigen::VectorXd>& a,
                                    const Eigen::Ref<const Eigen::VectorXd>& b) const {
  double d = 0.0;
  for (int v = 0; v < chain_.variables(); ++v) {
    const double diff = chain_.wraps(v) ? wrap_angle(a[v] - b[v]) : a[v] - b[v];
    d = std::max(d, std::abs(diff));
  }
  return d;
}

void NumericIk::make_solution(const Eigen::Ref<const Eigen::VectorXd>& x,
                              const Eigen::Isometry3d& T_target,
                              const Eigen::Matrix<double, 6, 1>& weights, IkSolution& s) {
  s.q = q_base_;  // no allocation once s.q has model.dof() entries
  for (int v = 0; v < chain_.variables(); ++v) {
    s.q[chain_.dofs()[static_cast<size_t>(v)]] = chain_.wraps(v) ? wrap_angle(x[v]) : x[v];
  }
  forward_kinematics(model_, data_, s.q);
  const Eigen::Isometry3d& T = data_.T_root_frame[static_cast<size_t>(chain_.tip_frame())];
  const Eigen::Matrix3d Rt = T_target.linear().transpose();
  const Eigen::Vector3d ep = Rt * (T.translation() - T_target.translation());
  const Eigen::Vector3d eo = rotation_log(Rt * T.linear());
  Eigen::Vector3d ep_weighted = Eigen::Vector3d::Zero(), eo_weighted = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    if (weights[i] > 0.0) ep_weighted[i] = ep[i];
    if (weights[i + 3] > 0.0) eo_weighted[i] = eo[i];
  }
  // stableNorm: a target at 1e308 m is 1e308 m off, not inf (its square overflows); a pose so far
  // out that FK overflows (inf - inf) is infinitely far off, not NaN.
  const double pos = ep_weighted.stableNorm(), ori = eo_weighted.stableNorm();
  s.position_error = std::isnan(pos) ? kInf : pos;
  s.orientation_error = std::isnan(ori) ? kInf : ori;
  s.valid = within_limits(model_, s.q);  // allocates only to list violations
  for (const auto& link : chain_.links()) {
    const Joint& joint = model_.joints()[static_cast<size_t>(link.joint)];
    if (!joint.mimic) continue;
    const double value = data_.joint_values[link.joint];
    s.valid = s.valid && value >= joint.lower - 1e-12 && value <= joint.upper + 1e-12;
  }
}

IkResult NumericIk::solve(const IkTarget& target, const Eigen::VectorXd* q_seed) {
  IkResult result;
  solve(target, result, q_seed);
  return result;
}

void NumericIk::solve(const IkTarget& target, IkResult& result, const Eigen::VectorXd* q_seed) {
  // Allocation-free once `result` has held a solution of this solver: every temporary lives in
  // a member sized at construction, the solutions are written over result's own, and the ordering
  // below sorts and partitions in place. Only the messages of failures allocate.
  const CpuDeadline deadline(options_.max_time_s);  // +inf without a cap
  reset(result);
  const Eigen::Isometry3d& T = target.T_root_tip;
  if (!T.matrix().allFinite()) return set_invalid(result, "IK target: the pose is not finite");
  double orthonormality = 0.0;
  if (std::string problem = detail::target_rotation_problem(T.linear(), orthonormality);
      !problem.empty()) {
    return set_invalid(result, std::move(problem));
  }
  Eigen::Matrix<double, 6, 1> weights = target.weights;
  if (target.position_only) weights.tail<3>().setZero();
  if (!weights.allFinite() || weights.minCoeff() < 0.0 || weights.maxCoeff() <= 0.0) {
    return set_invalid(result,
                       fmt::format("IK target: expected finite weights >= 0, not all 0, got [{}]",
                                   fmt::join(weights.data(), weights.data() + 6, ", ")));
  }
  if (q_seed) {
    if (q_seed->size() != model_.dof()) {
      result.solutions.clear();
      throw Error(
          fmt::format("NumericIk::solve: expected a seed of {} joint values for model "
                      "'{}', got {}",
                      model_.dof(), model_.name(), q_seed->size()));
    }
    for (int i = 0; i < model_.dof(); ++i) {
      if (!std::isfinite((*q_seed)[i])) {
        return set_invalid(
            result, fmt::format("IK seed: joint '{}' value {} is not a finite number",
                                model_.joints()[static_cast<size_t>(model_.dof_joint(i))].name,
                                (*q_seed)[i]));
      }
    }
  }
  q_base_ = q_seed ? *q_seed : default_seed_;
  const int n = chain_.variables();
  for (int v = 0; v < n; ++v) x_seed_[v] = q_base_[chain_.dofs()[static_cast<size_t>(v)]];

  kernel_->set_target(LmTarget{T.linear(), T.translation(), weights});

  // Reach test: with every position axis weighted, a target beyond the reach sphere is out. The
  // radius is a floating-point sum of link lengths: beyond it by less than its rounding (1e-12
  // relative, which passes the absolute tolerance for chains longer than 1e6 m) is not out.
  if (weights.head<3>().minCoeff() > 0.0) {
    const double distance = (T.translation() - chain_.reach_centre()).stableNorm();
    const double outside = distance - chain_.reach_radius();
    if (outside > std::max(options_.position_tolerance, 1e-12 * chain_.reach_radius())) {
      x_ = x_seed_;
      const LmReport report = kernel_->run(
          x_, std::min(options_.max_attempt_iterations, options_.max_iterations), deadline);
      result.status = IkStatus::unreachable;
      result.distance_outside = outside;
      result.iterations = report.iterations;
      result.solutions.resize(1);
      make_solution(x_, T, weights, result.solutions.front());
      result.message = fmt::format(
          "the target lies {:.6g} m from the first joint, {:.6g} m beyond the chain's reach of "
          "{:.6g} m; the solution is the closest approach found",
          distance, outside, chain_.reach_radius());
      return;
    }
  }

  Xoshiro256 rng(options_.rng_seed);
  int found = 0;  // distinct solutions so far: the first columns of found_
  // The seed within the bounds, until an attempt ends with a lower (not NaN) cost.
  best_x_ = x_seed_.cwiseMax(chain_.lower()).cwiseMin(chain_.upper());
  double best_cost = kInf;
  int iterations = 0, restarts = 0;
  bool timed_out = false;
  for (int attempt = 0;; ++attempt) {
    if (attempt == 0) {
      x_ = x_seed_;
    } else {
      for (int v = 0; v < n; ++v) x_[v] = rng.uniform(sample_lo_[v], sample_hi_[v]);
    }
    const int budget =
        std::min(options_.max_attempt_iterations, options_.max_iterations - iterations);
    const LmReport report = kernel_->run(x_, budget, deadline);
    iterations += report.iterations;
    timed_out = report.timed_out;
    if (report.success) {
      for (int v = 0; v < n; ++v) {
        if (chain_.wraps(v)) x_[v] = wrap_angle(x_[v]);
      }
      bool distinct = true;
      for (int k = 0; k < found; ++k) {
        distinct = distinct && variable_distance(x_, found_.col(k)) > options_.distinct_distance;
      }
      if (distinct) {
        if (found == found_.cols()) {  // only all_solutions beyond kMaxPool: grow the pool
          const Eigen::Index cols =
              std::min<Eigen::Index>(2 * found_.cols(), options_.max_solutions);
          found_.conservativeResize(Eigen::NoChange, cols);
          found_distance_.resize(static_cast<size_t>(cols));
          order_.resize(static_cast<size_t>(cols));
        }
        found_.col(found++) = x_;
      }
      if (!options_.all_solutions || found >= options_.max_solutions) break;
    } else if (found == 0 && report.cost < best_cost) {
      best_cost = report.cost;
      best_x_ = x_;
    }
    if (iterations >= options_.max_iterations || restarts >= options_.max_restarts) break;
    if (timed_out || deadline.passed()) {
      timed_out = true;
      break;
    }
    ++restarts;
  }
  result.iterations = iterations;
  result.restarts = restarts;

  if (found == 0) {
    result.status = IkStatus::not_converged;
    result.solutions.resize(1);
    make_solution(best_x_, T, weights, result.solutions.front());
    const auto& s = result.solutions.front();
    result.message = fmt::format(
        "no solution within {:.3g} m and {:.3g} rad after {} iterations and {} restarts{}; "
        "best approach: position error {:.3g} m, orientation error {:.3g} rad",
        options_.position_tolerance, options_.orientation_tolerance, iterations, restarts,
        timed_out ? fmt::format(" (stopped by the {:.3g} s time cap)", options_.max_time_s) : "",
        s.position_error, s.orientation_error);
    return;
  }
  // Closest to the seed first (distance over the chain variables, wrapped joints modulo 2 pi):
  // a stable insertion sort of indices (found is at most max_solutions; no buffer to allocate,
  // unlike std::stable_sort), in the order std::stable_sort gives.
  for (size_t k = 0; k < static_cast<size_t>(found); ++k) {
    const double distance = variable_distance(found_.col(static_cast<Eigen::Index>(k)), x_seed_);
    found_distance_[k] = distance;
    size_t j = k;
    for (; j > 0 && distance < found_distance_[static_cast<size_t>(order_[j - 1])]; --j) {
      order_[j] = order_[j - 1];
    }
    order_[j] = static_cast<int>(k);
  }
  result.solutions.resize(static_cast<size_t>(found));
  for (size_t k = 0; k < static_cast<size_t>(found); ++k) {
    make_solution(found_.col(order_[k]), T, weights, result.solutions[k]);
  }
  // Solutions within the limits and tolerances first, each group in its order: a stable
  // partition by rotations (swaps of the solutions, no buffer, unlike std::stable_partition).
  auto accepted = [&](const IkSolution& s) {
    return s.valid && s.position_error <= options_.position_tolerance &&
           s.orientation_error <= options_.orientation_tolerance;
  };
  auto begin = result.solutions.begin();
  auto next = begin;  // end of the accepted group
  for (auto it = begin; it != result.solutions.end(); ++it) {
    if (!accepted(*it)) continue;
    if (it != next) std::rotate(next, it, it + 1);
    ++next;
  }
  const auto& first = result.solutions.front();
  const bool ok = accepted(first);
  result.status = ok ? IkStatus::solved : IkStatus::not_converged;
  if (!ok) result.message = "the solver's solution misses the tolerance when checked with FK";
}

}  // namespace armkin
