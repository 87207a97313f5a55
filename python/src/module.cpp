// The _armkin extension module: armkin's C++ API for Python (the armkin package re-exports it).
#include <pybind11/pybind11.h>

#include "armkin/error.hpp"
#include "bind_motion.hpp"
#include "bindings.hpp"
#include "typed.hpp"

PYBIND11_MODULE(_armkin, m) {
  namespace py = pybind11;
  m.doc() = "armkin: kinematics of robot arms (SI units: m, rad), bound from C++";

  // armkin::Error (bad input) becomes armkin.Error, a ValueError, with the same message.
  py::register_exception<armkin::Error>(m, "Error", PyExc_ValueError);
  m.attr("Error").attr("__module__") = "armkin";
  m.attr("__version__") = ARMKIN_VERSION;  // the CMake project's version

  armkin::python::bind_pose(m);
  armkin::python::bind_model(m);
  armkin::python::bind_io(m);
  armkin::python::bind_ik(m);
  armkin::python::bind_robot(m);
  armkin::python::bind_dynamics(m);
  armkin::python::bind_motion(m);
  armkin::python::add_text_signatures(m);  // last: inspect.signature for every function
}
