#include "arrays.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstring>

#include "armkin/error.hpp"
#include "armkin/ik/result.hpp"

namespace armkin::python {

namespace {

std::string dtype_text(const py::array& a) {
  return py::str(a.dtype()).cast<std::string>();
}

/// True when every stride is a whole number of doubles and the data is aligned for doubles.
bool aligned_doubles(const py::array& a) {
  if (reinterpret_cast<std::uintptr_t>(a.data()) % alignof(double) != 0) return false;
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    if (a.strides(i) % static_cast<py::ssize_t>(sizeof(double)) != 0) return false;
  }
  return true;
}

}  // namespace

RealArray real_array(py::handle obj, std::string_view what) {
  py::array array = py::array::ensure(obj);
  if (!array) {
    throw Error(
        fmt::format("{}: expected an array of real numbers, got a {} that numpy cannot "
                    "read as one (ragged or not numeric)",
                    what, py::str(py::type::handle_of(obj).attr("__name__")).cast<std::string>()));
  }
  const char kind = array.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw Error(fmt::format("{}: expected real numbers (a float or integer dtype), got dtype {}",
                            what, dtype_text(array)));
  }
  RealArray real = RealArray::ensure(array);
  if (!real)
    throw Error(fmt::format("{}: cannot convert dtype {} to float64", what, dtype_text(array)));
  if (!aligned_doubles(real)) {
    real = RealArray::ensure(real.attr("copy")());  // numpy's copy is C-contiguous and aligned
  }
  return real;
}

std::string shape_text(const py::array& a) {
  if (a.ndim() == 0) return "()";
  std::string text = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    if (i > 0) text += ", ";
    text += std::to_string(a.shape(i));
  }
  return text + (a.ndim() == 1 ? ",)" : ")");
}

void require_shape(const py::array& a, std::initializer_list<py::ssize_t> shape,
                   std::string_view expected, std::string_view what) {
  bool ok = a.ndim() == static_cast<py::ssize_t>(shape.size());
  py::ssize_t i = 0;
  for (const py::ssize_t size : shape) {
    if (!ok) break;
    ok = size < 0 || a.shape(i) == size;
    ++i;
  }
  if (!ok) {
    throw Error(fmt::format("{}: expected an array of shape {}, got shape {}", what, expected,
                            shape_text(a)));
  }
}

Eigen::VectorXd vector_arg(py::handle obj, py::ssize_t n, std::string_view what, bool finite) {
  const RealArray a = real_array(obj, what);
  require_shape(a, {n}, fmt::format("({},)", n), what);
  const auto view = a.unchecked<1>();
  Eigen::VectorXd v(n);
  for (py::ssize_t i = 0; i < n; ++i) v[i] = view(i);
  if (finite) require_finite(v, what);
  return v;
}

void require_finite(const Eigen::Ref<const Eigen::MatrixXd>& v, std::string_view what) {
  if (v.allFinite()) return;
  std::string values;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    values += fmt::format("{}{}", i > 0 ? ", " : "", v.data()[i]);
  }
  throw Error(fmt::format("{}: expected finite values, got [{}]", what, values));
}

void nan_row(const Rows& out, std::ptrdiff_t i) {
  for (std::ptrdiff_t j = 0; j < out.cols; ++j) out(i, j) = std::nan("");
}

void nan_failed_rows(const Rows& q, const std::int8_t* status) {
  IkResult result;  // one, outside the loop: ok() is the library's rule for a usable solution
  for (std::ptrdiff_t i = 0; i < q.rows; ++i) {
    result.status = static_cast<IkStatus>(status[i]);
    if (!result.ok()) nan_row(q, i);
  }
}

Eigen::Isometry3d transform_arg(py::handle obj, std::string_view what) {
  const RealArray a = real_array(obj, what);
  require_shape(a, {4, 4}, "(4, 4)", what);
  const auto view = a.unchecked<2>();
  Eigen::Matrix4d m;
  for (py::ssize_t i = 0; i < 4; ++i) {
    for (py::ssize_t j = 0; j < 4; ++j) m(i, j) = view(i, j);
  }
  if (!is_rigid_transform(m)) {
    throw Error(
        fmt::format("{}: expected a rigid transform (finite, orthonormal rotation with "
                    "determinant +1, last row 0 0 0 1), got\n{}",
                    what, py::str(obj).cast<std::string>()));
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.matrix() = m;
  return T;
}

ConstRows const_rows(const RealArray& a) {
  constexpr auto size = static_cast<py::ssize_t>(sizeof(double));
  return {a.data(), a.shape(0), a.shape(1), a.strides(0) / size, a.strides(1) / size};
}

Rows mutable_rows(py::array_t<double>& a) {
  return {a.mutable_data(), a.shape(0), a.shape(1)};
}

py::array_t<double> new_array(std::initializer_list<py::ssize_t> shape) {
  return py::array_t<double>(std::vector<py::ssize_t>(shape));
}

py::array_t<double> to_numpy(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  py::array_t<double> out({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  auto view = out.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) view(i, j) = m(i, j);
  }
  return out;
}

py::array_t<double> to_numpy_vector(const Eigen::Ref<const Eigen::VectorXd>& v) {
  py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
  if (v.size() > 0) std::memcpy(out.mutable_data(), v.data(), sizeof(double) * v.size());
  return out;
}

}  // namespace armkin::python
