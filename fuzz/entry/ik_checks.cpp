// Invariants of IK results, for the fuzz targets.
#include "ik_checks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

#include "../fuzz_targets.hpp"
#include "armkin/robots/rrp.hpp"

namespace armkin::fuzz {

namespace {

bool mentions_nan(const std::string& text) {
  std::string lower(text);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return lower.find("nan") != std::string::npos;
}

std::string describe(const IkResult& r) {
  return fmt::format("status {}, {} solutions, message '{}'", to_string(r.status),
                     r.solutions.size(), r.message);
}

}  // namespace

void check_ik_result(const IkResult& r, int dof) {
  const std::string what = describe(r);
  // An invalid_input message may quote the NaN it was given; every other message is an answer.
  expect(r.status == IkStatus::invalid_input || !mentions_nan(r.message),
         "the message mentions NaN: " + what);
  expect(!std::isnan(r.distance_outside) && r.distance_outside >= 0.0,
         "distance_outside is NaN or negative: " + what);
  expect(r.iterations >= 0 && r.restarts >= 0, "negative iteration or restart count: " + what);
  for (const IkSolution& s : r.solutions) {
    expect(s.q.size() == dof, "a solution of the wrong size: " + what);
    expect(s.q.allFinite(), "a solution holds a non-finite joint value: " + what);
    expect(!std::isnan(s.position_error) && s.position_error >= 0.0,
           "a NaN or negative position error: " + what);
    expect(!std::isnan(s.orientation_error) && s.orientation_error >= 0.0,
           "a NaN or negative orientation error: " + what);
  }
  const bool any_valid = std::any_of(r.solutions.begin(), r.solutions.end(),
                                     [](const IkSolution& s) { return s.valid; });
  switch (r.status) {
    case IkStatus::solved:
    case IkStatus::singular:
      expect(!r.solutions.empty() && r.solutions.front().valid,
             "ok() without a valid first solution: " + what);
      expect(r.distance_outside == 0.0, "a solved target with a distance outside: " + what);
      break;
    case IkStatus::outside_limits:
      expect(!r.solutions.empty() && !any_valid,
             "outside_limits with no solution or a valid one: " + what);
      expect(!r.message.empty(), "outside_limits without a message: " + what);
      break;
    case IkStatus::unreachable:
      // A position beyond the workspace says by how much; a reachable position in an
      // orientation the arm cannot take (the closed forms) says so in its message.
      expect(r.distance_outside > 0.0 || r.message.find("orientation") != std::string::npos,
             "unreachable without a distance outside: " + what);
      expect(!r.message.empty(), "unreachable without a message: " + what);
      break;
    case IkStatus::not_converged:
      expect(!r.solutions.empty(), "not_converged without a best approach: " + what);
      expect(!r.message.empty(), "not_converged without a message: " + what);
      break;
    case IkStatus::invalid_input:
      expect(r.solutions.empty(), "invalid_input with solutions: " + what);
      expect(!r.message.empty(), "invalid_input without a message: " + what);
      break;
  }
}

void check_rrp_result(const RrpIk& ik, const IkResult& r, const Eigen::Vector3d& target) {
  check_ik_result(r, 3);
  const std::string what = describe(r);
  expect((r.status == IkStatus::invalid_input) == !target.allFinite(),
         "invalid_input does not match a non-finite target: " + what);
  if (r.status == IkStatus::unreachable) {
    expect(r.solutions.empty(), "unreachable with solutions: " + what);
  }
  const RrpParameters& p = ik.parameters();
  const Eigen::Vector3d target_base = ik.structure().T_root_base.inverse() * target;
  // The scale of the problem: rounding in the closed form is relative to it.
  const double scale = std::max({1.0, target_base.stableNorm(), std::abs(p.L1), std::abs(p.L2),
                                 std::abs(p.d_lower), std::abs(p.d_upper)});
  for (const IkSolution& s : r.solutions) {
    if (!s.valid) continue;
    const double tol = 1e-12;
    const double t2 = ik.structure().theta2_offset + ik.structure().theta2_sign * s.q[1];
    expect(s.q[0] >= p.theta1_lower - tol && s.q[0] <= p.theta1_upper + tol &&
               t2 >= p.theta2_lower - 1e-9 && t2 <= p.theta2_upper + 1e-9 &&
               s.q[2] >= p.d_lower - tol && s.q[2] <= p.d_upper + tol,
           fmt::format("a valid solution outside the limits: q = ({}, {}, {}), theta2 = {}; "
                       "limits theta1 [{}, {}], theta2 [{}, {}], d [{}, {}]: {}",
                       s.q[0], s.q[1], s.q[2], t2, p.theta1_lower, p.theta1_upper, p.theta2_lower,
                       p.theta2_upper, p.d_lower, p.d_upper, what));
    if (!r.ok()) continue;
    const Eigen::Vector3d q_canonical(s.q[0], t2, s.q[2]);
    const double error = (rrp_tool_position(p, q_canonical) - target_base).stableNorm();
    expect(error <= 1e-9 * scale,
           fmt::format("a valid solution misses the target by {} m (scale {} m): {}", error, scale,
                       what));
    expect(std::abs(s.position_error - error) <= 1e-9 * scale,
           "position_error disagrees with FK: " + what);
  }
}

void check_numeric_result(const NumericIk& ik, const IkResult& r, const IkTarget& target) {
  check_ik_result(r, ik.model().dof());
  const std::string what = describe(r);
  const NumericIkOptions& o = ik.options();
  expect(r.iterations <= o.max_iterations, "more iterations than the budget: " + what);
  expect(r.restarts <= o.max_restarts, "more restarts than the budget: " + what);
  if (r.status == IkStatus::solved) {
    const IkSolution& s = r.solutions.front();
    expect(s.position_error <= o.position_tolerance,
           "solved beyond the position tolerance: " + what);
    if (!target.position_only) {
      expect(s.orientation_error <= o.orientation_tolerance,
             "solved beyond the orientation tolerance: " + what);
    }
    expect(static_cast<int>(r.solutions.size()) <= std::max(1, o.max_solutions),
           "more solutions than max_solutions: " + what);
  }
  if (r.status == IkStatus::unreachable) {
    const double distance = (target.T_root_tip.translation() - ik.chain().reach_centre()).norm();
    expect(distance > ik.chain().reach_radius(), "unreachable inside the reach sphere: " + what);
  }
}

}  // namespace armkin::fuzz
