#pragma once
// Time simulation: forward dynamics integrated at a fixed step under joint torques given by a
// law (a function of time and state, samples from a CSV, or a controller tracking a joint
// trajectory), with the joint limits as stops.
#include <Eigen/Core>
#include <functional>
#include <string_view>
#include <vector>

#include "armkin/model.hpp"

namespace armkin {

/// Values sampled at strictly increasing times, read back by linear interpolation and held
/// constant before the first and after the last sample.
class SampledSignal {
 public:
  /// Throws Error (naming `what` and the sample) unless the times increase strictly, every value
  /// has the same size and everything is finite.
  SampledSignal(std::vector<double> t_s, std::vector<Eigen::VectorXd> values,
                std::string_view what = "samples");
  /// The interpolated value at time t (s).
  Eigen::VectorXd value(double t) const;
  /// The slope of the interpolation at t (units per second; zero outside the samples).
  Eigen::VectorXd slope(double t) const;
  int width() const { return static_cast<int>(values_.front().size()); }
  double start() const { return t_.front(); }
  double end() const { return t_.back(); }

 private:
  size_t segment(double t) const;
  std::vector<double> t_;
  std::vector<Eigen::VectorXd> values_;
};

/// Joint torques (N m, N) at time t (s) and state (q, qd), written into tau (dof entries).
using TorqueLaw = std::function<void(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                     Eigen::VectorXd& tau)>;

/// No torque: the arm falls (or drifts) freely.
TorqueLaw zero_torque();

/// Torques read from samples of dof columns (linear between samples, held outside).
TorqueLaw sampled_torque(const Model& model, SampledSignal torques);

/// How a tracking controller computes its torque from the errors e = q_ref - q, de = qd_ref - qd.
enum class Controller {
  pd_gravity,      ///< tau = kp e + kd de + g(q)
  computed_torque  ///< tau = M(q) (qdd_ref + kp e + kd de) + C(q, qd) qd + g(q)
};

/// A controller tracking the joint trajectory `reference` (dof columns: q in rad, m) with gains
/// kp (1/s^2 for computed torque, N m/rad for PD) and kd (1/s, N m s/rad). The reference is
/// linear between samples: qd_ref is its slope, qdd_ref zero. Not thread-safe (owns a workspace);
/// `model` must outlive the law.
TorqueLaw tracking_controller(const Model& model, SampledSignal reference, Controller kind,
                              double kp, double kd);

enum class Integrator {
  semi_implicit_euler,  ///< qd += dt qdd(q, qd); q += dt qd (symplectic, first order)
  rk4                   ///< classical fourth-order Runge-Kutta on (q, qd)
};

struct SimulationOptions {
  double dt_s = 1e-3;       ///< fixed step, s (> 0)
  double duration_s = 1.0;  ///< simulated time, s (>= 0)
  Integrator integrator = Integrator::rk4;
  double damping = 0.0;     ///< viscous friction on every joint, N m s/rad (N s/m), >= 0
  bool joint_stops = true;  ///< limits as inelastic stops: the value is held at the limit and
                            ///< the speed into the stop set to zero after each step
  Eigen::Vector3d gravity_root{0.0, 0.0, -9.81};  ///< m/s^2, root frame
  /// A constant wrench the environment applies to the tool, [f; n] (N, N m about the tool
  /// origin, root axes), as DynamicsData::wrench_tool_root. Zero by default.
  Eigen::Matrix<double, 6, 1> wrench_tool_root = Eigen::Matrix<double, 6, 1>::Zero();
};

/// One logged instant: the state, the torque applied and the acceleration it gave.
struct SimulationSample {
  double t_s = 0.0;
  Eigen::VectorXd q, qd, qdd, tau;  ///< rad, m; /s; /s^2; N m, N (the law's, before damping)
};

/// Integrates from (q0, qd0) for options.duration_s, calling on_sample at t = 0 and after every
/// step (duration / dt steps, rounded to the nearest). Throws Error on bad input (sizes,
/// non-finite values, dt <= 0), when the law returns a non-finite torque, or when the state
/// stops being finite (an unstable step).
void simulate(const Model& model, const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0,
              const TorqueLaw& torque, const SimulationOptions& options,
              const std::function<void(const SimulationSample&)>& on_sample);

}  // namespace armkin
