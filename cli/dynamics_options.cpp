#include "dynamics_options.hpp"

#include <fmt/format.h>

#include "armkin/dynamics/payload.hpp"
#include "armkin/error.hpp"

namespace armkin::cli {

void add_dynamics_options(CLI::App& app, DynamicsOptions& options) {
  app.add_option("--payload", options.payload,
                 "a point mass fixed to the tool: MASS (kg) and optionally its centre CX CY CZ in "
                 "the tool frame (--length units)")
      ->expected(1, 4)
      ->type_name("KG [X Y Z]");
  app.add_option("--gravity", options.gravity,
                 "gravity in the root frame, m/s^2 (default 0 0 -9.81)")
      ->expected(3)
      ->allow_extra_args(false)  // exactly three: joint values may follow
      ->type_name("GX GY GZ");
}

void add_wrench_option(CLI::App& app, std::vector<double>& wrench) {
  app.add_option("--wrench", wrench,
                 "what the environment applies to the tool: force FX FY FZ (N) and moment TX TY "
                 "TZ (N m) about the tool origin, root axes (default none)")
      ->expected(6)
      ->allow_extra_args(false)  // exactly six: joint values may follow
      ->type_name("F T");
}

Eigen::Matrix<double, 6, 1> wrench_of(const std::vector<double>& wrench) {
  Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();
  if (wrench.empty()) return w;
  for (int i = 0; i < 6; ++i) w[i] = wrench[static_cast<size_t>(i)];
  if (!w.allFinite()) {
    throw Error("--wrench: expected six finite numbers (force N, moment N m, root axes)");
  }
  return w;
}

Model dynamics_model(const Model& model, const DynamicsOptions& options, const Units& units) {
  if (!model.has_inertias()) {
    throw Error(
        fmt::format("model '{}' has no inertias (no link has an <inertial>): expected a "
                    "model with masses for the dynamics",
                    model.name()));
  }
  if (options.payload.empty()) return model;
  if (options.payload.size() != 1 && options.payload.size() != 4) {
    throw Error(fmt::format("--payload: expected MASS or MASS X Y Z, got {} values",
                            options.payload.size()));
  }
  Inertia payload;
  payload.mass = options.payload[0];
  if (options.payload.size() == 4) {
    for (int i = 0; i < 3; ++i) payload.com[i] = units.length_to_si(options.payload[1 + i]);
  }
  return with_payload(model, payload);
}

Eigen::Vector3d gravity_of(const DynamicsOptions& options) {
  if (options.gravity.empty()) return {0.0, 0.0, -9.81};
  const Eigen::Vector3d g(options.gravity[0], options.gravity[1], options.gravity[2]);
  if (!g.allFinite()) throw Error("--gravity: expected three finite numbers (m/s^2)");
  return g;
}

std::vector<std::string> joint_columns(const Model& model, const std::string& prefix) {
  std::vector<std::string> names;
  for (const auto& name : model.dof_names()) names.push_back(prefix + name);
  return names;
}

std::string torque_unit(const Joint& joint) {
  return joint.type == JointType::prismatic ? "N" : "N m";
}

}  // namespace armkin::cli
