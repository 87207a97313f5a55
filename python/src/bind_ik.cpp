// IK results and statuses, the closed-form RRP solver and its batches, the numerical solver.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pybind11/stl.h>

#include <array>
#include <optional>
#include <utility>

#include "armkin/error.hpp"
#include "armkin/ik/numeric.hpp"
#include "armkin/ik/rrp.hpp"
#include "armkin/robots/rrp.hpp"
#include "arrays.hpp"
#include "batch.hpp"
#include "bindings.hpp"
#include "typed.hpp"

namespace armkin::python {

namespace {

constexpr std::array kStatuses = {IkStatus::solved,        IkStatus::singular,
                                  IkStatus::unreachable,   IkStatus::outside_limits,
                                  IkStatus::not_converged, IkStatus::invalid_input};

/// The IntEnum members, by C++ value. Owned references, kept for the life of the interpreter
/// (never released, so nothing touches Python objects during shutdown).
std::array<PyObject*, kStatuses.size()> g_status_members{};

void bind_status(py::module_& m) {
  py::list members;
  for (const IkStatus status : kStatuses) {
    members.append(py::make_tuple(std::string(to_string(status)), static_cast<int>(status)));
  }
  py::object type = py::module_::import("enum").attr("IntEnum")("IkStatus", members,
                                                                py::arg("module") = "armkin");
  type.attr("__doc__") =
      "Outcome of an IK solve, with the values of the C++ armkin::IkStatus (ik_batch's codes)";
  for (const IkStatus status : kStatuses) {
    g_status_members[static_cast<size_t>(status)] = type(static_cast<int>(status)).release().ptr();
  }
  m.attr("IkStatus") = type;
}

void bind_results(py::module_& m) {
  bind_status(m);
  py::class_<IkSolution>(m, "IkSolution", "One joint configuration reaching (or nearest) a target")
      .def_property_readonly(
          "q", [](const IkSolution& s) { return to_numpy_vector(s.q); },
          "(dof,) joint values, rad or m")
      .def_readonly("valid", &IkSolution::valid, "every joint within its limits")
      .def_readonly("position_error", &IkSolution::position_error, "m")
      .def_readonly("orientation_error", &IkSolution::orientation_error,
                    "rad; 0 for position-only targets")
      .def_readonly("limit_joint", &IkSolution::limit_joint,
                    "q index of the joint farthest outside its limits; -1 when none is")
      .def_readonly("limit_excess", &IkSolution::limit_excess,
                    "how far that joint lies outside its limits, rad or m; 0 when valid")
      .def_readonly("singular", &IkSolution::singular,
                    "a free joint took the seed's value (closed forms at a singularity)")
      .def("__repr__", [](const IkSolution& s) {
        return fmt::format("IkSolution(q=[{}], valid={}, position_error={:.3g}{}{})",
                           fmt::join(s.q.data(), s.q.data() + s.q.size(), ", "),
                           s.valid ? "True" : "False", s.position_error,
                           s.limit_joint >= 0 ? fmt::format(", limit_joint={}, limit_excess={:.6g}",
                                                            s.limit_joint, s.limit_excess)
                                              : std::string(),
                           s.singular ? ", singular=True" : "");
      });

  py::class_<IkResult>(m, "IkResult", "Status and solutions of an IK solve, valid ones first")
      .def_property_readonly(
          "status", [](const IkResult& r) { return StatusResult{status_object(r.status)}; },
          "an armkin.IkStatus")
      .def_readonly("solutions", &IkResult::solutions, "list of IkSolution, preferred first")
      .def_readonly("message", &IkResult::message,
                    "a sentence for the user; '' when plainly solved")
      .def_readonly("distance_outside", &IkResult::distance_outside,
                    "m beyond the workspace boundary when unreachable")
      .def_readonly("iterations", &IkResult::iterations, "iterations used; numerical solvers only")
      .def_readonly("restarts", &IkResult::restarts, "random restarts used; numerical solvers only")
      .def("ok", &IkResult::ok, "True for solved and singular: solutions[0] is valid")
      .def_property_readonly(
          "q",
          [](const IkResult& r) -> QOrNoneResult {
            if (r.solutions.empty()) return {py::none()};
            return {to_numpy_vector(r.solutions.front().q)};
          },
          "q of the preferred solution, or None when there is none")
      .def("__repr__", [](const IkResult& r) {
        return fmt::format(
            "IkResult(status={}, solutions={}{}{})", to_string(r.status), r.solutions.size(),
            r.message.empty() ? "" : ", message=",
            r.message.empty() ? "" : py::repr(py::str(r.message)).cast<std::string>());
      });
}

QAndStatus rrp_ik_batch_arrays(const RrpIk& ik, Rows3 points) {
  const RealArray p = real_array(points, "rrp_ik_batch points");
  require_shape(p, {-1, 3}, "(N, 3)", "rrp_ik_batch points");
  py::array_t<double> q = new_array({p.shape(0), 3});
  py::array_t<std::int8_t> status(p.shape(0));
  const ConstRows in = const_rows(p);
  const Rows out = mutable_rows(q);
  std::int8_t* codes = status.mutable_data();
  {
    py::gil_scoped_release release;
    rrp_ik_rows(ik, in, out, codes);
  }
  return {py::make_tuple(q, status)};
}

py::array_t<double> rrp_fk_batch_arrays(const RrpParameters& parameters, Rows3 q) {
  const RealArray a = real_array(q, "rrp_fk_batch q");
  require_shape(a, {-1, 3}, "(N, 3)", "rrp_fk_batch q");
  py::array_t<double> p = new_array({a.shape(0), 3});
  const ConstRows in = const_rows(a);
  const Rows out = mutable_rows(p);
  {
    py::gil_scoped_release release;
    rrp_fk_rows(parameters, in, out);
  }
  return p;
}

void bind_rrp(py::module_& m) {
  py::class_<RrpParameters>(m, "RrpParameters", "Geometry and joint limits of the RRP arm (m, rad)")
      .def(py::init([](const py::kwargs& kwargs) {
             RrpParameters p;
             py::object ref = py::cast(&p, py::return_value_policy::reference);
             for (const auto& [key, value] : kwargs) {
               const std::string name = key.cast<std::string>();
               if (py::hasattr(ref, name.c_str())) {
                 ref.attr(name.c_str()) = value;
               } else {
                 p.set(name, value.cast<double>());  // L1, theta1_min, d_max, ...: else Error
               }
             }
             return p;
           }),
           "Defaults of the seed (L1 = 0.31 m, L2 = 0.30 m); keywords override fields or the "
           "names of set()")
      .def_readwrite("L1", &RrpParameters::L1, "shoulder height above the base, m")
      .def_readwrite("L2", &RrpParameters::L2, "shoulder to tool at d = 0, m")
      .def_readwrite("theta1_lower", &RrpParameters::theta1_lower, "rad")
      .def_readwrite("theta1_upper", &RrpParameters::theta1_upper, "rad")
      .def_readwrite("theta2_lower", &RrpParameters::theta2_lower, "rad")
      .def_readwrite("theta2_upper", &RrpParameters::theta2_upper, "rad")
      .def_readwrite("d_lower", &RrpParameters::d_lower, "m")
      .def_readwrite("d_upper", &RrpParameters::d_upper, "m")
      .def("validate", &RrpParameters::validate,
           "raises armkin.Error unless every value is finite, L2 + d_max > 0 and every min <= max")
      .def("set", &RrpParameters::set, py::arg("name"), py::arg("value"),
           "sets L1, L2, theta1_min, theta1_max, theta2_min, theta2_max, d_min or d_max (SI)");

  py::class_<RrpStructure>(m, "RrpStructure", "Where an RRP arm sits inside a general model")
      .def_readonly("parameters", &RrpStructure::parameters, "canonical geometry and limits")
      .def_property_readonly(
          "T_root_base", [](const RrpStructure& s) { return Pose{s.T_root_base}; },
          "pose of the canonical arm's base in the model's root frame, m")
      .def_readonly("theta2_offset", &RrpStructure::theta2_offset, "rad")
      .def_readonly("theta2_sign", &RrpStructure::theta2_sign, "+1 or -1");

  m.def(
      "make_rrp_model",
      [](const std::optional<RrpParameters>& p) {
        return make_rrp_model(p.value_or(RrpParameters{}));
      },
      py::arg("parameters") = py::none(),
      "The RRP arm as a Model (joints theta1, theta2, d); the seed's parameters when None");
  m.def(
      "rrp_tool_position",
      [](const RrpParameters& p, Vec3 q) {
        return to_numpy_vector(rrp_tool_position(p, vector_arg(q, 3, "rrp_tool_position q")));
      },
      py::arg("parameters"), py::arg("q"), "closed-form tool position (m) of q (rad, rad, m)");
  m.def(
      "detect_rrp",
      [](const Model& model, FrameArg tip) {
        return detect_rrp(model, frame_arg(model, tip, model.tool_frame(), "detect_rrp tip"));
      },
      py::arg("model"), py::arg("tip_frame") = py::none(),
      "The RrpStructure of the chain root -> tip_frame, or None when it is not an RRP arm");

  py::class_<RrpIk>(m, "RrpIk", "Closed-form position IK of the RRP arm, every branch")
      .def(py::init<const RrpParameters&>(), py::arg("parameters"), "the canonical arm")
      .def(py::init<const RrpStructure&>(), py::arg("structure"),
           "an RRP arm inside a model (detect_rrp)")
      .def_readonly_static("kTolerance", &RrpIk::kTolerance, "m, rad")
      .def(
          "solve",
          [](const RrpIk& ik, Vec3 p, Vec3OrNone seed) {
            std::optional<Eigen::Vector3d> s;
            if (!seed.is_none()) s = Eigen::Vector3d(vector_arg(seed, 3, "RrpIk.solve seed"));
            return ik.solve(Eigen::Vector3d(vector_arg(p, 3, "RrpIk.solve p_root_tool")), s);
          },
          py::arg("p_root_tool"), py::arg("seed") = py::none(),
          "solutions for a tool position (m, root frame); a non-finite position raises "
          "armkin.Error")
      .def("parameters", &RrpIk::parameters, "the canonical geometry and limits (m, rad)")
      .def("structure", &RrpIk::structure, "where the arm sits in its model")
      .def("__repr__",
           [](const RrpIk& ik) {
             return fmt::format("RrpIk(L1={:.6g}, L2={:.6g}, canonical={})", ik.parameters().L1,
                                ik.parameters().L2, ik.canonical() ? "True" : "False");
           })
      .def("canonical", &RrpIk::canonical,
           "True when the model is the canonical arm (no mount transform, no shoulder offset)");

  m.def("rrp_ik_batch", &rrp_ik_batch_arrays, py::arg("ik"), py::arg("points"),
        "(q (N, 3) rad/rad/m, status (N,) int8 IkStatus codes) for (N, 3) tool positions (m, "
        "root frame); rows whose status is not solved or singular are NaN (a NaN point: "
        "invalid_input)");
  m.def("rrp_fk_batch", &rrp_fk_batch_arrays, py::arg("parameters"), py::arg("q"),
        "(N, 3) tool positions (m) of (N, 3) configurations (rad, rad, m); a row with a NaN or "
        "inf gives a NaN row");
}

void bind_numeric(py::module_& m) {
  py::class_<IkTarget>(m, "IkTarget", "A pose (or position) of the tip in the root frame")
      .def(py::init<>(), "a position-only target at the root origin")
      .def_static(
          "pose", [](PoseArg T) { return IkTarget::pose(pose_arg(T, "IkTarget.pose")); },
          py::arg("T_root_tip"), "a full pose target (Pose or (4, 4))")
      .def_static(
          "position",
          [](Vec3 p) {
            return IkTarget::position(Eigen::Vector3d(vector_arg(p, 3, "IkTarget.position")));
          },
          py::arg("p_root_tip"), "a position-only target (m)")
      .def_property(
          "T_root_tip", [](const IkTarget& t) { return Pose{t.T_root_tip}; },
          [](IkTarget& t, PoseArg T) { t.T_root_tip = pose_arg(T, "IkTarget.T_root_tip"); },
          "the target pose of the tip in the root frame, m")
      .def_readwrite("position_only", &IkTarget::position_only, "orientation ignored")
      .def_property(
          "weights", [](const IkTarget& t) { return to_numpy_vector(t.weights); },
          [](IkTarget& t, Vec6 w) { t.weights = vector_arg(w, 6, "IkTarget.weights"); },
          "(6,) residual weights [x, y, z, rx, ry, rz]: 1/m and 1/rad, 0 frees an axis");

  py::class_<NumericIkOptions>(m, "NumericIkOptions", "Budgets and tolerances of NumericIk")
      .def(py::init([](const py::kwargs& kwargs) {
             return with_fields(NumericIkOptions{}, kwargs, "NumericIkOptions");
           }),
           "Defaults, with keywords overriding fields")
      .def_readwrite("max_iterations", &NumericIkOptions::max_iterations,
                     "total over all attempts; one iteration = one FK + Jacobian")
      .def_readwrite("max_restarts", &NumericIkOptions::max_restarts, "random restarts")
      .def_readwrite("max_attempt_iterations", &NumericIkOptions::max_attempt_iterations,
                     "iterations per attempt")
      .def_readwrite("max_time_s", &NumericIkOptions::max_time_s, "s")
      .def_readwrite("position_tolerance", &NumericIkOptions::position_tolerance, "m")
      .def_readwrite("orientation_tolerance", &NumericIkOptions::orientation_tolerance, "rad")
      .def_readwrite(
          "convergence_tolerance", &NumericIkOptions::convergence_tolerance,
          "once within tolerance, iterate on until both residuals are below this (m, rad)")
      .def_readwrite("rng_seed", &NumericIkOptions::rng_seed, "seed of the restarts' generator")
      .def_readwrite("all_solutions", &NumericIkOptions::all_solutions,
                     "spend the whole budget collecting distinct solutions")
      .def_readwrite("max_solutions", &NumericIkOptions::max_solutions,
                     "with all_solutions: stop after this many")
      .def_readwrite("distinct_distance", &NumericIkOptions::distinct_distance, "rad or m");

  py::class_<NumericIk>(m, "NumericIk", "Numerical IK of the chain root -> tip_frame of a model")
      .def(py::init([](const Model& model, FrameArg tip,
                       const std::optional<NumericIkOptions>& options) {
             return NumericIk(model, frame_arg(model, tip, model.tool_frame(), "NumericIk tip"),
                              options.value_or(NumericIkOptions{}));
           }),
           py::arg("model"), py::arg("tip_frame") = py::none(), py::arg("options") = py::none(),
           "tip_frame: name or index, the model's last frame by default; options: defaults when "
           "None")
      .def(
          "solve",
          [](NumericIk& ik, TargetArg target, QArgOrNone seed) {
            const IkTarget t = target_arg(target, "NumericIk.solve target");
            if (seed.is_none()) return ik.solve(t);
            const Eigen::VectorXd s = vector_arg(seed, ik.model().dof(), "NumericIk.solve seed");
            return ik.solve(t, &s);
          },
          py::arg("target"), py::arg("seed") = py::none(),
          "solutions for a target (IkTarget, Pose, (4, 4) or (3,)); seed: (dof,) start")
      .def("__repr__",
           [](const NumericIk& ik) {
             return fmt::format("NumericIk(model='{}', dof={})", ik.model().name(),
                                ik.model().dof());
           })
      .def("model", &NumericIk::model, py::return_value_policy::reference_internal, "the Model")
      .def("options", &NumericIk::options, "the NumericIkOptions")
      .def(
          "default_seed", [](const NumericIk& ik) { return to_numpy_vector(ik.default_seed()); },
          "(dof,) start without a seed: mid-limits, 0 for unbounded joints (rad, m)");
}

}  // namespace

py::object status_object(IkStatus status) {
  const auto index = static_cast<size_t>(status);
  if (index >= g_status_members.size()) return py::int_(static_cast<int>(status));
  return py::reinterpret_borrow<py::object>(g_status_members[index]);
}

IkTarget target_arg(py::handle obj, std::string_view what) {
  if (py::isinstance<IkTarget>(obj)) return obj.cast<IkTarget>();
  if (py::isinstance<Pose>(obj)) return IkTarget::pose(obj.cast<const Pose&>().T);
  const RealArray a = real_array(obj, what);
  if (a.ndim() == 1 && a.shape(0) == 3) {
    return IkTarget::position(Eigen::Vector3d(vector_arg(a, 3, what)));
  }
  if (a.ndim() == 2 && a.shape(0) == 4 && a.shape(1) == 4) return IkTarget::pose(pose_arg(a, what));
  throw Error(
      fmt::format("{}: expected a position of shape (3,), a pose of shape (4, 4), an "
                  "armkin.Pose or an armkin.IkTarget, got shape {}",
                  what, shape_text(a)));
}

void bind_ik(py::module_& m) {
  bind_results(m);
  bind_rrp(m);
  bind_numeric(m);
}

}  // namespace armkin::python
