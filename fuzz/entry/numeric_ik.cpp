// Fuzz target "numeric_ik": NumericIk::solve on a few chains (the RRP arm, the UR5, a planar 3R,
// and a chain with zero-length links, a mimic joint, a continuous joint and an unbounded boom)
// with fuzzed options, targets (reachable, far, singular, non-finite, not a rotation), weights
// and seeds.
#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "../fuzz_input.hpp"
#include "../fuzz_targets.hpp"
#include "armkin/error.hpp"
#include "armkin/ik/numeric.hpp"
#include "armkin/io/dh.hpp"
#include "armkin/robots/dh_arms.hpp"
#include "armkin/robots/planar.hpp"
#include "armkin/robots/rrp.hpp"
#include "fuzzed_pose.hpp"
#include "ik_checks.hpp"

namespace armkin::fuzz {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Zero-length links, a mimic joint, a continuous joint and a prismatic joint without bounds.
Model odd_chain() {
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d up = I;
  up.translation() = Eigen::Vector3d(0, 0, 0.2);
  ModelBuilder b("odd", "base");
  b.add_joint("spin", JointType::continuous, "base", "l1", I, Eigen::Vector3d::UnitZ());
  b.add_joint("tilt", JointType::revolute, "l1", "l2", I, Eigen::Vector3d::UnitX(), -1.0, 1.0);
  b.add_joint("twin", JointType::revolute, "l2", "l3", I, Eigen::Vector3d::UnitX(), -0.5, 0.5);
  b.add_joint("slide", JointType::prismatic, "l3", "l4", up, Eigen::Vector3d(0, 1, 1), -kInf, kInf);
  b.add_joint("tool_joint", JointType::fixed, "l4", "tool", I);
  b.set_mimic("twin", "tilt", -0.5, 0.1);
  return std::move(b).build();
}

const std::vector<Model>& models() {
  static const std::vector<Model> all = {
      make_rrp_model(), make_dh_model(ur5_dh_table()),
      make_dh_model(planar_dh_table("planar3r", {0.3, 0.2, 0.1})), odd_chain()};
  return all;
}

NumericIkOptions fuzzed_options(FuzzInput& in) {
  NumericIkOptions o;
  o.max_iterations = in.integer(0, 400);
  o.max_restarts = in.integer(-1, 20);
  o.max_attempt_iterations = in.integer(0, 100);
  switch (in.integer(0, 3)) {
    case 0:
      break;  // the default time cap
    case 1:
      o.max_time_s = kInf;
      break;
    case 2:
      o.max_time_s = 1e-9;
      break;
    default:
      o.max_time_s = in.any_double(1e-3);
      break;
  }
  if (in.flag()) o.position_tolerance = in.any_double(o.position_tolerance);
  if (in.flag()) o.orientation_tolerance = in.any_double(o.orientation_tolerance);
  if (in.flag()) o.convergence_tolerance = in.any_double(o.convergence_tolerance);
  o.rng_seed = in.bits64();
  o.all_solutions = in.flag();
  o.max_solutions = in.integer(0, 6);
  if (in.flag()) o.distinct_distance = in.any_double(o.distinct_distance);
  return o;
}

}  // namespace

void fuzz_numeric_ik(const std::uint8_t* data, std::size_t size) {
  FuzzInput in(data, size);
  const Model& model = models()[static_cast<size_t>(in.integer(0, 3))];
  const NumericIkOptions options = fuzzed_options(in);
  std::optional<NumericIk> ik;
  try {
    ik.emplace(model, model.tool_frame(), options);
  } catch (const Error&) {
    return;  // bad options are refused, with a message
  }
  const int dof = model.dof();

  IkTarget target;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  switch (in.integer(0, 2)) {
    case 0: {  // the pose of a configuration (within limits or not)
      Eigen::VectorXd q = ik->default_seed();
      for (int i = 0; i < dof; ++i) q[i] = in.any_double(q[i], 4.0);
      if (tool_pose(model, q, T)) break;
      [[fallthrough]];
    }
    case 1:
      T.linear() = fuzzed_rotation(in);
      T.translation() = Eigen::Vector3d(in.any_double(0.3), in.any_double(0.3), in.any_double(0.3));
      break;
    default:  // far outside the reach, or just outside it
      T.linear() = fuzzed_rotation(in);
      T.translation() = ik->chain().reach_centre() +
                        Eigen::Vector3d(in.uniform(-1, 1), in.uniform(-1, 1), 1.0).normalized() *
                            in.any_double(ik->chain().reach_radius());
      break;
  }
  target.T_root_tip = T;
  target.position_only = in.flag();
  if (in.flag()) {
    for (int i = 0; i < 6; ++i) target.weights[i] = in.flag() ? in.any_double(1.0) : 0.0;
  }

  std::optional<Eigen::VectorXd> seed;
  if (in.flag()) {
    seed = ik->default_seed();
    for (int i = 0; i < dof; ++i) (*seed)[i] = in.any_double((*seed)[i], 4.0);
  }

  const IkResult result = ik->solve(target, seed ? &*seed : nullptr);
  check_numeric_result(*ik, result, target);
  const bool seed_bad = seed && !seed->allFinite();
  if (!target.T_root_tip.matrix().allFinite() || seed_bad) {
    expect(result.status == IkStatus::invalid_input,
           fmt::format("a non-finite target or seed gave status {}", to_string(result.status)));
  }
  // The same input gives the same result bit for bit when no time cap can cut it short.
  if (options.max_time_s == kInf) {
    const IkResult again = ik->solve(target, seed ? &*seed : nullptr);
    bool same = again.status == result.status && again.solutions.size() == result.solutions.size();
    for (size_t i = 0; same && i < result.solutions.size(); ++i) {
      same = again.solutions[i].q == result.solutions[i].q;
    }
    expect(same, "a second solve of the same input gave another result");
  }
}

}  // namespace armkin::fuzz
