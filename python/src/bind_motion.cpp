// armkin.JointTrajectory, armkin.plan_cartesian_path and the motion limits (motion/*.hpp).
#include "bind_motion.hpp"

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <vector>

#include "armkin/error.hpp"
#include "armkin/io/urdf_limits.hpp"
#include "armkin/motion/cartesian_path.hpp"
#include "armkin/motion/joint_trajectory.hpp"
#include "arrays.hpp"
#include "bindings.hpp"
#include "typed.hpp"

namespace armkin::python {

namespace {

/// A per-joint limit: one number for every joint or a sequence of dof numbers.
Eigen::VectorXd limit_arg(py::handle obj, int dof, std::string_view what) {
  if (py::isinstance<py::float_>(obj) || py::isinstance<py::int_>(obj)) {
    return Eigen::VectorXd::Constant(dof, obj.cast<double>());
  }
  return vector_arg(obj, dof, what, /*finite=*/false);  // inf: no limit
}

/// Rows of an (N, dof) array as waypoints.
std::vector<Eigen::VectorXd> waypoints_arg(py::handle obj) {
  const RealArray a = real_array(obj, "waypoints");
  require_shape(a, {-1, -1}, "(N, dof)", "waypoints");
  const auto view = a.unchecked<2>();
  std::vector<Eigen::VectorXd> out(static_cast<size_t>(a.shape(0)), Eigen::VectorXd(a.shape(1)));
  for (py::ssize_t k = 0; k < a.shape(0); ++k) {
    for (py::ssize_t i = 0; i < a.shape(1); ++i) out[static_cast<size_t>(k)][i] = view(k, i);
  }
  return out;
}

/// (q, qd, qdd) at each time of `times` as three (len(times), dof) arrays.
Arrays3 sample_many(const JointTrajectory& traj, Times times) {
  const RealArray t = real_array(times, "t");
  require_shape(t, {-1}, "(N,)", "t");
  const auto view = t.unchecked<1>();
  const py::ssize_t n = t.shape(0), dof = traj.dof();
  py::array_t<double> q = new_array({n, dof}), qd = new_array({n, dof}), qdd = new_array({n, dof});
  double* pq = q.mutable_data();
  double* pv = qd.mutable_data();
  double* pa = qdd.mutable_data();
  for (py::ssize_t k = 0; k < n; ++k) {
    if (!std::isfinite(view(k))) {  // a bad time: NaN rows, and the batch goes on
      for (py::array_t<double>* a : {&q, &qd, &qdd}) nan_row(mutable_rows(*a), k);
      continue;
    }
    traj.evaluate(view(k), Eigen::Map<Eigen::VectorXd>(pq + k * dof, dof),
                  Eigen::Map<Eigen::VectorXd>(pv + k * dof, dof),
                  Eigen::Map<Eigen::VectorXd>(pa + k * dof, dof));
  }
  return {py::make_tuple(q, qd, qdd)};
}

}  // namespace

void bind_motion(py::module_& m) {
  m.def(
      "default_motion_limits",
      [](const Model& model, LimitArgOrNone velocity) -> Arrays3 {
        const Eigen::VectorXd v =
            velocity.is_none() ? Eigen::VectorXd() : limit_arg(velocity, model.dof(), "velocity");
        const JointMotionLimits l = default_motion_limits(model, v);
        return {py::make_tuple(to_numpy_vector(l.velocity), to_numpy_vector(l.acceleration),
                               to_numpy_vector(l.jerk))};
      },
      py::arg("model"), py::arg("velocity") = py::none(),
      "(velocity, acceleration, jerk) limits per joint: the given speeds (default 1 rad/s, "
      "0.5 m/s), acceleration 5x and jerk 50x the speed (units/s^2, units/s^3)");
  m.def(
      "urdf_velocity_limits",
      [](const std::string& path, const Model& model) {
        return to_numpy_vector(urdf_velocity_limits_file(path, model));
      },
      py::arg("path"), py::arg("model"),
      "The URDF's <limit velocity> of each joint of model (rad/s, m/s; inf where none)");

  py::class_<JointTrajectory>(m, "JointTrajectory",
                              "Joint motion through waypoints, at rest at each, evaluated at any "
                              "time (SI: rad, m, s)")
      .def(py::init([](QRows waypoints, LimitArg velocity, LimitArg acceleration, LimitArg jerk,
                       const std::string& profile, double duration, const Model* model) {
             const std::vector<Eigen::VectorXd> w = waypoints_arg(waypoints);
             const int dof = w.empty() ? 0 : static_cast<int>(w[0].size());
             JointMotionLimits limits{limit_arg(velocity, dof, "velocity"),
                                      limit_arg(acceleration, dof, "acceleration"),
                                      limit_arg(jerk, dof, "jerk")};
             JointTrajectoryOptions options;
             options.profile = parse_trajectory_profile(profile);
             options.duration = duration;
             return JointTrajectory::plan(w, limits, options, model);
           }),
           py::arg("waypoints"), py::arg("velocity"), py::arg("acceleration"),
           py::arg("jerk") = std::numeric_limits<double>::infinity(), py::arg("profile") = "jerk",
           py::arg("duration") = 0.0, py::arg("model") = nullptr,
           "Plans through waypoints ((N, dof) array) under per-joint limits (a number or dof "
           "numbers); profile 'jerk', 'trapezoid' or 'quintic' (duration: its total time, 0 for "
           "the shortest). With a model, waypoints must be within its joint limits.")
      .def_property_readonly("dof", &JointTrajectory::dof, "joint values per sample")
      .def_property_readonly("duration", &JointTrajectory::duration, "total time, s")
      .def_property_readonly(
          "waypoint_times",
          [](const JointTrajectory& t) {
            return to_numpy_vector(Eigen::Map<const Eigen::VectorXd>(
                t.waypoint_times().data(), static_cast<Eigen::Index>(t.waypoint_times().size())));
          },
          "time each waypoint is reached, s")
      .def(
          "sample",
          [](const JointTrajectory& t, double time) -> Arrays4 {
            Eigen::VectorXd q(t.dof()), qd(t.dof()), qdd(t.dof()), qddd(t.dof());
            t.evaluate(time, q, qd, qdd, qddd);
            return {py::make_tuple(to_numpy_vector(q), to_numpy_vector(qd), to_numpy_vector(qdd),
                                   to_numpy_vector(qddd))};
          },
          py::arg("t"), "(q, qd, qdd, jerk) at time t (s, clamped to [0, duration])")
      .def("sample_many", &sample_many, py::arg("t"),
           "(q, qd, qdd) as (len(t), dof) arrays at each time of t (s); NaN rows for a NaN time")
      .def(
          "sample_times",
          [](const JointTrajectory& t, double rate) {
            const std::vector<double> times = t.sample_times(rate);
            return to_numpy_vector(Eigen::Map<const Eigen::VectorXd>(
                times.data(), static_cast<Eigen::Index>(times.size())));
          },
          py::arg("rate_hz"), "0, 1/rate, ... and the duration last");

  py::class_<CartesianTrajectory>(m, "CartesianTrajectory",
                                  "Samples of a tool path: t (s), q, qd, qdd ((N, dof) arrays)")
      .def_property_readonly("t",
                             [](const CartesianTrajectory& c) {
                               return to_numpy_vector(Eigen::Map<const Eigen::VectorXd>(
                                   c.t.data(), static_cast<Eigen::Index>(c.t.size())));
                             })
      .def_property_readonly("q",
                             [](const CartesianTrajectory& c) { return to_numpy(c.q.transpose()); })
      .def_property_readonly(
          "qd", [](const CartesianTrajectory& c) { return to_numpy(c.qd.transpose()); })
      .def_property_readonly(
          "qdd", [](const CartesianTrajectory& c) { return to_numpy(c.qdd.transpose()); })
      .def_property_readonly(
          "status", [](const CartesianTrajectory& c) { return std::string(to_string(c.status)); },
          "ok, unreachable, outside_limits, singular or branch_change")
      .def_property_readonly(
          "waypoint_times",
          [](const CartesianTrajectory& c) {
            return to_numpy_vector(Eigen::Map<const Eigen::VectorXd>(
                c.waypoint_times.data(), static_cast<Eigen::Index>(c.waypoint_times.size())));
          },
          "s: 0, then when each waypoint is reached (a blended corner: the middle of its arc)")
      .def_readonly("stop_sample", &CartesianTrajectory::stop_sample,
                    "index of the sample where the path stopped")
      .def_readonly("stop_time", &CartesianTrajectory::stop_time, "s")
      .def_readonly("message", &CartesianTrajectory::message, "why it stopped; '' when ok");

  m.def(
      "plan_cartesian_path",
      [](const Model& model, int tool_frame, QArg q_start, PoseList poses_arg,
         LimitArgOrNone velocity, double max_speed, double max_acceleration, double rate_hz,
         bool position_only, ViaList vias_arg, double blend_radius) {
        const py::list poses(poses_arg.obj);
        std::vector<CartesianWaypoint> waypoints;
        for (size_t k = 0; k < poses.size(); ++k) {
          waypoints.push_back(
              CartesianWaypoint::line(pose_arg(poses[k], fmt::format("poses[{}]", k))));
        }
        if (!vias_arg.is_none()) {
          const py::list vias(vias_arg.obj);
          if (vias.size() != poses.size()) {
            throw Error(fmt::format(
                "plan_cartesian_path: vias has {} entries, expected one per pose ({}): None for "
                "a line, a point (3,) for an arc through it",
                vias.size(), poses.size()));
          }
          for (size_t k = 0; k < vias.size(); ++k) {
            if (vias[k].is_none()) continue;
            waypoints[k].kind = CartesianSegment::arc;
            waypoints[k].p_via_m = vector_arg(vias[k], 3, fmt::format("vias[{}]", k));
          }
        }
        const JointMotionLimits limits = default_motion_limits(
            model,
            velocity.is_none() ? Eigen::VectorXd() : limit_arg(velocity, model.dof(), "velocity"));
        CartesianOptions o;
        o.max_speed = max_speed;
        o.max_acceleration = max_acceleration;
        o.rate_hz = rate_hz;
        o.position_only = position_only;
        o.blend_radius_m = blend_radius;
        return plan_cartesian_path(model, tool_frame, vector_arg(q_start, model.dof(), "q_start"),
                                   waypoints, limits, o);
      },
      py::arg("model"), py::arg("tool_frame"), py::arg("q_start"), py::arg("poses"),
      py::arg("velocity") = py::none(), py::arg("max_speed") = 0.25,
      py::arg("max_acceleration") = 1.0, py::arg("rate_hz") = 100.0,
      py::arg("position_only") = false, py::arg("vias") = py::none(), py::arg("blend_radius") = 0.0,
      "The tool from FK(q_start) through poses (Pose or (4, 4) arrays, m), IK at every sample: a "
      "line to each, or where vias[k] is a point (3,) (m) the circular arc through it; "
      "blend_radius (m) rounds the corners between two lines without stopping there; joint speed "
      "limits velocity (default: 1 rad/s, 0.5 m/s); max_speed m/s and max_acceleration m/s^2 of "
      "the tool (also v^2/r on arcs), rate_hz samples per second");
}

}  // namespace armkin::python
