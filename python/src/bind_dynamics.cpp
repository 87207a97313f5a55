// Dynamics on armkin.Robot: inverse and forward dynamics, gravity and Coriolis torques, the mass
// matrix (each for one state or batched over (N, dof) rows), the link masses, and a simulation.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <string>

#include "armkin/dynamics/algorithms.hpp"
#include "armkin/dynamics/payload.hpp"
#include "armkin/dynamics/simulation.hpp"
#include "arrays.hpp"
#include "bindings.hpp"
#include "robot.hpp"
#include "typed.hpp"

namespace armkin::python {

namespace {

/// One argument: (dof,) for one state, or (N, dof) rows; the rows' count is n (0 for one state).
struct StateArg {
  RealArray a;
  std::string what;  ///< e.g. "Robot.inverse_dynamics qd"
  py::ssize_t n = 0;
  bool batched = false;
};

StateArg state_arg(const Model& model, py::handle obj, std::string_view function,
                   std::string_view name) {
  StateArg s{real_array(obj, fmt::format("{} {}", function, name)),
             fmt::format("{} {}", function, name)};
  const py::ssize_t dof = model.dof();
  if (s.a.ndim() == 2 && s.a.shape(1) == dof) {
    s.batched = true;
    s.n = s.a.shape(0);
  } else if (!(s.a.ndim() == 1 && s.a.shape(0) == dof)) {
    throw Error(fmt::format("{}: expected an array of shape ({},) or (N, {}), got shape {}", s.what,
                            dof, dof, shape_text(s.a)));
  }
  return s;
}

Eigen::VectorXd row_of(const StateArg& s, py::ssize_t i) {
  const auto dof = static_cast<Eigen::Index>(s.batched ? s.a.shape(1) : s.a.shape(0));
  Eigen::VectorXd v(dof);
  auto r = s.a.unchecked();
  for (Eigen::Index k = 0; k < dof; ++k) {
    v[k] = s.batched ? r(i, static_cast<py::ssize_t>(k)) : r(static_cast<py::ssize_t>(k));
  }
  if (!s.batched) require_finite(v, s.what);  // one state: an Error naming the argument
  return v;
}

/// Applies `f(data, rows...) -> VectorXd` to one state or to every row; the other arguments must
/// be batched the same way as the first. One state: a non-finite value raises Error naming the
/// argument. Rows: a row with a non-finite value comes out NaN and the batch goes on.
template <typename F>
py::array_t<double> per_state(const Robot& robot, std::vector<StateArg> args, Vec3OrNone gravity,
                              Vec6OrNone wrench, std::string_view what, F&& f) {
  const Model& model = robot.model();
  for (const auto& a : args) {
    if (a.batched != args[0].batched || a.n != args[0].n) {
      throw Error(fmt::format("{}: expected arguments of the same shape, got {} and {}", what,
                              shape_text(args[0].a), shape_text(a.a)));
    }
  }
  DynamicsData data(model);
  if (!gravity.is_none())
    data.gravity_root = vector_arg(gravity, 3, fmt::format("{} gravity", what));
  if (!wrench.is_none())
    data.wrench_tool_root = vector_arg(wrench, 6, fmt::format("{} wrench", what));
  std::vector<Eigen::VectorXd> rows(args.size());
  if (!args[0].batched) {
    for (size_t k = 0; k < args.size(); ++k) rows[k] = row_of(args[k], 0);
    return to_numpy_vector(Eigen::VectorXd(f(data, rows)));
  }
  py::array_t<double> out = new_array({args[0].n, model.dof()});
  const Rows w = mutable_rows(out);
  for (py::ssize_t i = 0; i < args[0].n; ++i) {
    bool finite = true;
    for (size_t k = 0; k < args.size(); ++k) {
      rows[k] = row_of(args[k], i);
      finite = finite && rows[k].allFinite();
    }
    if (!finite) {
      nan_row(w, i);
      continue;
    }
    try {
      const Eigen::VectorXd v = f(data, rows);
      for (py::ssize_t k = 0; k < model.dof(); ++k) w(i, k) = v[k];
    } catch (const Error& e) {  // not about the row's values (e.g. the model's inertias)
      throw Error(fmt::format("{} row {}: {}", what, i, e.what()));
    }
  }
  return out;
}

}  // namespace

void bind_dynamics(py::module_& m) {
  auto robot = py::reinterpret_borrow<py::class_<Robot>>(m.attr("Robot"));
  robot
      .def(
          "inverse_dynamics",
          [](const Robot& r, QOrRows q, QOrRows qd, QOrRows qdd, Vec3OrNone gravity,
             Vec6OrNone wrench) {
            const Model& model = r.model();
            constexpr const char* what = "Robot.inverse_dynamics";
            return per_state(r,
                             {state_arg(model, q, what, "q"), state_arg(model, qd, what, "qd"),
                              state_arg(model, qdd, what, "qdd")},
                             gravity, wrench, what,
                             [&](DynamicsData& d, const std::vector<Eigen::VectorXd>& a) {
                               return inverse_dynamics(model, d, a[0], a[1], a[2]);
                             });
          },
          py::arg("q"), py::arg("qd"), py::arg("qdd"), py::arg("gravity") = py::none(),
          py::arg("wrench") = py::none(),
          "joint torques (N m, N) for q (rad, m), qd (rad/s, m/s), qdd (rad/s^2, m/s^2): (dof,) "
          "each, or (N, dof) rows; gravity (3,) m/s^2 in the root frame, (0, 0, -9.81) by "
          "default; wrench (6,) [force N, moment N m] that the environment applies to the tool, "
          "root axes, about the tool origin (none by default). A row with a NaN or inf gives a "
          "NaN row")
      .def(
          "gravity_torques",
          [](const Robot& r, QOrRows q, Vec3OrNone gravity, Vec6OrNone wrench) {
            const Model& model = r.model();
            return per_state(r, {state_arg(model, q, "Robot.gravity_torques", "q")}, gravity,
                             wrench, "Robot.gravity_torques",
                             [&](DynamicsData& d, const std::vector<Eigen::VectorXd>& a) {
                               return gravity_torques(model, d, a[0]);
                             });
          },
          py::arg("q"), py::arg("gravity") = py::none(), py::arg("wrench") = py::none(),
          "torques (N m, N) that hold the arm still at q (rad, m) against gravity (and a tool "
          "wrench, as in inverse_dynamics): (dof,) or (N, dof); gravity (3,) m/s^2 in the root "
          "frame")
      .def(
          "with_payload",
          [](const Robot& r, double mass, Vec3OrNone com, Mat3OrNone inertia) {
            const std::string what = "Robot.with_payload";
            Inertia payload;
            payload.mass = mass;
            if (!com.is_none()) payload.com = vector_arg(com, 3, what + " com");
            if (!inertia.is_none()) {
              const RealArray a = real_array(inertia, what + " inertia");
              require_shape(a, {3, 3}, "(3, 3)", what + " inertia");
              for (py::ssize_t i = 0; i < 3; ++i) {
                for (py::ssize_t j = 0; j < 3; ++j) payload.I_com(i, j) = a.at(i, j);
              }
            }
            return Robot(with_payload(r.model(), payload, r.tool_frame()), r.tool_frame(),
                         r.ik_options());
          },
          py::arg("mass"), py::arg("com") = py::none(), py::arg("inertia") = py::none(),
          "a copy of the robot carrying a payload fixed to its tool frame: mass (kg), centre com "
          "(3,) m in the tool frame (default its origin), inertia (3, 3) kg m^2 about the centre "
          "in tool axes (default 0: a point mass); raises Error for a negative or non-finite mass "
          "or a tensor that is not finite and symmetric")
      .def(
          "coriolis_torques",
          [](const Robot& r, QOrRows q, QOrRows qd) {
            const Model& model = r.model();
            constexpr const char* what = "Robot.coriolis_torques";
            return per_state(r, {state_arg(model, q, what, "q"), state_arg(model, qd, what, "qd")},
                             {py::none()}, {py::none()}, what,
                             [&](DynamicsData& d, const std::vector<Eigen::VectorXd>& a) {
                               return coriolis_torques(model, d, a[0], a[1]);
                             });
          },
          py::arg("q"), py::arg("qd"),
          "Coriolis and centrifugal torques C(q, qd) qd (N m, N): (dof,) or (N, dof)")
      .def(
          "forward_dynamics",
          [](const Robot& r, QOrRows q, QOrRows qd, QOrRows tau, Vec3OrNone gravity,
             Vec6OrNone wrench) {
            const Model& model = r.model();
            constexpr const char* what = "Robot.forward_dynamics";
            return per_state(r,
                             {state_arg(model, q, what, "q"), state_arg(model, qd, what, "qd"),
                              state_arg(model, tau, what, "tau")},
                             gravity, wrench, what,
                             [&](DynamicsData& d, const std::vector<Eigen::VectorXd>& a) {
                               return forward_dynamics(model, d, a[0], a[1], a[2]);
                             });
          },
          py::arg("q"), py::arg("qd"), py::arg("tau"), py::arg("gravity") = py::none(),
          py::arg("wrench") = py::none(),
          "joint accelerations (rad/s^2, m/s^2) at q, qd under torques tau (N m, N) and a tool "
          "wrench (as in inverse_dynamics): (dof,) or (N, dof)")
      .def(
          "mass_matrix",
          [](const Robot& r, QOrRows q) {
            const Model& model = r.model();
            const StateArg s = state_arg(model, q, "Robot.mass_matrix", "q");
            DynamicsData data(model);
            if (!s.batched) return to_numpy(mass_matrix(model, data, row_of(s, 0)));
            const py::ssize_t dof = model.dof();
            py::array_t<double> out = new_array({s.n, dof, dof});
            const Rows w{out.mutable_data(), s.n, dof * dof};
            for (py::ssize_t i = 0; i < s.n; ++i) {
              const Eigen::VectorXd qi = row_of(s, i);
              if (!qi.allFinite()) {  // a bad row: a NaN matrix, and the batch goes on
                nan_row(w, i);
                continue;
              }
              const Eigen::MatrixXd& M = mass_matrix(model, data, qi);
              for (py::ssize_t a = 0; a < dof; ++a)
                for (py::ssize_t b = 0; b < dof; ++b) w(i, a * dof + b) = M(a, b);
            }
            return out;
          },
          py::arg("q"),
          "joint-space mass matrix (kg, kg m^2): (dof, dof), or (N, dof, dof) for (N, dof) q "
          "(a NaN block for a row with a NaN or inf)")
      .def(
          "energy",
          [](const Robot& r, QArg q, QArg qd) -> EnergyResult {
            const Model& model = r.model();
            DynamicsData data(model);
            const Eigen::VectorXd qv = vector_arg(q, model.dof(), "Robot.energy q");
            const Eigen::VectorXd qdv = vector_arg(qd, model.dof(), "Robot.energy qd");
            return {py::make_tuple(kinetic_energy(model, data, qv, qdv),
                                   potential_energy(model, data, qv))};
          },
          py::arg("q"), py::arg("qd"),
          "(kinetic, potential) energy in J at (q, qd); the potential is zero at the root origin")
      .def_property_readonly(
          "masses",
          [](const Robot& r) -> FloatDict {
            py::dict masses;
            const Model& model = r.model();
            for (size_t f = 0; f < model.frames().size(); ++f) {
              if (const auto& inertia = model.inertia(static_cast<int>(f))) {
                masses[py::str(model.frames()[f].name)] = inertia->mass;
              }
            }
            return {masses};
          },
          "mass (kg) of each link that has one, links fixed to it off the chain included")
      .def_property_readonly(
          "total_mass", [](const Robot& r) { return total_mass(r.model()); }, "kg, every link")
      .def(
          "simulate",
          [](const Robot& r, QArg q0, QArgOrNone qd0, double duration, double dt,
             TorqueArg torque_arg, const std::string& integrator, bool stops, double damping,
             Vec6OrNone wrench) -> SimulationResult {
            const py::object torque = torque_arg.obj;
            const Model& model = r.model();
            const Eigen::VectorXd q = vector_arg(q0, model.dof(), "Robot.simulate q0");
            const Eigen::VectorXd qd = qd0.is_none()
                                           ? Eigen::VectorXd::Zero(model.dof())
                                           : vector_arg(qd0, model.dof(), "Robot.simulate qd0");
            if (integrator != "rk4" && integrator != "euler") {
              throw Error(fmt::format(
                  "Robot.simulate integrator: expected 'rk4' or 'euler', got '{}'", integrator));
            }
            SimulationOptions options;
            options.duration_s = duration;
            options.dt_s = dt;
            options.integrator =
                integrator == "rk4" ? Integrator::rk4 : Integrator::semi_implicit_euler;
            options.joint_stops = stops;
            options.damping = damping;
            if (!wrench.is_none())
              options.wrench_tool_root = vector_arg(wrench, 6, "Robot.simulate wrench");
            TorqueLaw law = zero_torque();
            if (!torque.is_none()) {
              law = [&model, torque](double t, const Eigen::VectorXd& qs,
                                     const Eigen::VectorXd& qds, Eigen::VectorXd& tau) {
                tau = vector_arg(torque(t, to_numpy_vector(qs), to_numpy_vector(qds)), model.dof(),
                                 "Robot.simulate torque(t, q, qd)");
              };
            }
            std::vector<double> t;
            std::vector<Eigen::VectorXd> log[4];
            simulate(model, q, qd, law, options, [&](const SimulationSample& s) {
              t.push_back(s.t_s);
              log[0].push_back(s.q);
              log[1].push_back(s.qd);
              log[2].push_back(s.qdd);
              log[3].push_back(s.tau);
            });
            py::dict out;
            out["t"] = to_numpy_vector(
                Eigen::Map<const Eigen::VectorXd>(t.data(), static_cast<Eigen::Index>(t.size())));
            const char* names[4] = {"q", "qd", "qdd", "tau"};
            for (int k = 0; k < 4; ++k) {
              Eigen::MatrixXd rows(static_cast<Eigen::Index>(t.size()), model.dof());
              for (size_t i = 0; i < t.size(); ++i)
                rows.row(static_cast<Eigen::Index>(i)) = log[k][i].transpose();
              out[names[k]] = to_numpy(rows);
            }
            return {out};
          },
          py::arg("q0"), py::arg("qd0") = py::none(), py::arg("duration") = 1.0,
          py::arg("dt") = 1e-3, py::arg("torque") = py::none(), py::arg("integrator") = "rk4",
          py::arg("stops") = true, py::arg("damping") = 0.0, py::arg("wrench") = py::none(),
          "forward dynamics integrated from (q0, qd0) under torque(t, q, qd) -> (dof,) (none: the "
          "arm falls) and a constant tool wrench (6,) [N, N m], root axes, as in "
          "inverse_dynamics; a dict of arrays t (T,), q, qd, qdd, tau (T, dof). Joint limits are "
          "stops unless stops=False");
}

}  // namespace armkin::python
