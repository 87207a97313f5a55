// Model and its parts, Data, forward kinematics, Jacobians, limits, manipulability, built-ins.
#include <fmt/format.h>
#include <pybind11/stl.h>

#include <map>
#include <optional>

#include "armkin/error.hpp"
#include "armkin/jacobian.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/manipulability.hpp"
#include "armkin/robots/registry.hpp"
#include "arrays.hpp"
#include "bindings.hpp"
#include "typed.hpp"

namespace armkin::python {

namespace {

std::vector<std::string> frame_names(const Model& model) {
  std::vector<std::string> names;
  for (const Frame& frame : model.frames()) names.push_back(frame.name);
  return names;
}

Eigen::VectorXd configuration_arg(const Model& model, py::handle q, std::string_view what) {
  return vector_arg(q, model.dof(), what);
}

void bind_model_parts(py::module_& m) {
  py::enum_<JointType>(m, "JointType", "Kind of a joint")
      .value("revolute", JointType::revolute)
      .value("continuous", JointType::continuous)
      .value("prismatic", JointType::prismatic)
      .value("fixed", JointType::fixed);

  py::class_<Mimic>(m, "Mimic", "q_this = multiplier * q_source + offset (SI units)")
      .def_readonly("source_joint", &Mimic::source_joint, "index into Model.joints")
      .def_readonly("multiplier", &Mimic::multiplier, "q_this per unit of q_source")
      .def_readonly("offset", &Mimic::offset, "rad or m");

  py::class_<Joint>(m, "Joint", "One joint; its child frame sits at origin * motion(q)")
      .def_readonly("name", &Joint::name, "the joint's name")
      .def_readonly("type", &Joint::type, "a JointType")
      .def_readonly("parent_frame", &Joint::parent_frame, "index into Model.frames")
      .def_readonly("child_frame", &Joint::child_frame, "index into Model.frames")
      .def_property_readonly(
          "origin", [](const Joint& j) { return Pose{j.origin}; }, "T_parent_joint at q = 0, m")
      .def_property_readonly(
          "axis", [](const Joint& j) { return to_numpy_vector(j.axis); },
          "unit axis in the joint frame")
      .def_readonly("lower", &Joint::lower, "rad or m; -inf for continuous joints")
      .def_readonly("upper", &Joint::upper, "rad or m; +inf for continuous joints")
      .def_readonly("mimic", &Joint::mimic, "a Mimic, or None")
      .def_readonly("q_index", &Joint::q_index, "index into q; -1 for fixed and mimic joints")
      .def("moves", &Joint::moves, "True unless the joint is fixed")
      .def("__repr__", [](const Joint& j) {
        return fmt::format("Joint('{}', {})", j.name, to_string(j.type));
      });

  py::class_<Frame>(m, "Frame", "One frame (a URDF link); frame 0 is the root")
      .def_readonly("name", &Frame::name, "the frame's (link's) name")
      .def_readonly("parent_joint", &Frame::parent_joint, "-1 for the root")
      .def_readonly("parent_frame", &Frame::parent_frame, "-1 for the root")
      .def("__repr__", [](const Frame& f) { return fmt::format("Frame('{}')", f.name); });

  py::class_<Parameter>(m, "Parameter", "A named model parameter with its SI value")
      .def_readonly("name", &Parameter::name, "e.g. 'L1'")
      .def_readonly("value", &Parameter::value, "SI: m or rad")
      .def_readonly("unit", &Parameter::unit, "'m', 'rad' or ''")
      .def("__repr__", [](const Parameter& p) {
        return fmt::format("Parameter('{}', {} {})", p.name, p.value, p.unit);
      });

  py::class_<Model>(m, "Model", "Immutable robot description: frames and joints, parents first")
      .def_property_readonly("name", &Model::name, "the model's name")
      .def_property_readonly("frames", &Model::frames, "list of Frame, root first")
      .def_property_readonly("joints", &Model::joints, "list of Joint, parents first")
      .def_property_readonly("parameters", &Model::parameters, "list of Parameter (SI)")
      .def("dof", &Model::dof, "number of degrees of freedom: the size of q")
      .def("dof_joint", &Model::dof_joint, py::arg("i"), "index into joints of the joint of q[i]")
      .def("dof_names", &Model::dof_names, "names of the joints of q, in q order")
      .def("frame_names", &frame_names, "names of the frames, in index order")
      .def("tool_frame", &Model::tool_frame, "the default tool frame: the last frame")
      .def("frame_index", &Model::frame_index, py::arg("name"),
           "index of the frame `name`; armkin.Error listing the frames if none")
      .def("joint_index", &Model::joint_index, py::arg("name"),
           "index into joints of the joint `name`; armkin.Error if none")
      .def("find_frame", &Model::find_frame, py::arg("name"), "index of the frame `name`, or None")
      .def("find_joint", &Model::find_joint, py::arg("name"), "index of the joint `name`, or None")
      .def(
          "lower_limits", [](const Model& model) { return to_numpy_vector(model.lower_limits()); },
          "(dof,) lower limits of q, rad or m (-inf for continuous joints)")
      .def(
          "upper_limits", [](const Model& model) { return to_numpy_vector(model.upper_limits()); },
          "(dof,) upper limits of q, rad or m (+inf for continuous joints)")
      .def("__repr__", [](const Model& model) {
        return fmt::format("Model('{}', dof={}, frames={})", model.name(), model.dof(),
                           model.frames().size());
      });

  py::class_<Data>(m, "Data", "Workspace of one model; forward_kinematics fills it in place")
      .def(py::init<const Model&>(), py::arg("model"))
      .def_property_readonly(
          "T_root_frame",
          [](const Data& data) {
            py::list poses;
            for (const auto& T : data.T_root_frame) poses.append(Pose{T});
            return poses;
          },
          "pose of every frame in the root frame (a list of Pose)")
      .def_property_readonly(
          "joint_values", [](const Data& data) { return to_numpy_vector(data.joint_values); },
          "value of every joint (rad or m), mimic joints included, fixed joints 0");
}

void bind_kinematics(py::module_& m) {
  py::enum_<JacobianFrame>(m, "JacobianFrame", "Axes the Jacobian rows are expressed in")
      .value("root", JacobianFrame::root)
      .value("local", JacobianFrame::local);

  m.def(
      "check_configuration",
      [](const Model& model, QArg q, const std::string& where) {
        check_configuration(model, vector_arg(q, model.dof(), where), where);
      },
      py::arg("model"), py::arg("q"), py::arg("where") = "configuration",
      "Raises armkin.Error unless q has model.dof() finite entries");
  m.def(
      "forward_kinematics",
      [](const Model& model, Data& data, QArg q) {
        forward_kinematics(model, data, configuration_arg(model, q, "forward_kinematics q"));
      },
      py::arg("model"), py::arg("data"), py::arg("q"),
      "Fills data.T_root_frame and data.joint_values for q (rad, m)");
  m.def(
      "relative_pose",
      // Data checks the frames against its model (an Error naming the model when out of range).
      [](const Data& data, int from, int to) { return Pose{relative_pose(data, from, to)}; },
      py::arg("data"), py::arg("from_frame"), py::arg("to_frame"),
      "Pose of frame to_frame in frame from_frame (T_from_to), after forward_kinematics");
  m.def(
      "frame_jacobian",
      [](const Model& model, const Data& data, FrameArg frame,
         const std::optional<JacobianFrame>& expressed_in) {
        const int f = frame_arg(model, frame, model.tool_frame(), "frame_jacobian frame");
        return to_numpy(frame_jacobian(model, data, f, expressed_in.value_or(JacobianFrame::root)));
      },
      py::arg("model"), py::arg("data"), py::arg("frame"), py::arg("expressed_in") = py::none(),
      "(6, dof) geometric Jacobian of a frame (name or index), rows [v; w] (m/s, rad/s per unit "
      "of q), after forward_kinematics; expressed_in: JacobianFrame.root (None) or .local");
  m.def(
      "within_limits",
      [](const Model& model, QArg q, double tolerance) {
        return within_limits(model, configuration_arg(model, q, "within_limits q"), tolerance);
      },
      py::arg("model"), py::arg("q"), py::arg("tolerance") = 1e-12,
      "True when every entry of q is within its limits, up to tolerance (rad or m)");
}

void bind_manipulability(py::module_& m) {
  py::class_<Manipulability>(m, "Manipulability",
                             "Singular values and measures of a 6 x N Jacobian and its position "
                             "block")
      .def_property_readonly(
          "singular_values",
          [](const Manipulability& mm) { return to_numpy_vector(mm.singular_values); },
          "of J, descending")
      .def_property_readonly(
          "position_singular_values",
          [](const Manipulability& mm) { return to_numpy_vector(mm.position_singular_values); },
          "of the position block, descending")
      .def_readonly("yoshikawa", &Manipulability::yoshikawa,
                    "product of the singular values (sqrt(det(J J^T)) for N >= 6)")
      .def_readonly("position_yoshikawa", &Manipulability::position_yoshikawa,
                    "the same for the position block")
      .def_readonly("condition", &Manipulability::condition, "largest / smallest singular value")
      .def_readonly("position_condition", &Manipulability::position_condition,
                    "the same for the position block")
      .def_readonly("rank", &Manipulability::rank,
                    "singular values above kSingularRelativeTolerance * largest")
      .def_readonly("position_rank", &Manipulability::position_rank,
                    "numerical rank of the position block")
      .def_readonly("singular", &Manipulability::singular,
                    "rank < min(6, N): some tool motion is lost")
      .def_readonly("position_singular", &Manipulability::position_singular,
                    "position rank below min(3, N)");
  m.attr("kSingularRelativeTolerance") = kSingularRelativeTolerance;
  m.def(
      "manipulability",
      [](JacobianArg J) {
        const RealArray a = real_array(J, "manipulability J");
        require_shape(a, {6, -1}, "(6, N)", "manipulability J");
        const auto view = a.unchecked<2>();
        Jacobian jacobian(6, a.shape(1));
        for (py::ssize_t i = 0; i < 6; ++i) {
          for (py::ssize_t j = 0; j < a.shape(1); ++j) jacobian(i, j) = view(i, j);
        }
        require_finite(jacobian, "manipulability J");
        return manipulability(jacobian);
      },
      py::arg("J"), "Measures of a (6, N) Jacobian, rows [v; w]");
}

void bind_builtins(py::module_& m) {
  py::class_<BuiltinRobot>(m, "BuiltinRobot", "One built-in robot and its parameters")
      .def_readonly("name", &BuiltinRobot::name, "e.g. 'rrp'")
      .def_readonly("description", &BuiltinRobot::description, "a few words")
      .def_readonly("defaults", &BuiltinRobot::defaults, "parameters with their SI defaults");
  m.def("builtin_robots", &builtin_robots, "every built-in robot, 'rrp' first");
  m.def(
      "make_builtin_robot",
      [](const std::string& name, const std::map<std::string, double>& overrides) {
        return make_builtin_robot(name, overrides);
      },
      py::arg("name"), py::arg("overrides") = std::map<std::string, double>{},
      "Model of the built-in robot `name` with parameter overrides (SI) by name");
}

}  // namespace

int frame_arg(const Model& model, py::handle obj, int fallback, std::string_view what) {
  if (obj.is_none()) return fallback;
  if (py::isinstance<py::str>(obj)) return model.frame_index(obj.cast<std::string>());
  if (py::isinstance<py::bool_>(obj) || !py::isinstance<py::int_>(obj)) {
    throw Error(
        fmt::format("{}: expected a frame name or index, got a {}", what,
                    py::str(py::type::handle_of(obj).attr("__name__")).cast<std::string>()));
  }
  const auto index = obj.cast<long long>();
  const auto frames = static_cast<long long>(model.frames().size());
  if (index < 0 || index >= frames) {
    throw Error(fmt::format("{}: frame index {} is out of range (expected 0 to {})", what, index,
                            frames - 1));
  }
  return static_cast<int>(index);
}

void bind_model(py::module_& m) {
  bind_model_parts(m);
  bind_kinematics(m);
  bind_manipulability(m);
  bind_builtins(m);
}

}  // namespace armkin::python
