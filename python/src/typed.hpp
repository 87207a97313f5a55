#pragma once
// Typed<"text">: a Python object passed through the bindings unconverted (the binders check and
// convert it themselves, with armkin.Error messages), shown in signatures, help() and the stub
// as the Python type `text`, e.g. "numpy.ndarray[numpy.float64[dof]]" instead of "handle".
#include <pybind11/pybind11.h>

#include <cstddef>

namespace armkin::python {

namespace py = pybind11;

/// A string literal as a template argument.
template <std::size_t N>
struct TypeName {
  char text[N];
  constexpr TypeName(const char (&s)[N]) {  // NOLINT: implicit from a literal on purpose
    for (std::size_t i = 0; i < N; ++i) text[i] = s[i];
  }
};

/// A Python object (argument or result) whose signature type is `Name`.
template <TypeName Name>
struct Typed {
  py::object obj;

  operator py::handle() const { return obj; }  // NOLINT: used where a py::handle is wanted
  bool is_none() const { return obj.is_none(); }
};

// The argument types of the API, by meaning. dof: the robot's number of joint values; N: rows.
using QArg = Typed<"numpy.ndarray[numpy.float64[dof]]">;
using QArgOrNone = Typed<"numpy.ndarray[numpy.float64[dof]] | None">;
using QRows = Typed<"numpy.ndarray[numpy.float64[N, dof]]">;
using QOrRows = Typed<"numpy.ndarray[numpy.float64[dof]] | numpy.ndarray[numpy.float64[N, dof]]">;
using SeedRows =
    Typed<"numpy.ndarray[numpy.float64[dof]] | numpy.ndarray[numpy.float64[N, dof]] | None">;
using Vec3 = Typed<"numpy.ndarray[numpy.float64[3]]">;
using Vec3OrNone = Typed<"numpy.ndarray[numpy.float64[3]] | None">;
using Vec4OrNone = Typed<"numpy.ndarray[numpy.float64[4]] | None">;
using Vec6 = Typed<"numpy.ndarray[numpy.float64[6]]">;
using Vec6OrNone = Typed<"numpy.ndarray[numpy.float64[6]] | None">;
using Mat3 = Typed<"numpy.ndarray[numpy.float64[3, 3]]">;
using Mat3OrNone = Typed<"numpy.ndarray[numpy.float64[3, 3]] | None">;
using Mat4OrNone = Typed<"numpy.ndarray[numpy.float64[4, 4]] | None">;
using Rows3 = Typed<"numpy.ndarray[numpy.float64[N, 3]]">;
using Times = Typed<"numpy.ndarray[numpy.float64[N]]">;
using JacobianArg = Typed<"numpy.ndarray[numpy.float64[6, n]]">;
using PoseArg = Typed<"Pose | numpy.ndarray[numpy.float64[4, 4]]">;
using TargetArg =
    Typed<"numpy.ndarray[numpy.float64[3]] | numpy.ndarray[numpy.float64[4, 4]] | Pose | IkTarget">;
using BatchTargets =
    Typed<"numpy.ndarray[numpy.float64[N, 3]] | numpy.ndarray[numpy.float64[N, 4, 4]]">;
using FrameArg = Typed<"str | int | None">;
using LockArg = Typed<"dict[str, float] | None">;
using FrameIndexArg = Typed<"str | int">;
using LimitArg = Typed<"float | numpy.ndarray[numpy.float64[dof]]">;
using LimitArgOrNone = Typed<"float | numpy.ndarray[numpy.float64[dof]] | None">;
using NotesArg = Typed<"list[str] | None">;
using TorqueArg = Typed<
    "Callable[[float, numpy.ndarray[numpy.float64[dof]], numpy.ndarray[numpy.float64[dof]]], "
    "numpy.ndarray[numpy.float64[dof]]] | None">;
using PoseList = Typed<"list[Pose | numpy.ndarray[numpy.float64[4, 4]]]">;
using ViaList = Typed<"list[numpy.ndarray[numpy.float64[3]] | None] | None">;

// Result types that pybind11 would call "tuple", "object" or "dict".
using QAndStatus =
    Typed<"tuple[numpy.ndarray[numpy.float64[N, dof]], numpy.ndarray[numpy.int8[N]]]">;
using QOrNoneResult = Typed<"numpy.ndarray[numpy.float64[dof]] | None">;
using StatusResult = Typed<"IkStatus">;
using Arrays3 = Typed<
    "tuple[numpy.ndarray[numpy.float64], numpy.ndarray[numpy.float64], "
    "numpy.ndarray[numpy.float64]]">;
using Arrays4 = Typed<
    "tuple[numpy.ndarray[numpy.float64], numpy.ndarray[numpy.float64], "
    "numpy.ndarray[numpy.float64], numpy.ndarray[numpy.float64]]">;
using EnergyResult = Typed<"tuple[float, float]">;
using SimulationResult = Typed<"dict[str, numpy.ndarray[numpy.float64]]">;
using FloatDict = Typed<"dict[str, float]">;

/// Gives every pybind11 function and method of `scope` (a module or class, and the classes in
/// it) a text signature (`__text_signature__`, so inspect.signature works) ahead of pybind11's
/// typed one in its docstring.
void add_text_signatures(py::module_& m);

}  // namespace armkin::python

namespace pybind11::detail {

template <armkin::python::TypeName Name>
struct type_caster<armkin::python::Typed<Name>> {
  PYBIND11_TYPE_CASTER(armkin::python::Typed<Name>, const_name(Name.text));

  bool load(handle src, bool /*convert*/) {
    value.obj = reinterpret_borrow<object>(src);
    return true;
  }
  static handle cast(const armkin::python::Typed<Name>& v, return_value_policy /*policy*/,
                     handle /*parent*/) {
    return v.obj.inc_ref();
  }
};

}  // namespace pybind11::detail
