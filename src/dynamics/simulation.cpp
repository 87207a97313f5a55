#include "armkin/dynamics/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "armkin/dynamics/algorithms.hpp"
#include "armkin/error.hpp"
#include "armkin/kinematics.hpp"

namespace armkin {

SampledSignal::SampledSignal(std::vector<double> t_s, std::vector<Eigen::VectorXd> values,
                             std::string_view what)
    : t_(std::move(t_s)), values_(std::move(values)) {
  if (t_.empty() || t_.size() != values_.size()) {
    throw Error(
        fmt::format("{}: expected at least one sample with one time each, got {} times "
                    "and {} values",
                    what, t_.size(), values_.size()));
  }
  for (size_t i = 0; i < t_.size(); ++i) {
    if (!std::isfinite(t_[i]) || !values_[i].allFinite()) {
      throw Error(fmt::format("{}: sample {} (t = {} s) is not finite", what, i + 1, t_[i]));
    }
    if (values_[i].size() != values_[0].size()) {
      throw Error(fmt::format("{}: sample {} has {} values, expected {} as the first", what, i + 1,
                              values_[i].size(), values_[0].size()));
    }
    if (i > 0 && !(t_[i] > t_[i - 1])) {
      throw Error(
          fmt::format("{}: sample {} at t = {} s does not follow t = {} s: expected "
                      "increasing times",
                      what, i + 1, t_[i], t_[i - 1]));
    }
  }
}

size_t SampledSignal::segment(double t) const {
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  const auto k = static_cast<size_t>(it - t_.begin());
  return std::clamp<size_t>(k, 1, t_.size() - 1) - 1;
}

Eigen::VectorXd SampledSignal::value(double t) const {
  if (t_.size() == 1 || t <= t_.front()) return values_.front();
  if (t >= t_.back()) return values_.back();
  const size_t k = segment(t);
  const double u = (t - t_[k]) / (t_[k + 1] - t_[k]);
  return (1.0 - u) * values_[k] + u * values_[k + 1];
}

Eigen::VectorXd SampledSignal::slope(double t) const {
  if (t_.size() == 1 || t < t_.front() || t > t_.back()) {
    return Eigen::VectorXd::Zero(values_.front().size());
  }
  const size_t k = segment(t);
  return (values_[k + 1] - values_[k]) / (t_[k + 1] - t_[k]);
}

TorqueLaw zero_torque() {
  return [](double, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::VectorXd& tau) {
    tau.setZero();
  };
}

namespace {

void check_width(const Model& model, const SampledSignal& signal, const char* what) {
  if (signal.width() != model.dof()) {
    throw Error(fmt::format("{}: expected {} columns (one per joint of model '{}'), got {}", what,
                            model.dof(), model.name(), signal.width()));
  }
}

}  // namespace

TorqueLaw sampled_torque(const Model& model, SampledSignal torques) {
  check_width(model, torques, "torque samples");
  return [torques = std::move(torques)](double t, const Eigen::VectorXd&, const Eigen::VectorXd&,
                                        Eigen::VectorXd& tau) { tau = torques.value(t); };
}

TorqueLaw tracking_controller(const Model& model, SampledSignal reference, Controller kind,
                              double kp, double kd) {
  check_width(model, reference, "reference trajectory");
  if (!std::isfinite(kp) || !std::isfinite(kd) || kp < 0 || kd < 0) {
    throw Error(
        fmt::format("tracking controller: gains kp = {}, kd = {}: expected finite values "
                    ">= 0",
                    kp, kd));
  }
  auto data = std::make_shared<DynamicsData>(model);
  return [&model, data, reference = std::move(reference), kind, kp, kd](
             double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::VectorXd& tau) {
    const Eigen::VectorXd command = kp * (reference.value(t) - q) + kd * (reference.slope(t) - qd);
    if (kind == Controller::pd_gravity) {
      tau = command + gravity_torques(model, *data, q);
    } else {
      // M (qdd_ref + command) + C qd + g: inverse dynamics at the commanded acceleration.
      tau = inverse_dynamics(model, *data, q, qd, command);
    }
  };
}

namespace {

struct State {
  Eigen::VectorXd q, qd;
};

/// The error of a step that lost the state (an explicit step too long for the arm's stiffness or
/// damping: a light wrist joint with much damping).
Error diverged(double t_s, double dt_s) {
  return Error(fmt::format(
      "simulation: the state is no longer finite at t = {} s: expected a smaller step than {} s "
      "(or less damping)",
      t_s, dt_s));
}

/// With stops, each joint must start within its limits (else the first step would move it there
/// at once); the message offers the in-limit +-2 pi copy of a revolute value when there is one.
void check_start_within_stops(const Model& model, const Eigen::VectorXd& q0) {
  const Eigen::VectorXd lower = model.lower_limits(), upper = model.upper_limits();
  for (Eigen::Index i = 0; i < q0.size(); ++i) {
    if (q0[i] >= lower[i] && q0[i] <= upper[i]) continue;
    const Joint& joint =
        model.joints()[static_cast<std::size_t>(model.dof_joint(static_cast<int>(i)))];
    std::string copy;
    if (joint.type != JointType::prismatic) {
      for (double turns : {-2.0, -1.0, 1.0, 2.0}) {
        const double c = q0[i] + turns * 2.0 * std::numbers::pi;
        if (c >= lower[i] && c <= upper[i]) {
          copy = fmt::format(" ({:.6g} rad is the same angle within them)", c);
          break;
        }
      }
    }
    throw Error(fmt::format(
        "simulation: initial q: joint '{}' = {:.6g} {} lies outside its limits [{:.6g}, {:.6g}]{}: "
        "expected a start within the limits, which are stops (or joint stops off)",
        joint.name, q0[i], joint.type == JointType::prismatic ? "m" : "rad", lower[i], upper[i],
        copy));
  }
}

class Stepper {
 public:
  Stepper(const Model& model, const TorqueLaw& law, const SimulationOptions& options)
      : model_(model), law_(law), options_(options), data_(model), tau_(model.dof()) {
    data_.gravity_root = options.gravity_root;
    data_.wrench_tool_root = options.wrench_tool_root;
  }

  /// qdd at (t, q, qd); the law's torque is left in tau().
  const Eigen::VectorXd& acceleration(double t, const Eigen::VectorXd& q,
                                      const Eigen::VectorXd& qd) {
    if (!q.allFinite() || !qd.allFinite()) throw diverged(t, options_.dt_s);
    law_(t, q, qd, tau_);
    if (tau_.size() != model_.dof() || !tau_.allFinite()) {
      throw Error(
          fmt::format("simulation at t = {} s: the torque law gave {} values{}, expected "
                      "{} finite torques",
                      t, tau_.size(), tau_.allFinite() ? "" : " (not finite)", model_.dof()));
    }
    return forward_dynamics(model_, data_, q, qd, tau_ - options_.damping * qd);
  }
  const Eigen::VectorXd& tau() const { return tau_; }

  void step(double t, State& s) {
    const double h = options_.dt_s;
    if (options_.integrator == Integrator::semi_implicit_euler) {
      s.qd += h * acceleration(t, s.q, s.qd);
      s.q += h * s.qd;
      return;
    }
    const State s0 = s;
    const Eigen::VectorXd k1v = s0.qd, k1a = acceleration(t, s0.q, s0.qd);
    const Eigen::VectorXd q2 = s0.q + 0.5 * h * k1v, k2v = s0.qd + 0.5 * h * k1a;
    const Eigen::VectorXd k2a = acceleration(t + 0.5 * h, q2, k2v);
    const Eigen::VectorXd q3 = s0.q + 0.5 * h * k2v, k3v = s0.qd + 0.5 * h * k2a;
    const Eigen::VectorXd k3a = acceleration(t + 0.5 * h, q3, k3v);
    const Eigen::VectorXd q4 = s0.q + h * k3v, k4v = s0.qd + h * k3a;
    const Eigen::VectorXd k4a = acceleration(t + h, q4, k4v);
    s.q = s0.q + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    s.qd = s0.qd + h / 6.0 * (k1a + 2 * k2a + 2 * k3a + k4a);
  }

 private:
  const Model& model_;
  const TorqueLaw& law_;
  const SimulationOptions& options_;
  DynamicsData data_;
  Eigen::VectorXd tau_;
};

}  // namespace

void simulate(const Model& model, const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0,
              const TorqueLaw& torque, const SimulationOptions& options,
              const std::function<void(const SimulationSample&)>& on_sample) {
  check_configuration(model, q0, "simulation: initial q");
  check_configuration(model, qd0, "simulation: initial qd");
  if (options.joint_stops) check_start_within_stops(model, q0);
  if (!(options.dt_s > 0) || !std::isfinite(options.dt_s) || !(options.duration_s >= 0) ||
      !std::isfinite(options.duration_s)) {
    throw Error(
        fmt::format("simulation: step {} s and duration {} s: expected a finite step > 0 "
                    "and a finite duration >= 0",
                    options.dt_s, options.duration_s));
  }
  if (!(options.damping >= 0) || !std::isfinite(options.damping) ||
      !options.gravity_root.allFinite() || !options.wrench_tool_root.allFinite()) {
    throw Error(
        fmt::format("simulation: damping {}: expected a finite value >= 0 (and a finite "
                    "gravity and tool wrench)",
                    options.damping));
  }
  const double steps_real = std::round(options.duration_s / options.dt_s);
  if (steps_real > 1e9) {
    throw Error(fmt::format("simulation: {} steps of {} s: expected at most 1e9 steps", steps_real,
                            options.dt_s));
  }
  const auto steps = static_cast<long>(steps_real);
  const Eigen::VectorXd lower = model.lower_limits(), upper = model.upper_limits();
  Stepper stepper(model, torque, options);
  State s{q0, qd0};
  SimulationSample sample;
  for (long k = 0;; ++k) {
    sample.t_s = static_cast<double>(k) * options.dt_s;
    sample.q = s.q;
    sample.qd = s.qd;
    sample.qdd = stepper.acceleration(sample.t_s, s.q, s.qd);
    sample.tau = stepper.tau();
    on_sample(sample);
    if (k == steps) break;
    stepper.step(sample.t_s, s);
    if (options.joint_stops) {
      for (Eigen::Index i = 0; i < s.q.size(); ++i) {
        if (s.q[i] <= lower[i]) {
          s.q[i] = lower[i];
          s.qd[i] = std::max(s.qd[i], 0.0);
        } else if (s.q[i] >= upper[i]) {
          s.q[i] = upper[i];
          s.qd[i] = std::min(s.qd[i], 0.0);
        }
      }
    }
    if (!s.q.allFinite() || !s.qd.allFinite())
      throw diverged(sample.t_s + options.dt_s, options.dt_s);
  }
}

}  // namespace armkin
