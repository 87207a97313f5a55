// Levenberg-Marquardt on the chain variables with the joint limits inside the step: an active set
// (a variable at a bound whose descent direction leaves the box is held there) and a reduced
// re-solve when the step would cross a bound. Fused FK + Jacobian of the flattened chain.
#include "numeric_lm.hpp"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "../detail/axis_rotation.hpp"
#include "../detail/sincos.hpp"

namespace armkin {

namespace {

// Damping: lambda starts at kTau * max diag(J^T J) and follows Nielsen's rule on accepted steps
// (shrinking at most by kDown per step), doubling growth on rejected ones. Tuned on the six arms of
// bench/ik_eval.cpp (docs/ik.md).
constexpr double kTau = 0.1;
constexpr double kDown = 0.1;
constexpr double kLambdaMax = 1e12;
// An attempt is abandoned (and the solver restarts) when its cost did not fall below kStallRatio
// times its value kStallWindow iterations earlier, unless it already meets the success tolerances.
constexpr int kStallWindow = 5;
constexpr double kStallRatio = 0.8;
constexpr int kClockEvery = 32;

/// Solves A x = b in place (b becomes x) for symmetric positive definite A by A = L D L^T, L unit
/// lower triangular: no square root, so that the chain of dependent operations from one column
/// to the next is one division and a product (the Cholesky factor's also takes a square root).
/// Reads A's lower triangle; on return it holds L below the diagonal, 1 / D on the diagonal and
/// L D above it (scratch). Returns false when A is not positive definite.
template <int N, typename Mat, typename Vec>
bool ldlt_solve(Mat& A, Vec& b, int n_runtime) {
  const int n = N == Eigen::Dynamic ? n_runtime : N;
  for (int j = 0; j < n; ++j) {
    double d = A(j, j);
#pragma GCC unroll 8
    for (int k = 0; k < j; ++k) d -= A(j, k) * A(k, j);  // L(j, k) * (L D)(j, k)
    if (!(d > 0.0)) return false;
    const double inv = 1.0 / d;
    A(j, j) = inv;
#pragma GCC unroll 8
    for (int i = j + 1; i < n; ++i) {
      double w = A(i, j);
#pragma GCC unroll 8
      for (int k = 0; k < j; ++k) w -= A(i, k) * A(k, j);
      A(j, i) = w;        // (L D)(i, j)
      A(i, j) = w * inv;  // L(i, j)
    }
  }
#pragma GCC unroll 8
  for (int i = 0; i < n; ++i) {
    double s = b[i];
#pragma GCC unroll 8
    for (int k = 0; k < i; ++k) s -= A(i, k) * b[k];
    b[i] = s;
  }
#pragma GCC unroll 8
  for (int i = n - 1; i >= 0; --i) {
    double s = b[i] * A(i, i);
#pragma GCC unroll 8
    for (int k = i + 1; k < n; ++k) s -= A(k, i) * b[k];
    b[i] = s;
  }
  return true;
}

template <int N>
class LmKernel final : public NumericIkKernel {
  using VecN = Eigen::Matrix<double, N, 1>;
  using MatN = Eigen::Matrix<double, N, N>;
  using Jac = Eigen::Matrix<double, 6, N>;
  using Vec6 = Eigen::Matrix<double, 6, 1>;

  /// A link in the kernel's compact form.
  struct KLink {
    Eigen::Matrix3d R_prev_joint;
    Eigen::Vector3d p_prev_joint;
    Eigen::Vector3d axis;
    double gain, offset, axis_sign;
    int variable;
    int axis_index, col_a, col_b;  // the unit axis and the two columns its rotation mixes
    bool rotation_is_identity, prismatic;
  };

  struct Eval {
    Jac Jw;  // weighted Jacobian of the residual
    Vec6 r;  // weighted residual
    double cost = 0.0;
    double position_error = 0.0;
    double orientation_error = 0.0;
  };

 public:
  LmKernel(const SerialChain& chain, const LmTolerances& tolerances)
      : n_(chain.variables()),
        m_(static_cast<int>(chain.links().size())),
        tol_(tolerances),
        R_last_tip_(chain.T_last_tip().linear()),
        p_last_tip_(chain.T_last_tip().translation()),
        tip_rotation_identity_(chain.T_last_tip().linear() == Eigen::Matrix3d::Identity()),
        lower_(chain.lower()),
        upper_(chain.upper()),
        z_(static_cast<size_t>(m_)),
        p_(static_cast<size_t>(m_)),
        values_(static_cast<size_t>(m_)),
        sin_(static_cast<size_t>(m_)),
        cos_(static_cast<size_t>(m_)),
        x_(n_),
        x_new_(n_),
        g_(n_),
        dx_(n_),
        d_(n_),
        H_(n_, n_),
        A_(n_, n_),
        fixed_(n_) {
    for (Eval* e : {&cur_, &trial_}) e->Jw.resize(6, n_);
    for (const auto& link : chain.links()) {
      KLink k{link.R_prev_joint,
              link.p_prev_joint,
              link.axis,
              link.gain,
              link.offset,
              link.axis_sign,
              link.variable,
              link.axis_index,
              0,
              0,
              link.rotation_is_identity,
              link.prismatic};
      if (k.axis_index >= 0) {
        k.col_a = (k.axis_index + 1) % 3;
        k.col_b = (k.axis_index + 2) % 3;
      }
      links_.push_back(k);
    }
  }

  void set_target(const LmTarget& target) override {
    target_ = target;
    const auto& w = target.weights;
    isotropic_ = w[0] == w[1] && w[1] == w[2] && w[3] == w[4] && w[4] == w[5];
    use_orientation_ = w.tail<3>().maxCoeff() > 0.0;
  }

  LmReport run(Eigen::Ref<Eigen::VectorXd> x, int max_iterations,
               const CpuDeadline& deadline) override {
    for (int i = 0; i < dim(); ++i) x_[i] = std::clamp(x[i], lower_[i], upper_[i]);
    Eval* cur = &cur_;
    Eval* trial = &trial_;
    evaluate(x_, *cur);
    LmReport report;
    int it = 1;
    double lambda = -1.0, nu = 2.0;
    double checkpoint_cost = cur->cost;
    int checkpoint_it = it;
    bool fresh = true;  // the normal equations need rebuilding at the current point
    while (!converged(*cur) && it < max_iterations) {
      if (it % kClockEvery == 0 && deadline.passed()) {
        report.timed_out = true;
        break;
      }
      const bool good = within_success(*cur);
      if (fresh) normal_equations(*cur);
      fresh = false;
      if (lambda < 0.0) lambda = kTau * std::max(H_.diagonal().maxCoeff(), 1e-12);
      double predicted = 0.0;
      if (!bounded_step(*cur, lambda, predicted)) {
        lambda *= nu;
        nu *= 2.0;
        if (!(lambda <= kLambdaMax)) break;  // also a NaN lambda (a non-finite model)
        continue;
      }
      if (dx_.cwiseAbs().maxCoeff() == 0.0) break;  // held at the bounds: nowhere to go
      evaluate(x_new_, *trial);
      ++it;
      const double actual = cur->cost - trial->cost;
      if (actual > 0.0) {
        std::swap(cur, trial);
        x_ = x_new_;
        fresh = true;
        if (predicted > 0.0) {
          const double t = 2.0 * actual / predicted - 1.0;
          lambda *= std::max(kDown, 1.0 - t * t * t);
        }
        nu = 2.0;
      } else if (good) {
        break;  // within tolerance and no longer improving: done
      } else {
        lambda *= nu;
        nu *= 2.0;
        if (!(lambda <= kLambdaMax)) break;  // also a NaN lambda (a non-finite model)
      }
      if (it - checkpoint_it >= kStallWindow) {
        if (!within_success(*cur) && cur->cost > kStallRatio * checkpoint_cost) break;
        checkpoint_cost = cur->cost;
        checkpoint_it = it;
      }
    }
    x = x_;
    report.iterations = it;
    report.success = within_success(*cur);
    report.cost = cur->cost;
    report.position_error = cur->position_error;
    report.orientation_error = cur->orientation_error;
    return report;
  }

 private:
  /// g = Jw^T r and the lower triangle of H = Jw^T Jw.
  void normal_equations(const Eval& e) {
    const int n = dim();
    for (int i = 0; i < n; ++i) {
      g_[i] = e.Jw.col(i).dot(e.r);
      for (int j = 0; j <= i; ++j) H_(i, j) = e.Jw.col(i).dot(e.Jw.col(j));
    }
  }

  bool within_success(const Eval& e) const {
    return e.position_error <= tol_.position && e.orientation_error <= tol_.orientation;
  }
  bool converged(const Eval& e) const {
    return e.position_error <= tol_.convergence && e.orientation_error <= tol_.convergence;
  }

  /// The damped step from x_ into x_new_ (within the bounds) and the cost reduction the
  /// Gauss-Newton model predicts for it. False when the damped matrix is not positive definite.
  bool bounded_step(const Eval& cur, double lambda, double& predicted) {
    const int n = dim();
    bool any_fixed = false;
    for (int i = 0; i < n; ++i) {
      fixed_[i] = (x_[i] <= lower_[i] && g_[i] > 0.0) || (x_[i] >= upper_[i] && g_[i] < 0.0);
      any_fixed |= fixed_[i] != 0;
      d_[i] = 0.0;
    }
    for (int pass = 0; pass <= n; ++pass) {
      // A = H + lambda I over the free variables; a fixed variable i moves by d_i exactly.
      for (int i = 0; i < n; ++i) {
        dx_[i] = -g_[i];
        for (int j = 0; j <= i; ++j) A_(i, j) = H_(i, j);
        A_(i, i) += lambda;
      }
      if (any_fixed) {
        for (int i = 0; i < n; ++i) {
          if (!fixed_[i]) continue;
          for (int j = 0; j < n; ++j) {
            double& a = j <= i ? A_(i, j) : A_(j, i);
            if (j != i && !fixed_[j]) dx_[j] -= a * d_[i];
            a = 0.0;
          }
          A_(i, i) = 1.0;
          dx_[i] = d_[i];
        }
      }
      if (!ldlt_solve<N>(A_, dx_, n)) return false;
      bool hit = false;
      for (int i = 0; i < n; ++i) {
        if (fixed_[i]) continue;
        const double to = x_[i] + dx_[i];
        if (to < lower_[i] || to > upper_[i]) {
          fixed_[i] = 1;
          d_[i] = (to < lower_[i] ? lower_[i] : upper_[i]) - x_[i];
          hit = true;
        }
      }
      if (!hit) break;
      any_fixed = true;
    }
    for (int i = 0; i < n; ++i) x_new_[i] = std::clamp(x_[i] + dx_[i], lower_[i], upper_[i]);
    dx_ = x_new_ - x_;
    const Vec6 Jd = cur.Jw.lazyProduct(dx_);
    predicted = -(g_.dot(dx_) + 0.5 * Jd.squaredNorm());
    return true;
  }

  /// Fused FK + Jacobian of the tip and the weighted residual at x.
  void evaluate(const VecN& x, Eval& e) {
    for (int k = 0; k < m_; ++k) {
      const auto& link = links_[static_cast<size_t>(k)];
      values_[static_cast<size_t>(k)] = link.gain * x[link.variable] + link.offset;
    }
    detail::sincos_batch(values_.data(), sin_.data(), cos_.data(), m_);
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int k = 0; k < m_; ++k) {
      const auto& link = links_[static_cast<size_t>(k)];
      const size_t ks = static_cast<size_t>(k);
      p.noalias() += R * link.p_prev_joint;
      if (!link.rotation_is_identity) R = R * link.R_prev_joint;
      const Eigen::Vector3d z = link.axis_index >= 0
                                    ? Eigen::Vector3d(link.axis_sign * R.col(link.axis_index))
                                    : Eigen::Vector3d(R * link.axis);
      z_[ks] = link.gain * z;
      if (link.prismatic) {
        p += values_[ks] * z;
        continue;
      }
      p_[ks] = p;
      const double s = sin_[ks], c = cos_[ks];
      if (link.axis_index >= 0) {
        const int a = link.col_a, b = link.col_b;
        const double ss = link.axis_sign * s;
        const Eigen::Vector3d col_a = R.col(a);
        R.col(a) = c * col_a + ss * R.col(b);
        R.col(b) = c * R.col(b) - ss * col_a;
      } else {
        R = R * detail::axis_rotation(link.axis, s, c);
      }
    }
    const Eigen::Vector3d p_tip = p + R * p_last_tip_;
    if (!tip_rotation_identity_) R = R * R_last_tip_;

    Jac& J = e.Jw;
    J.setZero();
    for (int k = 0; k < m_; ++k) {
      const auto& link = links_[static_cast<size_t>(k)];
      const size_t ks = static_cast<size_t>(k);
      if (link.prismatic) {
        J.col(link.variable).template head<3>() += z_[ks];
      } else {
        J.col(link.variable).template head<3>() += z_[ks].cross(p_tip - p_[ks]);
        J.col(link.variable).template tail<3>() += z_[ks];
      }
    }

    Eigen::Vector3d ep = p_tip - target_.p_root_target;
    Eigen::Vector3d eo = Eigen::Vector3d::Zero();
    if (use_orientation_) eo = rotation_log(R * target_.R_root_target.transpose());
    if (!isotropic_) {
      // Residual along the target axes: rotate the rows of the Jacobian alike.
      const Eigen::Matrix3d Rt = target_.R_root_target.transpose();
      ep = Rt * ep;
      eo = Rt * eo;
      for (int c = 0; c < dim(); ++c) {
        J.col(c).template head<3>() = Rt * J.col(c).template head<3>();
        J.col(c).template tail<3>() = Rt * J.col(c).template tail<3>();
      }
    }
    const auto& w = target_.weights;
    double pos2 = 0.0, ori2 = 0.0;
    for (int i = 0; i < 3; ++i) {
      e.r[i] = w[i] * ep[i];
      e.r[i + 3] = w[i + 3] * eo[i];
      if (w[i] > 0.0) pos2 += ep[i] * ep[i];
      if (w[i + 3] > 0.0) ori2 += eo[i] * eo[i];
      J.row(i) *= w[i];
      J.row(i + 3) *= w[i + 3];
    }
    e.cost = 0.5 * e.r.squaredNorm();
    e.position_error = std::sqrt(pos2);
    e.orientation_error = std::sqrt(ori2);
  }

  /// The number of variables, a compile-time constant for fixed N.
  int dim() const { return N == Eigen::Dynamic ? n_ : N; }

  std::vector<KLink> links_;
  int n_, m_;
  LmTolerances tol_;
  Eigen::Matrix3d R_last_tip_;
  Eigen::Vector3d p_last_tip_;
  bool tip_rotation_identity_;
  VecN lower_, upper_;
  LmTarget target_;
  bool isotropic_ = true;
  bool use_orientation_ = true;

  std::vector<Eigen::Vector3d> z_, p_;
  std::vector<double> values_, sin_, cos_;
  VecN x_, x_new_, g_, dx_, d_;
  MatN H_, A_;
  Eigen::Matrix<int, N, 1> fixed_;
  Eval cur_, trial_;
};

double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

double thread_cpu_seconds() {
#if defined(CLOCK_THREAD_CPUTIME_ID)
  timespec ts{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) == 0) {
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
#endif
  return wall_seconds();
}

CpuDeadline::CpuDeadline(double budget_s)
    : budget_s_(budget_s), wall_start_s_(wall_seconds()), cpu_start_s_(thread_cpu_seconds()) {}

bool CpuDeadline::passed() const {
  if (wall_seconds() - wall_start_s_ < budget_s_) return false;  // CPU time <= wall time
  return thread_cpu_seconds() - cpu_start_s_ >= budget_s_;
}

Eigen::Vector3d rotation_log(const Eigen::Matrix3d& R) {
  const Eigen::Vector3d v(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));  // 2 sin(t) a
  const double two_sin = v.norm();
  const double two_cos = R.trace() - 1.0;
  const double theta = std::atan2(two_sin, two_cos);
  if (two_cos > -1.98) return (two_sin > 0.0 ? theta / two_sin : 0.5) * v;
  // Near pi the antisymmetric part vanishes: take the axis from the symmetric part,
  // (R + R^T) / 2 = cos(t) I + (1 - cos(t)) a a^T, and its sign from v.
  const double c = 0.5 * two_cos;
  Eigen::Matrix3d aa = 0.5 * (R + R.transpose());
  aa.diagonal().array() -= c;
  aa /= (1.0 - c);
  Eigen::Index i = 0;
  aa.diagonal().maxCoeff(&i);
  Eigen::Vector3d a = aa.col(i) / std::sqrt(std::max(aa(i, i), 1e-300));
  if (a.dot(v) < 0.0) a = -a;
  return theta * a.normalized();
}

std::unique_ptr<NumericIkKernel> make_numeric_ik_kernel(const SerialChain& chain,
                                                        const LmTolerances& tolerances) {
  switch (chain.variables()) {
    case 6:
      return std::make_unique<LmKernel<6>>(chain, tolerances);
    case 7:
      return std::make_unique<LmKernel<7>>(chain, tolerances);
    default:
      return std::make_unique<LmKernel<Eigen::Dynamic>>(chain, tolerances);
  }
}

}  // namespace armkin
