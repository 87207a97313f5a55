#pragma once
// Conversions between numpy arrays and Eigen values for the bindings, with shape and dtype checks
// that throw armkin::Error naming the argument, the expected shape and the shape that came.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Geometry>
#include <initializer_list>
#include <string>
#include <string_view>

#include "batch.hpp"

namespace armkin::python {

namespace py = pybind11;

/// A float64 numpy array that may have any strides.
using RealArray = py::array_t<double, py::array::forcecast>;

/// `obj` (a numpy array or a nested sequence of real numbers) as float64, copied only when its
/// dtype is not float64 already. Throws Error naming `what` for anything but real numbers.
RealArray real_array(py::handle obj, std::string_view what);

/// The shape of `a` as Python prints it: "(5, 3)", "(3,)", "()".
std::string shape_text(const py::array& a);

/// Throws Error unless `a` has `shape`, where -1 matches any size; `expected` is what the message
/// calls the wanted shape, e.g. "(N, 3)".
void require_shape(const py::array& a, std::initializer_list<py::ssize_t> shape,
                   std::string_view expected, std::string_view what);

/// A vector of n real numbers (shape (n,)), finite unless `finite` is false. Throws Error naming
/// `what` for another shape or a non-finite entry (the rule of single calls: docs/python.md).
Eigen::VectorXd vector_arg(py::handle obj, py::ssize_t n, std::string_view what,
                           bool finite = true);

/// Throws Error naming `what` unless every entry of v is finite.
void require_finite(const Eigen::Ref<const Eigen::MatrixXd>& v, std::string_view what);

/// Sets row i of `out` to NaN: the output row of a bad input row or of a failed solve in a batch.
void nan_row(const Rows& out, std::ptrdiff_t i);

/// Sets to NaN each row of q whose status[i] is not solved or singular (IkResult::ok()): failed
/// batch rows cannot be mistaken for solutions.
void nan_failed_rows(const Rows& q, const std::int8_t* status);

/// A rigid transform from a (4, 4) array: last row (0, 0, 0, 1), orthonormal rotation with
/// determinant +1 (within 1e-6), finite entries. Throws Error naming `what` otherwise.
Eigen::Isometry3d transform_arg(py::handle obj, std::string_view what);

/// Read-only strided view of a 2-D float64 array.
ConstRows const_rows(const RealArray& a);

/// Writable view of a C-contiguous 2-D float64 array.
Rows mutable_rows(py::array_t<double>& a);

/// A new C-contiguous float64 array of the given shape.
py::array_t<double> new_array(std::initializer_list<py::ssize_t> shape);

/// A copy of a fixed or dynamic Eigen matrix as a C-contiguous float64 array of its shape.
py::array_t<double> to_numpy(const Eigen::Ref<const Eigen::MatrixXd>& m);

/// A copy of an Eigen vector as a 1-D float64 array.
py::array_t<double> to_numpy_vector(const Eigen::Ref<const Eigen::VectorXd>& v);

}  // namespace armkin::python
