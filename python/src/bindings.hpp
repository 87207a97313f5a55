#pragma once
// The pieces of the _armkin extension module: one binder per part of the C++ API, and the few
// Python-side values they share.
#include <fmt/format.h>
#include <pybind11/pybind11.h>

#include <Eigen/Geometry>
#include <string>
#include <string_view>

#include "armkin/error.hpp"
#include "armkin/ik/numeric.hpp"
#include "armkin/ik/result.hpp"
#include "armkin/model.hpp"

namespace armkin::python {

namespace py = pybind11;

/// Python's armkin.Pose: a rigid transform T_a_b (m), with position, rotation, rpy, quaternion.
struct Pose {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
};

/// Pose, rotation helpers (pose.hpp).
void bind_pose(py::module_& m);
/// Model, Data, forward kinematics, Jacobians, limits, manipulability, built-in robots.
void bind_model(py::module_& m);
/// URDF and DH loading.
void bind_io(py::module_& m);
/// IkStatus, IkResult, the RRP solver and its batches, the numerical solver.
void bind_ik(py::module_& m);
/// The high-level Robot class.
void bind_robot(py::module_& m);
/// Dynamics methods on Robot (after bind_robot).
void bind_dynamics(py::module_& m);

/// The armkin.IkStatus member (an enum.IntEnum with the C++ values) of `status`.
py::object status_object(IkStatus status);

/// An armkin.Pose or a (4, 4) array as a rigid transform; throws Error naming `what` otherwise.
Eigen::Isometry3d pose_arg(py::handle obj, std::string_view what);

/// An IK target: an armkin.IkTarget, an armkin.Pose or (4, 4) array (a pose target), or a (3,)
/// array (a position-only target), in the root frame, m. Throws Error naming `what` otherwise.
IkTarget target_arg(py::handle obj, std::string_view what);

/// A frame given as a name or an index (None: `fallback`); throws Error for an unknown name or an
/// index out of range, naming `what`.
int frame_arg(const Model& model, py::handle obj, int fallback, std::string_view what);

/// `object` with the fields named by `kwargs` set through their Python setters (so with their
/// conversions); throws Error naming `type_name` for an unknown field.
template <typename T>
T with_fields(T object, const py::kwargs& kwargs, std::string_view type_name) {
  py::object ref = py::cast(&object, py::return_value_policy::reference);
  for (const auto& [key, value] : kwargs) {
    const auto name = py::str(key).template cast<std::string>();
    if (!py::hasattr(ref, name.c_str())) {
      throw Error(fmt::format("{}: unknown field '{}'", type_name, name));
    }
    ref.attr(name.c_str()) = value;
  }
  return object;
}

}  // namespace armkin::python
