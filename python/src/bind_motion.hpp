#pragma once
// Motion over time for Python: joint trajectories, Cartesian paths, motion limits.
#include <pybind11/pybind11.h>

namespace armkin::python {

/// JointTrajectory, CartesianTrajectory, plan_cartesian_path, default_motion_limits,
/// urdf_velocity_limits.
void bind_motion(pybind11::module_& m);

}  // namespace armkin::python
