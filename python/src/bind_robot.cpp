// armkin.Robot: a model with its workspace and solvers, taking and giving numpy arrays.
#include <fmt/format.h>
#include <pybind11/stl.h>

#include <optional>

#include "armkin/error.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/manipulability.hpp"
#include "arrays.hpp"
#include "bindings.hpp"
#include "robot.hpp"
#include "typed.hpp"

namespace armkin::python {

namespace {

Robot make_robot(const Model& model, FrameArg tool,
                 const std::optional<NumericIkOptions>& options) {
  const int tool_frame = frame_arg(model, tool, model.tool_frame(), "Robot tool");
  return Robot(model, tool_frame, options.value_or(NumericIkOptions{}));
}

/// A UserWarning for each joint of q outside its limits (limit_violations), worded as the CLI's.
void warn_outside_limits(const Model& model, const Eigen::VectorXd& q, std::string_view what) {
  for (const LimitViolation& v : limit_violations(model, q)) {
    const Joint& joint = model.joints()[static_cast<size_t>(model.dof_joint(v.dof))];
    const char* unit = joint.type == JointType::prismatic ? "m" : "rad";
    const std::string message = fmt::format(
        "{}: joint '{}' = {:.6g} {} is outside its limits [{:.6g}, {:.6g}] {}; "
        "computed anyway",
        what, joint.name, v.value, unit, v.lower, v.upper, unit);
    if (PyErr_WarnEx(PyExc_UserWarning, message.c_str(), 1) != 0) throw py::error_already_set();
  }
}

/// BatchOptions for a threads= argument (0: every core), checked while the GIL is held.
BatchOptions threads_arg(int threads, const char* what) {
  if (threads < 0) {
    throw Error(fmt::format("{}: expected threads >= 0 (0: every core, 1: this thread), got {}",
                            what, threads));
  }
  BatchOptions options;
  options.threads = threads;
  return options;
}

/// Joint locks from a lock= argument {name: value (rad or m)}, checked while the GIL is held.
std::vector<JointLock> locks_arg(const Model& model, const LockArg& lock, const char* what) {
  std::vector<JointLock> locks;
  if (lock.is_none()) return locks;
  if (!py::isinstance<py::dict>(lock.obj)) {
    throw Error(fmt::format("{}: expected a dict {{joint name: value (rad or m)}}, got {}", what,
                            std::string(py::str(py::type::of(lock.obj).attr("__name__")))));
  }
  for (const auto& [key, value] : lock.obj.cast<py::dict>()) {
    if (!py::isinstance<py::str>(key)) {
      throw Error(fmt::format("{}: expected joint names as keys, got {}", what,
                              std::string(py::repr(key))));
    }
    const std::string name = key.cast<std::string>();
    if (!py::isinstance<py::float_>(value) && !py::isinstance<py::int_>(value)) {
      throw Error(fmt::format("{}: joint '{}': expected a number (rad or m), got {}", what, name,
                              std::string(py::repr(value))));
    }
    locks.push_back(lock_joint(model, name, value.cast<double>()));
  }
  return locks;
}

py::array_t<double> fk_batch(const Robot& robot, QRows q, FrameArg frame, bool pose, int threads) {
  const BatchOptions options = threads_arg(threads, "Robot.fk_batch");
  const int dof = robot.model().dof();
  const RealArray a = real_array(q, "Robot.fk_batch q");
  require_shape(a, {-1, dof}, fmt::format("(N, {})", dof), "Robot.fk_batch q");
  const int f = frame_arg(robot.model(), frame, robot.tool_frame(), "Robot.fk_batch frame");
  const py::ssize_t n = a.shape(0);
  py::array_t<double> out = pose ? new_array({n, 4, 4}) : new_array({n, 3});
  const Rows rows{out.mutable_data(), n, pose ? 16 : 3};
  const ConstRows in = const_rows(a);
  {
    py::gil_scoped_release release;
    robot.fk_rows(in, f, rows, options);
  }
  return out;
}

QAndStatus ik_batch(const Robot& robot, BatchTargets targets, SeedRows seed, int threads,
                    LockArg lock) {
  constexpr std::string_view what = "Robot.ik_batch targets";
  const BatchOptions options = threads_arg(threads, "Robot.ik_batch");
  const std::vector<JointLock> locks = locks_arg(robot.model(), lock, "Robot.ik_batch lock");
  const int dof = robot.model().dof();
  RealArray a = real_array(targets, what);
  const bool positions = a.ndim() == 2 && a.shape(1) == 3;
  const bool poses = a.ndim() == 3 && a.shape(1) == 4 && a.shape(2) == 4;
  if (!positions && !poses) {
    throw Error(
        fmt::format("{}: expected an array of shape (N, 3) (positions) or (N, 4, 4) "
                    "(poses), got shape {}",
                    what, shape_text(a)));
  }
  const py::ssize_t n = a.shape(0);
  if (poses) a = RealArray::ensure(a.attr("reshape")(n, 16));

  std::optional<RealArray> seeds;
  if (!seed.is_none()) {
    RealArray s = real_array(seed, "Robot.ik_batch seed");
    if (s.ndim() == 1 && s.shape(0) == dof) s = RealArray::ensure(s.attr("reshape")(1, dof));
    if (!(s.ndim() == 2 && s.shape(1) == dof && (s.shape(0) == n || s.shape(0) == 1))) {
      throw Error(
          fmt::format("Robot.ik_batch seed: expected an array of shape ({},) or ({}, {}), "
                      "got shape {}",
                      dof, n, dof, shape_text(s)));
    }
    seeds = s;
  }

  py::array_t<double> q = new_array({n, dof});
  py::array_t<std::int8_t> status(n);
  const ConstRows in = const_rows(a);
  const std::optional<ConstRows> seed_rows =
      seeds ? std::optional<ConstRows>(const_rows(*seeds)) : std::nullopt;
  const Rows out = mutable_rows(q);
  std::int8_t* codes = status.mutable_data();
  {
    py::gil_scoped_release release;
    robot.ik_rows(in, seed_rows ? &*seed_rows : nullptr, out, codes, options, locks);
  }
  return {py::make_tuple(q, status)};
}

}  // namespace

void bind_robot(py::module_& m) {
  py::class_<Robot>(m, "Robot",
                    "A model with its workspace and IK solvers: the closed-form RRP solver when "
                    "the chain root -> tool is an RRP arm, the numerical one for every chain.")
      .def(py::init(&make_robot), py::arg("model"), py::arg("tool") = py::none(),
           py::arg("ik_options") = py::none(),
           "tool: the frame (name or index) IK solves for, the model's last frame by default; "
           "ik_options: the NumericIk budgets and tolerances (defaults when None)")
      .def_property_readonly("model", &Robot::model, py::return_value_policy::reference_internal,
                             "the Model")
      .def_property_readonly(
          "name", [](const Robot& r) { return r.model().name(); }, "the model's name")
      .def_property_readonly(
          "dof", [](const Robot& r) { return r.model().dof(); }, "number of joint values in q")
      .def_property_readonly(
          "joint_names", [](const Robot& r) { return r.model().dof_names(); },
          "names of the joints of q, in q order")
      .def_property_readonly(
          "frame_names",
          [](const Robot& r) {
            std::vector<std::string> names;
            for (const Frame& f : r.model().frames()) names.push_back(f.name);
            return names;
          },
          "names of the frames, root first")
      .def_property_readonly("tool_frame", &Robot::tool_frame, "index of the tool frame")
      .def_property_readonly(
          "tool",
          [](const Robot& r) {
            return r.model().frames()[static_cast<size_t>(r.tool_frame())].name;
          },
          "name of the tool frame")
      .def_property_readonly(
          "lower_limits", [](const Robot& r) { return to_numpy_vector(r.model().lower_limits()); },
          "(dof,) lower joint limits, rad or m (-inf for continuous joints)")
      .def_property_readonly(
          "upper_limits", [](const Robot& r) { return to_numpy_vector(r.model().upper_limits()); },
          "(dof,) upper joint limits, rad or m (+inf for continuous joints)")
      .def_property_readonly(
          "parameters",
          [](const Robot& r) {
            py::dict values;
            for (const Parameter& p : r.model().parameters()) values[py::str(p.name)] = p.value;
            return values;
          },
          "the model's parameters by name, SI values")
      .def_property_readonly(
          "solver", [](const Robot& r) { return std::string(r.solver()); },
          "'rrp', 'analytic', 'numeric' or 'none': the solver IkSolver picked for the tool frame")
      .def_property_readonly(
          "rrp", [](const py::object& self) -> Typed<"RrpIk | None"> {
            const RrpIk* rrp = self.cast<const Robot&>().rrp();
            if (rrp == nullptr) return {py::none()};
            return {py::cast(rrp, py::return_value_policy::reference_internal, self)};
          },
          "the closed-form RrpIk (kept alive by the Robot), or None")
      .def_property_readonly("ik_options", &Robot::ik_options, "the NumericIkOptions")
      .def(
          "frame_index",
          [](const Robot& r, const std::string& name) { return r.model().frame_index(name); },
          py::arg("name"), "index of the frame `name`; armkin.Error listing the frames if none")
      .def(
          "fk",
          [](Robot& r, QArg q, FrameArg frame, FrameArg relative_to) {
            const Model& model = r.model();
            const int f = frame_arg(model, frame, r.tool_frame(), "Robot.fk frame");
            const int from = frame_arg(model, relative_to, 0, "Robot.fk relative_to");
            const Eigen::VectorXd qv = vector_arg(q, model.dof(), "Robot.fk q");
            const Pose pose{r.fk(qv, f, from)};
            warn_outside_limits(model, qv, "Robot.fk");
            return pose;
          },
          py::arg("q"), py::arg("frame") = py::none(), py::arg("relative_to") = py::none(),
          "Pose T_relative_frame (m) of `frame` (name or index; the tool by default) in "
          "`relative_to` (the root by default) at q (rad, m; (dof,)). Outside the joint limits "
          "it is computed anyway, with a UserWarning per joint as the CLI warns")
      .def("fk_batch", &fk_batch, py::arg("q"), py::arg("frame") = py::none(),
           py::arg("pose") = false, py::arg("threads") = 0,
           "(N, 3) positions (m, root frame) of `frame` for (N, dof) configurations (rad, m); "
           "(N, 4, 4) poses T_root_frame with pose=True. A row of q with a NaN or inf gives a NaN "
           "row (the batch goes on). threads: worker threads (0: every core, 1: this thread), the "
           "GIL released; "
           "the same result for any count")
      .def(
          "jacobian",
          [](Robot& r, QArg q, FrameArg frame, bool local) {
            const Model& model = r.model();
            const int f = frame_arg(model, frame, r.tool_frame(), "Robot.jacobian frame");
            return to_numpy(r.jacobian(vector_arg(q, model.dof(), "Robot.jacobian q"), f,
                                       local ? JacobianFrame::local : JacobianFrame::root));
          },
          py::arg("q"), py::arg("frame") = py::none(), py::arg("local") = false,
          "(6, dof) geometric Jacobian of `frame` (the tool by default) at q (rad, m): rows [v; w] "
          "(m/s, rad/s per unit of q), in the root axes (the frame's own with local=True)")
      .def(
          "manipulability",
          [](Robot& r, QArg q, FrameArg frame) {
            const Model& model = r.model();
            const int f = frame_arg(model, frame, r.tool_frame(), "Robot.manipulability frame");
            return manipulability(r.jacobian(vector_arg(q, model.dof(), "Robot.manipulability q"),
                                             f, JacobianFrame::root));
          },
          py::arg("q"), py::arg("frame") = py::none(),
          "Singular values, Yoshikawa measure, condition and rank of the Jacobian of `frame` "
          "(the tool by default) at q (rad, m)")
      .def(
          "ik",
          [](Robot& r, TargetArg target, QArgOrNone seed, bool all, LockArg lock) {
            const IkTarget t = target_arg(target, "Robot.ik target");
            std::optional<Eigen::VectorXd> s;
            if (!seed.is_none()) s = vector_arg(seed, r.model().dof(), "Robot.ik seed");
            return r.ik(t, s, all, locks_arg(r.model(), lock, "Robot.ik lock"));
          },
          py::arg("target"), py::arg("seed") = py::none(), py::arg("all") = false,
          py::arg("lock") = py::none(),
          "IK of the tool frame for a target in the root frame: a (3,) position (m), a (4, 4) "
          "pose or Pose, or an IkTarget. seed: (dof,) start (rad, m). Every solution with "
          "all=True, "
          "else the preferred one. lock: {joint name: value (rad, m)} held during IK (a 7-DoF "
          "SRS arm with one joint locked has a closed form); solutions keep the values. "
          "Unreachable or out-of-limit targets are a status; a NaN, a wrong shape or a bad lock "
          "raises armkin.Error")
      .def("ik_batch", &ik_batch, py::arg("targets"), py::arg("seed") = py::none(),
           py::arg("threads") = 0, py::arg("lock") = py::none(),
           "(q (N, dof) rad/m, status (N,) int8 IkStatus codes) for (N, 3) positions (m) or "
           "(N, 4, 4) poses, root frame. Rows whose status is not solved or singular are NaN; a "
           "bad row (NaN, not a rigid transform) gets invalid_input and the batch goes on. seed: "
           "(dof,) for every row or (N, dof). threads: worker threads (0: every core, 1: "
           "this thread), the GIL released; the same result for any count. lock: {joint name: "
           "value (rad, m)} held, as in ik")
      .def(
          "within_limits",
          [](const Robot& r, QArg q, double tolerance) {
            const Model& model = r.model();
            return within_limits(model, vector_arg(q, model.dof(), "Robot.within_limits q"),
                                 tolerance);
          },
          py::arg("q"), py::arg("tolerance") = 1e-12,
          "True when every entry of q is within its limits, up to tolerance (rad or m)")
      .def("__repr__", [](const Robot& r) {
        return fmt::format(
            "Robot('{}', dof={}, tool='{}', solver='{}')", r.model().name(), r.model().dof(),
            r.model().frames()[static_cast<size_t>(r.tool_frame())].name, r.solver());
      });
}

}  // namespace armkin::python
