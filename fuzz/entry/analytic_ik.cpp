// Fuzz target "analytic_ik": AnalyticIk (every solution, the nearest, tracking, the batch lanes)
// on the UR5, UR5e and PUMA 560 DH arms, exact or with every DH value moved by up to a tenth of the
// detection tolerance, with fuzzed targets (a configuration's pose, wrist or shoulder singular,
// fuzzed, far, non-finite, not a rotation) and seeds.
#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <vector>

#include "../fuzz_input.hpp"
#include "../fuzz_targets.hpp"
#include "armkin/data.hpp"
#include "armkin/ik/analytic.hpp"
#include "armkin/io/dh.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/pose.hpp"
#include "armkin/robots/dh_arms.hpp"
#include "fuzzed_pose.hpp"
#include "ik_checks.hpp"

namespace armkin::fuzz {

namespace {

/// The arm: one of the three tables, its values moved by up to 1e-7 when asked.
Model fuzzed_arm(FuzzInput& in, bool& exact) {
  const int which = in.integer(0, 2);
  DhTable table = which == 0 ? ur5_dh_table() : which == 1 ? ur5e_dh_table() : puma560_dh_table();
  exact = !in.flag();
  if (!exact) {
    for (DhRow& row : table.rows) {
      row.a += in.uniform(-1e-7, 1e-7);
      row.alpha += in.uniform(-1e-7, 1e-7);
      row.d += in.uniform(-1e-7, 1e-7);
      row.theta += in.uniform(-1e-7, 1e-7);
    }
  }
  return make_dh_model(table);
}

bool is_rotation(const Eigen::Matrix3d& R) {
  return R.allFinite() && (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-12 &&
         R.determinant() > 0.0;
}

/// Every solution that claims to reach T does, by FK (1e-8 m and rad); valid ones lie within the
/// limits.
void check_solutions(const Model& model, const IkResult& r, const Eigen::Isometry3d& T,
                     const char* what) {
  Data data(model);
  for (const IkSolution& s : r.solutions) {
    forward_kinematics(model, data, s.q);
    const Eigen::Isometry3d& F = data.T_root_frame[static_cast<size_t>(model.tool_frame())];
    const double position = (F.translation() - T.translation()).norm();
    const double orientation = rotation_distance(F.linear(), T.linear());
    expect(position < 1e-8 && orientation < 1e-8,
           fmt::format("{}: a solution misses the target by {:g} m, {:g} rad", what, position,
                       orientation));
    if (!s.valid) continue;
    for (int i = 0; i < model.dof(); ++i) {
      expect(s.q[i] >= model.lower_limits()[i] && s.q[i] <= model.upper_limits()[i],
             fmt::format("{}: a valid solution has joint {} outside its limits", what, i));
    }
  }
}

}  // namespace

void fuzz_analytic_ik(const std::uint8_t* data, std::size_t size) {
  FuzzInput in(data, size);
  bool exact = true;
  const Model model = fuzzed_arm(in, exact);
  const AnalyticDetection detection = detect_analytic(model, model.tool_frame());
  expect(detection.structure.has_value() || !exact,
         fmt::format("an exact arm has no closed form: {}", detection.reason));
  if (!detection.structure) return;
  const AnalyticIk ik(model, *detection.structure);
  const int dof = model.dof();

  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  switch (in.integer(0, 2)) {
    case 0: {  // the pose of a configuration, maybe wrist singular (q5 = 0) or at a fuzzed value
      Eigen::VectorXd q(dof);
      for (int i = 0; i < dof; ++i) q[i] = in.uniform(-3.2, 3.2);
      if (in.flag()) q[4] = in.flag() ? 0.0 : in.any_double(0.0, 1e-6);
      if (in.flag()) q[in.integer(0, dof - 1)] = in.any_double(0.0, 4.0);
      if (tool_pose(model, q, T)) break;
      [[fallthrough]];
    }
    case 1:  // anything, the shoulder axis included (x = y = 0)
      T.linear() = fuzzed_rotation(in);
      T.translation() = Eigen::Vector3d(in.flag() ? 0.0 : in.any_double(0.3),
                                        in.flag() ? 0.0 : in.any_double(0.3), in.any_double(0.3));
      break;
    default:  // beyond the reach, or at its edge
      T.linear() = fuzzed_rotation(in);
      T.translation() = Eigen::Vector3d(in.uniform(-1, 1), in.uniform(-1, 1), 1.0).normalized() *
                        in.any_double(1.2, 2.0);
      break;
  }
  std::optional<Eigen::VectorXd> seed;
  if (in.flag()) {
    seed = Eigen::VectorXd::Zero(dof);
    for (int i = 0; i < dof; ++i) (*seed)[i] = in.any_double(0.0, 4.0);
  }
  const Eigen::VectorXd* s = seed ? &*seed : nullptr;

  IkResult all, nearest;
  ik.solve(T, s, all);
  check_ik_result(all, dof);
  ik.solve_nearest(T, s, nearest);
  check_ik_result(nearest, dof);
  const bool finite = T.matrix().allFinite() && (!seed || seed->allFinite());
  expect(finite || all.status == IkStatus::invalid_input,
         fmt::format("a non-finite target or seed gave status {}", to_string(all.status)));
  // The nearest solution is the first of all, the status that of all.
  expect(nearest.status == all.status &&
             nearest.solutions.size() == std::min<size_t>(1, all.solutions.size()),
         fmt::format("nearest: status {} with {} solutions, all: {} with {}",
                     to_string(nearest.status), nearest.solutions.size(), to_string(all.status),
                     all.solutions.size()));
  if (!all.solutions.empty()) {
    expect(nearest.solutions[0].q == all.solutions[0].q, "the nearest is not the first of all");
  }
  // The batch lanes answer only what solve_nearest solves, with its solution (to rounding near
  // singularities); the other lanes repeat the target.
  if (ik.has_lanes()) {
    const Eigen::Isometry3d* targets[AnalyticIk::kLanes];
    const double* seeds[AnalyticIk::kLanes];
    std::vector<double> rows(static_cast<size_t>(AnalyticIk::kLanes * dof));
    double* q_rows[AnalyticIk::kLanes];
    const int n = in.integer(1, AnalyticIk::kLanes);
    for (int l = 0; l < AnalyticIk::kLanes; ++l) {
      targets[l] = &T;
      seeds[l] = seed ? seed->data() : nullptr;
      q_rows[l] = &rows[static_cast<size_t>(l * dof)];
    }
    const unsigned solved = ik.solve_nearest_lanes(targets, seeds, q_rows, n);
    expect(solved < (1u << n), "the lanes solved a lane beyond n");
    for (int l = 0; l < n; ++l) {
      if (((solved >> l) & 1u) == 0) continue;
      expect(nearest.status == IkStatus::solved,
             fmt::format("the lanes solved a target solve_nearest calls {}",
                         to_string(nearest.status)));
      if (nearest.solutions.empty()) break;
      const Eigen::Map<const Eigen::VectorXd> q(q_rows[l], dof);
      expect(q.allFinite() && (q - nearest.solutions[0].q).cwiseAbs().maxCoeff() < 1e-6,
             "the lanes' solution is not solve_nearest's");
      IkResult lane;
      lane.status = IkStatus::solved;
      lane.solutions.push_back(nearest.solutions[0]);
      lane.solutions[0].q = q;
      check_solutions(model, lane, T, "lanes");
    }
  }
  if (finite && is_rotation(T.linear())) {
    check_solutions(model, all, T, "all");
    if (seed) {
      IkResult tracked;
      ik.solve_tracking(T, *seed, tracked);
      check_ik_result(tracked, dof);
      check_solutions(model, tracked, T, "tracking");
    }
  }
  // The same input gives the same result bit for bit.
  IkResult again;
  ik.solve(T, s, again);
  bool same = again.status == all.status && again.solutions.size() == all.solutions.size();
  for (size_t i = 0; same && i < all.solutions.size(); ++i) {
    same = again.solutions[i].q == all.solutions[i].q;
  }
  expect(same, "a second solve of the same input gave another result");
}

}  // namespace armkin::fuzz
