// armkin.Pose and the rotation helpers of pose.hpp.
#include <fmt/format.h>

#include <cmath>

#include "armkin/error.hpp"
#include "armkin/pose.hpp"
#include "arrays.hpp"
#include "bindings.hpp"
#include "typed.hpp"

namespace armkin::python {

namespace {

constexpr double kTolerance = 1e-6;

/// A (3, 3) rotation matrix (orthonormal, determinant +1 within 1e-6).
Eigen::Matrix3d rotation_arg(py::handle obj, std::string_view what) {
  const RealArray a = real_array(obj, what);
  require_shape(a, {3, 3}, "(3, 3)", what);
  const auto view = a.unchecked<2>();
  Eigen::Matrix3d R;
  for (py::ssize_t i = 0; i < 3; ++i) {
    for (py::ssize_t j = 0; j < 3; ++j) R(i, j) = view(i, j);
  }
  if (!R.allFinite() ||
      (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > kTolerance ||
      std::abs(R.determinant() - 1.0) > kTolerance) {
    throw Error(fmt::format("{}: expected a rotation matrix (orthonormal, determinant +1), got\n{}",
                            what, py::str(obj).cast<std::string>()));
  }
  return R;
}

Eigen::Vector3d vector3_arg(py::handle obj, std::string_view what) {
  const Eigen::VectorXd v = vector_arg(obj, 3, what);
  if (!v.allFinite())
    throw Error(
        fmt::format("{}: expected finite values, got {}", what, py::str(obj).cast<std::string>()));
  return v;
}

/// A unit quaternion given as (x, y, z, w), as the CLI prints it.
Eigen::Quaterniond quaternion_arg(py::handle obj, std::string_view what) {
  const Eigen::VectorXd v = vector_arg(obj, 4, what);
  if (!v.allFinite() || std::abs(v.norm() - 1.0) > kTolerance) {
    throw Error(fmt::format("{}: expected a unit quaternion (x, y, z, w), got {}", what,
                            py::str(obj).cast<std::string>()));
  }
  return Eigen::Quaterniond(v[3], v[0], v[1], v[2]).normalized();
}

py::array_t<double> quaternion_xyzw(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q = quaternion_from_rotation(R);
  return to_numpy_vector(Eigen::Vector4d(q.x(), q.y(), q.z(), q.w()));
}

Pose make_pose(Mat4OrNone matrix, Vec3OrNone position, Mat3OrNone rotation, Vec3OrNone rpy,
               Vec4OrNone quaternion) {
  const int orientations =
      int(!rotation.is_none()) + int(!rpy.is_none()) + int(!quaternion.is_none());
  if (!matrix.is_none()) {
    if (!position.is_none() || orientations > 0) {
      throw Error(
          "Pose: give either a (4, 4) matrix or position/rotation/rpy/quaternion, not both");
    }
    return Pose{pose_arg(matrix, "Pose matrix")};
  }
  if (orientations > 1) throw Error("Pose: give at most one of rotation, rpy and quaternion");
  Pose pose;
  if (!position.is_none()) pose.T.translation() = vector3_arg(position, "Pose position");
  if (!rotation.is_none()) pose.T.linear() = rotation_arg(rotation, "Pose rotation");
  if (!rpy.is_none()) pose.T.linear() = rotation_from_rpy(vector3_arg(rpy, "Pose rpy"));
  if (!quaternion.is_none()) {
    pose.T.linear() = quaternion_arg(quaternion, "Pose quaternion").toRotationMatrix();
  }
  return pose;
}

}  // namespace

Eigen::Isometry3d pose_arg(py::handle obj, std::string_view what) {
  if (py::isinstance<Pose>(obj)) return obj.cast<const Pose&>().T;
  return transform_arg(obj, what);
}

void bind_pose(py::module_& m) {
  py::class_<Pose>(m, "Pose",
                   "A rigid transform T_a_b: the pose of frame b in frame a (metres). "
                   "np.asarray(pose) is its (4, 4) matrix.")
      .def(py::init(&make_pose), py::arg("matrix") = py::none(), py::kw_only(),
           py::arg("position") = py::none(), py::arg("rotation") = py::none(),
           py::arg("rpy") = py::none(), py::arg("quaternion") = py::none(),
           "From a (4, 4) matrix, or from a position (m) and one of a (3, 3) rotation, roll-pitch-"
           "yaw angles (rad) or a unit quaternion (x, y, z, w); the identity by default.")
      .def_property_readonly(
          "matrix", [](const Pose& p) { return to_numpy(p.T.matrix()); },
          "(4, 4) homogeneous matrix, m")
      .def_property_readonly(
          "position", [](const Pose& p) { return to_numpy_vector(p.T.translation()); },
          "(3,) origin of frame b in frame a, m")
      .def_property_readonly(
          "rotation", [](const Pose& p) { return to_numpy(p.T.linear()); },
          "(3, 3) rotation matrix R_a_b")
      .def_property_readonly(
          "rpy", [](const Pose& p) { return to_numpy_vector(rpy_from_rotation(p.T.linear())); },
          "(3,) roll, pitch, yaw (rad), R = Rz(yaw) Ry(pitch) Rx(roll)")
      .def_property_readonly(
          "quaternion", [](const Pose& p) { return quaternion_xyzw(p.T.linear()); },
          "(4,) unit quaternion (x, y, z, w) with w >= 0")
      .def(
          "inverse", [](const Pose& p) { return Pose{p.T.inverse(Eigen::Isometry)}; },
          "T_b_a, the inverse transform")
      .def(
          "__matmul__", [](const Pose& a, const Pose& b) { return Pose{a.T * b.T}; },
          py::is_operator(), py::arg("other"), "Composition: T_a_b @ T_b_c = T_a_c")
      .def(
          "__array__",
          [](const Pose& p, py::object dtype, py::object /*copy*/) {
            py::array matrix = to_numpy(p.T.matrix());
            return dtype.is_none() ? matrix : py::array(matrix.attr("astype")(dtype));
          },
          py::arg("dtype") = py::none(), py::arg("copy") = py::none(),
          "the (4, 4) matrix, for np.asarray(pose)")
      .def("__repr__", [](const Pose& p) {
        const Eigen::Vector3d t = p.T.translation();
        const Eigen::Vector3d rpy = rpy_from_rotation(p.T.linear());
        return fmt::format(
            "Pose(position=[{:.6g}, {:.6g}, {:.6g}] m, rpy=[{:.6g}, {:.6g}, {:.6g}] "
            "rad)",
            t.x(), t.y(), t.z(), rpy.x(), rpy.y(), rpy.z());
      });

  m.def(
      "rpy_from_rotation",
      [](Mat3 R) {
        return to_numpy_vector(rpy_from_rotation(rotation_arg(R, "rpy_from_rotation R")));
      },
      py::arg("R"), "Roll, pitch, yaw (rad) of a (3, 3) rotation, R = Rz(yaw) Ry(pitch) Rx(roll)");
  m.def(
      "rotation_from_rpy",
      [](Vec3 rpy) {
        return to_numpy(rotation_from_rpy(vector3_arg(rpy, "rotation_from_rpy rpy")));
      },
      py::arg("rpy"), "(3, 3) rotation Rz(yaw) Ry(pitch) Rx(roll) for rpy = (roll, pitch, yaw)");
  m.def(
      "quaternion_from_rotation",
      [](Mat3 R) { return quaternion_xyzw(rotation_arg(R, "quaternion_from_rotation R")); },
      py::arg("R"), "Unit quaternion (x, y, z, w), w >= 0, of a (3, 3) rotation");
  m.def(
      "rotation_distance",
      [](Mat3 A, Mat3 B) {
        return rotation_distance(rotation_arg(A, "rotation_distance A"),
                                 rotation_arg(B, "rotation_distance B"));
      },
      py::arg("A"), py::arg("B"), "Angle (rad, in [0, pi]) of the rotation taking A to B");
}

}  // namespace armkin::python
