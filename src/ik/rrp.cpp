#include "armkin/ik/rrp.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace armkin {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = 180.0 / kPi;

/// Wraps an angle to (-pi, pi].
double wrap(double angle) {
  double a = std::remainder(angle, 2.0 * kPi);
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

/// Largest |angle| (rad) given as a representation: up to it, angle + 2 pi k keeps its digits to
/// about 1e-10 rad; limits beyond it (such as +-1e16, "unlimited") are searched within it.
constexpr double kMaxRepresentation = 1e6;

/// The representations angle + 2 pi k within [lower, upper] (tolerance tol), at most `max`, in
/// increasing order; when more lie within, `max` of them from the wrapped angle up (or as near to
/// it as the limits allow). The wrapped angle alone when none is.
int representations(double angle, double lower, double upper, double tol, double* out, int max) {
  const double base = wrap(angle);
  const double lo = std::max(lower, -kMaxRepresentation) - tol;
  const double hi = std::min(upper, kMaxRepresentation) + tol;
  int count = 0;
  if (lo <= hi) {
    const double k_lo = std::ceil((lo - base) / (2.0 * kPi));
    const double k_hi = std::floor((hi - base) / (2.0 * kPi));
    const double k_start = k_hi - k_lo + 1.0 > max ? std::clamp(0.0, k_lo, k_hi - (max - 1)) : k_lo;
    for (double k = k_start; k <= k_hi && count < max; k += 1.0) {
      const double value = base + 2.0 * kPi * k;
      if (value < lo || value > hi) continue;  // rounding at either end
      out[count++] = std::clamp(value, lower, upper);
    }
  }
  if (count == 0) out[count++] = base;
  return count;
}

/// Distance from x to the interval [lo, hi] (0 inside).
double distance_to(double x, double lo, double hi) {
  return x < lo ? lo - x : (x > hi ? x - hi : 0.0);
}

struct Branch {
  double theta1, theta2, reach;  // reach = L2 + d (negative when the boom is reversed)
};

}  // namespace

RrpIk::RrpIk(const RrpParameters& parameters) : RrpIk(RrpStructure{parameters}) {}

RrpIk::RrpIk(const RrpStructure& structure)
    : structure_(structure),
      p_(structure.parameters),
      canonical_(structure.theta2_offset == 0.0 && structure.theta2_sign == 1.0 &&
                 structure.T_root_base.isApprox(Eigen::Isometry3d::Identity(), 0.0)) {
  p_.validate();
}

IkResult RrpIk::solve(const Eigen::Vector3d& p_root_tool,
                      const std::optional<Eigen::Vector3d>& seed) const {
  IkResult result;
  solve(p_root_tool, result, seed);
  return result;
}

void RrpIk::solve(const Eigen::Vector3d& p_root_tool, IkResult& result,
                  const std::optional<Eigen::Vector3d>& seed) const {
  if (canonical_) return solve_canonical(p_root_tool, seed, result);
  const auto& s = structure_;
  std::optional<Eigen::Vector3d> seed_c;
  if (seed)
    seed_c = Eigen::Vector3d((*seed)[0], s.theta2_offset + s.theta2_sign * (*seed)[1], (*seed)[2]);
  solve_canonical(s.T_root_base.inverse(Eigen::Isometry) * p_root_tool, seed_c, result);
  for (auto& solution : result.solutions) {
    solution.q[1] = s.theta2_sign * (solution.q[1] - s.theta2_offset);
  }
}

void RrpIk::solve_canonical(const Eigen::Vector3d& target,
                            const std::optional<Eigen::Vector3d>& seed, IkResult& result) const {
  // Every field of result is overwritten; its solutions and message keep their storage.
  result.status = IkStatus::invalid_input;
  result.message.clear();
  result.distance_outside = 0.0;
  result.iterations = 0;
  result.restarts = 0;
  size_t count = 0;  // solutions written so far, over result's own
  if (!target.allFinite()) {
    result.solutions.clear();
    result.status = IkStatus::invalid_input;
    result.message =
        fmt::format("target ({}, {}, {}) m is not finite", target.x(), target.y(), target.z());
    return;
  }
  const bool seed_ok = seed && seed->allFinite();

  // Target relative to the shoulder: horizontal distance h, height dz, distance r.
  double h = std::hypot(target.x(), target.y());
  const double dz = target.z() - p_.L1;
  const double r = std::hypot(h, dz);
  const double reach_lo = p_.L2 + p_.d_lower;
  const double reach_hi = p_.L2 + p_.d_upper;
  const double tol = kTolerance * std::max(1.0, reach_hi);

  // Candidate boom reaches: +r always, -r when the boom may reverse through the shoulder.
  double reaches[2];
  int reach_count = 0;
  double outside = distance_to(r, reach_lo, reach_hi);
  if (outside <= tol) reaches[reach_count++] = std::clamp(r, reach_lo, reach_hi);
  if (r > tol && reach_lo < 0.0) {
    const double out_neg = distance_to(-r, reach_lo, reach_hi);
    if (out_neg <= tol) reaches[reach_count++] = std::clamp(-r, reach_lo, reach_hi);
    outside = std::min(outside, out_neg);
  }
  if (reach_count == 0) {
    result.solutions.clear();
    result.status = IkStatus::unreachable;
    result.distance_outside = outside;
    const bool inside = r < reach_lo;
    result.message = fmt::format(
        "target is {:.6g} mm {} the workspace: its distance from the shoulder is {:.6g} mm, the "
        "boom reaches from {:.6g} mm to {:.6g} mm",
        outside * 1e3, inside ? "inside the inner sphere of" : "beyond the outer sphere of",
        r * 1e3, reach_lo * 1e3, reach_hi * 1e3);
    return;
  }

  const bool on_axis = h <= tol;
  const bool at_shoulder = r <= tol;
  double theta1_free = seed_ok ? (*seed)[0] : 0.0;
  theta1_free = std::clamp(theta1_free, p_.theta1_lower, p_.theta1_upper);
  const double theta2_free =
      std::clamp(seed_ok ? (*seed)[1] : 0.0, p_.theta2_lower, p_.theta2_upper);
  if (on_axis) h = 0.0;
  const double theta1 = on_axis ? theta1_free : std::atan2(-target.x(), target.y());

  Branch branches[4];
  int branch_count = 0;
  for (int i = 0; i < reach_count; ++i) {
    const double reach = reaches[i];
    if (at_shoulder) {
      branches[branch_count++] = {theta1, theta2_free, reach};
      continue;
    }
    // With reach > 0, the boom direction is (cos t2 at azimuth t1, sin t2); reversed otherwise.
    const double theta2 = reach > 0.0 ? std::atan2(dz, h) : std::atan2(-dz, -h);
    branches[branch_count++] = {theta1, theta2, reach};
    if (!on_axis) branches[branch_count++] = {theta1 + kPi, kPi - theta2, reach};
  }

  const double lim_tol = 1e-12;
  for (int b = 0; b < branch_count; ++b) {
    double t1[4], t2[4];
    const int n1 =
        representations(branches[b].theta1, p_.theta1_lower, p_.theta1_upper, lim_tol, t1, 4);
    const int n2 =
        representations(branches[b].theta2, p_.theta2_lower, p_.theta2_upper, lim_tol, t2, 4);
    // The reach lies within [L2 + d_min, L2 + d_max]; clamping d removes the rounding of
    // reach - L2, which for a long boom (L2 >> d) can be as large as the whole d range.
    const double d = std::clamp(branches[b].reach - p_.L2, p_.d_lower, p_.d_upper);
    for (int i = 0; i < n1; ++i) {
      for (int j = 0; j < n2; ++j) {
        if (count == result.solutions.size()) result.solutions.emplace_back();
        IkSolution& s = result.solutions[count++];
        s.q = Eigen::Vector3d(t1[i], t2[j], d);  // no allocation once s.q has 3 entries
        s.orientation_error = 0.0;
        // The joint farthest outside its limits (rad or m) and by how much; none: valid.
        const double excess[3] = {std::max({p_.theta1_lower - t1[i], t1[i] - p_.theta1_upper, 0.0}),
                                  std::max({p_.theta2_lower - t2[j], t2[j] - p_.theta2_upper, 0.0}),
                                  std::max({p_.d_lower - d, d - p_.d_upper, 0.0})};
        const int worst = static_cast<int>(std::max_element(excess, excess + 3) - excess);
        s.valid = excess[worst] <= lim_tol;
        if (s.valid) {  // within the tolerance: onto the limits (an angle that had no copy there)
          s.q[0] = std::clamp(t1[i], p_.theta1_lower, p_.theta1_upper);
          s.q[1] = std::clamp(t2[j], p_.theta2_lower, p_.theta2_upper);
        }
        s.limit_joint = s.valid ? -1 : worst;
        s.limit_excess = s.valid ? 0.0 : excess[worst];
        s.singular = at_shoulder || on_axis;  // a free joint took the seed's value
        const Eigen::Vector3d miss = rrp_tool_position(p_, s.q) - target;
        s.position_error = std::hypot(miss.x(), miss.y(), miss.z());  // no overflow on huge arms
      }
    }
  }
  result.solutions.resize(count);

  // Valid solutions first; among them, nearest to the seed when there is one. Stable: the branch
  // order above breaks ties. An insertion sort by rotations (at most 64 solutions; no buffer to
  // allocate, unlike std::stable_sort), in the order std::stable_sort gives.
  auto seed_distance = [&](const IkSolution& s) {
    return seed_ok ? (s.q - *seed).squaredNorm() : 0.0;
  };
  auto before = [&](const IkSolution& a, const IkSolution& b) {
    if (a.valid != b.valid) return a.valid;
    return a.valid && seed_distance(a) < seed_distance(b);
  };
  const auto first = result.solutions.begin();
  for (auto it = first + 1; it < result.solutions.end(); ++it) {
    auto at = it;
    while (at != first && before(*it, *(at - 1))) --at;
    if (at != it) std::rotate(at, it, it + 1);
  }

  if (!result.solutions.front().valid) {
    const IkSolution& s = result.solutions.front();
    result.status = IkStatus::outside_limits;
    result.message = fmt::format(
        "target is reachable only outside the joint limits (closest: theta1 = {:.6g} deg, "
        "theta2 = {:.6g} deg, d = {:.6g} mm; limits theta1 [{:.6g}, {:.6g}] deg, theta2 "
        "[{:.6g}, {:.6g}] deg, d [{:.6g}, {:.6g}] mm)",
        s.q[0] * kDeg + 0.0, s.q[1] * kDeg + 0.0, s.q[2] * 1e3 + 0.0, p_.theta1_lower * kDeg,
        p_.theta1_upper * kDeg, p_.theta2_lower * kDeg, p_.theta2_upper * kDeg, p_.d_lower * 1e3,
        p_.d_upper * 1e3);
  } else if (at_shoulder) {
    result.status = IkStatus::singular;
    result.message =
        "target is at the shoulder with the boom fully retracted (L2 + d = 0): theta1 and theta2 "
        "are free and take the seed values (or 0)";
  } else if (on_axis) {
    result.status = IkStatus::singular;
    result.message = "target is on the base axis: theta1 is free and takes the seed value (or 0)";
  } else {
    result.status = IkStatus::solved;
  }
}

}  // namespace armkin
