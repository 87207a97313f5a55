// AnalyticIk: the closed form of the detected family (families.cpp), the residual check and Newton
// polishing on the exact product of exponentials, the +-2 pi copies within limits, statuses and
// ordering.
#include <fmt/format.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "../target_rotation.hpp"
#include "armkin/ik/analytic.hpp"
#include "batch_kernels.hpp"
#include "branch_residuals.hpp"
#include "families.hpp"
#include "scalar_math.hpp"
#include "solution_set.hpp"
#include "subproblems.hpp"

namespace armkin {

namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

constexpr double kTwoPi = 2.0 * std::numbers::pi;
/// Pose residual (m, rad) a polished solution must reach to count as a solution.
constexpr double kAcceptResidual = 1e-9;
/// Two base solutions closer than this (rad, every joint) are one.
constexpr double kSame = 1e-9;
/// ... or closer than this many times their larger residual (m + rad): a solution with residual
/// r is known only to about r / (the chain's conditioning).
constexpr double kSameResidualFactor = 10.0;
/// A branch that polishing moved by more than this (rad, some joint) sat near a fold of the exact
/// chain: its partner on the fold's other side is looked for as well.
constexpr double kFoldMove = 1e-8;
/// How far beyond its limits (or from 0, for a continuous joint) a seed value counts, rad.
constexpr double kSeedReach = 1e6;
/// A target farther than the reach bound plus this (m) is unreachable without a solve.
constexpr double kBeyondReach = 1e-6;
/// A target rotation with max |R^T R - I| above this is made orthonormal before the solve.
constexpr double kRotationRounding = 1e-12;
/// Most Newton steps of one polish.
constexpr int kPolishSteps = 16;
/// A polish step that leaves more than this fraction of a residual above kStallFloor (m + rad)
/// made no progress: the target is missed (below the floor, a fold converging slowly goes on).
constexpr double kPolishStall = 0.9;
constexpr double kStallFloor = 1e-6;

/// Rotation about the unit axis k by the angle whose cosine and sine are c and s (Rodrigues).
Mat3 rot(const Vec3& k, double c, double s) {
  const double v = 1.0 - c;
  Mat3 R;
  R << c + k.x() * k.x() * v, k.x() * k.y() * v - k.z() * s, k.x() * k.z() * v + k.y() * s,
      k.y() * k.x() * v + k.z() * s, c + k.y() * k.y() * v, k.y() * k.z() * v - k.x() * s,
      k.z() * k.x() * v - k.y() * s, k.z() * k.y() * v + k.x() * s, c + k.z() * k.z() * v;
  return R;
}

/// Rotation of angle t about the unit axis k.
Mat3 rot(const Vec3& k, double t) {
  double s, c;
  detail::sincos_fast(t, s, c);
  return rot(k, c, s);
}

/// Position and orientation residual of x against T, and the 6 x 6 Jacobian when asked.
void residual(const AnalyticStructure& s, const double* x, const Eigen::Isometry3d& T,
              Eigen::Matrix<double, 6, 1>& e, Eigen::Matrix<double, 6, 6>* J) {
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  Vec3 w[6], r[6];
  for (int i = 0; i < 6; ++i) {
    w[i] = R * s.h[i];
    r[i] = R * s.p[i] + t;
    const Mat3 Ri = rot(s.h[i], x[i]);
    t += R * (s.p[i] - Ri * s.p[i]);
    R = R * Ri;
  }
  const Vec3 p_tip = R * s.M.translation() + t;
  const Mat3 R_tip = R * s.M.linear();
  e.head<3>() = T.translation() - p_tip;
  const Eigen::AngleAxisd aa(T.linear() * R_tip.transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  if (J != nullptr) {
    for (int i = 0; i < 6; ++i) {
      J->col(i).head<3>() = w[i].cross(p_tip - r[i]);
      J->col(i).tail<3>() = w[i];
    }
  }
}

/// Newton steps on the exact chain until the residual is below 1e-13 (at most kPolishSteps: near
/// a fold, where two solutions meet, Newton converges linearly, halving the residual), or until
/// two steps in a row cut it by less than kPolishStall (a least-squares point of a target the
/// chain misses by more than kStallFloor); returns the final position and orientation residuals.
void polish(const AnalyticStructure& s, double* x, const Eigen::Isometry3d& T, double& pos,
            double& ori) {
  Eigen::Matrix<double, 6, 1> e;
  Eigen::Matrix<double, 6, 6> J;
  residual(s, x, T, e, &J);
  double norm = e.norm();
  int stalled = 0;
  for (int it = 0; it < kPolishSteps && norm > 1e-13 && stalled < 2; ++it) {
    const Eigen::Matrix<double, 6, 6> A =
        J.transpose() * J + 1e-18 * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::Matrix<double, 6, 1> dx = A.ldlt().solve(J.transpose() * e);
    if (!dx.allFinite()) break;
    for (int i = 0; i < 6; ++i) x[i] += dx[i];
    residual(s, x, T, e, &J);
    const double next = e.norm();
    stalled = next > kPolishStall * norm && next > kStallFloor ? stalled + 1 : 0;
    norm = next;
  }
  pos = e.head<3>().norm();
  ori = e.tail<3>().norm();
}

}  // namespace

AnalyticIk::AnalyticIk(const Model& model, const AnalyticStructure& structure)
    : s_(structure),
      family_chain_(structure.reversed ? reversed_chain(structure) : structure),
      dof_(model.dof()),
      default_q_(model.dof()) {
  const Eigen::VectorXd lo = model.lower_limits(), hi = model.upper_limits();
  for (int i = 0; i < dof_; ++i) {
    default_q_[i] = std::isfinite(lo[i]) && std::isfinite(hi[i]) ? 0.5 * (lo[i] + hi[i]) : 0.0;
  }
  const std::vector<std::string> names = model.dof_names();
  for (int i = 0; i < 6; ++i) names_[i] = names[static_cast<std::size_t>(s_.q_index[i])];
  reach_m_ = chain_length(s_);
  if (detail::BatchChain lanes = detail::batch_chain(s_, reach_m_, kRotationRounding);
      lanes.usable) {
    lanes_ = std::make_shared<const detail::BatchChain>(std::move(lanes));
  }
}

std::string AnalyticIk::description() const {
  return fmt::format("analytic ({}{})", to_string(s_.family),
                     s_.reversed ? ", read from the tip" : "");
}

Eigen::Isometry3d AnalyticIk::tip_pose(const double* x) const {
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  for (int i = 0; i < 6; ++i) {
    const Mat3 Ri = rot(s_.h[i], x[i]);
    t += R * (s_.p[i] - Ri * s_.p[i]);
    R = R * Ri;
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R * s_.M.linear();
  T.translation() = R * s_.M.translation() + t;
  return T;
}

IkResult AnalyticIk::solve(const Eigen::Isometry3d& T_root_tip, const Eigen::VectorXd* seed) const {
  IkResult result;
  solve(T_root_tip, seed, result);
  return result;
}

void AnalyticIk::solve(const Eigen::Isometry3d& T_root_tip, const Eigen::VectorXd* seed,
                       IkResult& result) const {
  solve_impl(T_root_tip, seed, result, Answer::all);
}

void AnalyticIk::solve_nearest(const Eigen::Isometry3d& T_root_tip, const Eigen::VectorXd* seed,
                               IkResult& result) const {
  solve_impl(T_root_tip, seed, result, Answer::nearest);
}

void AnalyticIk::solve_tracking(const Eigen::Isometry3d& T_root_tip, const Eigen::VectorXd& seed,
                                IkResult& result) const {
  solve_impl(T_root_tip, &seed, result, Answer::tracking);
  if (result.solutions.empty()) {
    solve_impl(T_root_tip, &seed, result, Answer::nearest);
    return;
  }
  const Eigen::VectorXd& q = result.solutions.front().q;
  for (int i = 0; i < 6; ++i) {
    if (std::abs(q[s_.q_index[i]] - seed[s_.q_index[i]]) > kTrackGap) {
      solve_impl(T_root_tip, &seed, result, Answer::nearest);
      return;
    }
  }
}

unsigned AnalyticIk::solve_nearest_lanes(const Eigen::Isometry3d* const* T,
                                         const double* const* seed, double* const* q, int n) const {
  static_assert(kLanes == detail::kBatchLanes);
  if (!lanes_) return 0;
  // Finite targets and seeds go to the lanes (which leave a rotation off by more than rounding,
  // or a target beyond the reach bound, to solve_impl); unused lanes repeat the first.
  detail::BatchTargets in;
  int lane_of[detail::kBatchLanes];
  int used = 0;
  for (int i = 0; i < n && i < detail::kBatchLanes; ++i) {
    const Eigen::Isometry3d& Ti = *T[i];
    const bool finite_seed =
        seed[i] == nullptr || Eigen::Map<const Eigen::VectorXd>(seed[i], dof_).allFinite();
    if (!Ti.matrix().allFinite() || !finite_seed) continue;
    double ref[6];
    reference(seed[i], ref);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) in.R[3 * r + c][used] = Ti.linear()(r, c);
      in.t[r][used] = Ti.translation()[r];
    }
    for (int j = 0; j < 6; ++j) in.ref[j][used] = ref[j];
    lane_of[used++] = i;
  }
  if (used == 0) return 0;
  for (int l = used; l < detail::kBatchLanes; ++l) {
    for (int k = 0; k < 9; ++k) in.R[k][l] = in.R[k][0];
    for (int r = 0; r < 3; ++r) in.t[r][l] = in.t[r][0];
    for (int j = 0; j < 6; ++j) in.ref[j][l] = in.ref[j][0];
  }
  detail::BatchAnswers out;
  detail::solve_batch(*lanes_, in, out);
  unsigned solved = 0;
  for (int l = 0; l < used; ++l) {
    if (((out.solved >> l) & 1u) == 0) continue;
    const int i = lane_of[l];
    for (int k = 0; k < dof_; ++k) q[i][k] = seed[i] != nullptr ? seed[i][k] : default_q_[k];
    for (int j = 0; j < 6; ++j) q[i][s_.q_index[j]] = out.q[j][l];
    solved |= 1u << i;
  }
  return solved;
}

void AnalyticIk::singular_message(bool shoulder, std::string& message) const {
  // Chain joint k (1-based) of the family is joint k here, or 7 - k read from the tip.
  auto name = [&](int k) -> const std::string& { return names_[s_.reversed ? 6 - k : k - 1]; };
  const bool parallel = s_.family == AnalyticFamily::three_parallel;
  const std::string centre =
      !s_.reversed ? std::string("wrist centre")
      : parallel   ? fmt::format("meeting point of the axes of '{}' and '{}'", name(5), name(6))
                 : fmt::format("meeting point of the axes of '{}', '{}' and '{}'", name(4), name(5),
                               name(6));
  if (shoulder && s_.family == AnalyticFamily::intersecting_shoulder) {
    message = fmt::format(
        "shoulder singular: the {} lies on the axis of '{}' or '{}'; that joint takes the seed's "
        "value (or mid-limits)",
        centre, name(1), name(2));
  } else if (shoulder) {
    message = fmt::format(
        "shoulder singular: the {} lies on the axis of '{}'; that joint takes the seed's value "
        "(or mid-limits)",
        centre, name(1));
  } else if (!parallel) {
    message = fmt::format(
        "wrist singular: the axes of '{}' and '{}' are aligned; '{}' takes the seed's value (or "
        "mid-limits) and '{}' makes up the rest",
        name(4), name(6), name(4), name(6));
  } else {
    message = fmt::format(
        "wrist singular: the axis of '{}' is parallel to those of '{}', '{}' and '{}'; '{}' takes "
        "the seed's value (or mid-limits)",
        name(6), name(2), name(3), name(4), name(6));
  }
}

void AnalyticIk::reference(const double* seed, double* ref) const {
  // A seed value farther than kSeedReach beyond the limits counts as that far (the squared
  // distances would lose the other joints' terms, or overflow).
  for (int i = 0; i < 6; ++i) {
    const double lo = std::isfinite(s_.lower[i]) ? s_.lower[i] - kSeedReach : -kSeedReach;
    const double hi = std::isfinite(s_.upper[i]) ? s_.upper[i] + kSeedReach : kSeedReach;
    ref[i] = seed != nullptr ? std::clamp(seed[s_.q_index[i]], lo, hi) : default_q_[s_.q_index[i]];
  }
}

void AnalyticIk::solve_impl(const Eigen::Isometry3d& T_root_tip, const Eigen::VectorXd* seed,
                            IkResult& result, Answer answer) const {
  result.iterations = 0;
  result.restarts = 0;
  result.distance_outside = 0.0;
  result.message.clear();
  if (!T_root_tip.matrix().allFinite() || (seed != nullptr && !seed->allFinite())) {
    result.status = IkStatus::invalid_input;
    result.solutions.clear();
    result.message = "IK target: the pose or the seed is not finite";
    return;
  }
  double orthonormality = 0.0;
  if (std::string problem = detail::target_rotation_problem(T_root_tip.linear(), orthonormality);
      !problem.empty()) {
    result.status = IkStatus::invalid_input;
    result.solutions.clear();
    result.message = std::move(problem);
    return;
  }
  // A rotation off orthonormal by more than rounding (within the tolerance) is solved as the
  // nearest rotation, U V^T of its singular value decomposition: the residual check would refuse
  // every branch of the target as it is.
  Eigen::Isometry3d T_nearest;
  if (orthonormality > kRotationRounding) {
    const Eigen::JacobiSVD<Mat3> svd(T_root_tip.linear(),
                                     Eigen::ComputeFullU | Eigen::ComputeFullV);
    T_nearest.linear() = svd.matrixU() * svd.matrixV().transpose();
    T_nearest.translation() = T_root_tip.translation();
  }
  const Eigen::Isometry3d& T = orthonormality > kRotationRounding ? T_nearest : T_root_tip;
  // Beyond every reach (and, for huge targets, before the subproblems overflow): unreachable.
  const Vec3 joint1_to_target = T.translation() - s_.p[0];
  const double d2 = joint1_to_target.squaredNorm();  // stableNorm only where this overflows
  const double from_joint1 = std::isfinite(d2) ? std::sqrt(d2) : joint1_to_target.stableNorm();
  if (from_joint1 > reach_m_ + kBeyondReach) {
    result.solutions.clear();
    result.status = IkStatus::unreachable;
    result.distance_outside = from_joint1 - reach_m_;
    result.message = fmt::format(
        "the target lies outside the workspace: {:.6g} m beyond the arm's reach from its first "
        "joint",
        result.distance_outside);
    return;
  }
  // Reference of the ordering and values of free joints: the seed, else mid-limits.
  double ref[6];
  reference(seed != nullptr ? seed->data() : nullptr, ref);
  // A family read from the tip solves T^-1 on the reversed chain (its joint i is joint 5 - i
  // here); its branches come back in this chain's order.
  const AnalyticStructure& f = family_chain_;
  const bool reversed = s_.reversed;
  double ref_f[6];
  for (int i = 0; i < 6; ++i) ref_f[i] = ref[reversed ? 5 - i : i];
  const detail::Reference reference(ref_f);
  const Eigen::Isometry3d G =
      reversed ? T.inverse(Eigen::Isometry) * s_.M : T * s_.M.inverse(Eigen::Isometry);
  detail::Branches br;
  br.track = answer == Answer::tracking;
  detail::solve_family(f, G, reference, br);
  if (reversed) {
    for (int b = 0; b < br.count; ++b) {
      std::reverse(br.c[b], br.c[b] + 6);
      std::reverse(br.s[b], br.s[b] + 6);
    }
  }
  detail::take_angles(br);

  // Check every branch on the exact model; polish those the closed form left off (an ideal
  // geometry within the detection tolerance, or rounding near a singularity); keep the true
  // solutions, drop repeats.
  double pos[detail::kMaxBranches], ori[detail::kMaxBranches];
  detail::branch_residuals({s_.h, s_.p, s_.M}, br.c, br.s, br.count, T, pos, ori);
  detail::PolishedBranch kept[2 * detail::kMaxBranches];
  int n_kept = 0;
  double best_miss = std::numeric_limits<double>::infinity();  // the closest attempt: m, rad
  double best_miss_orientation = std::numeric_limits<double>::infinity();
  // Keeps x (polished, residuals pos and ori) unless it misses the target or repeats a kept one;
  // says whether x reaches the target.
  auto keep = [&](double* x, double p, double o, bool singular) {
    if (p < best_miss) best_miss = p, best_miss_orientation = o;
    if (!(p <= kAcceptResidual && o <= kAcceptResidual)) return false;
    double w[6];
    for (int i = 0; i < 6; ++i) w[i] = detail::wrap_angle(x[i]);
    int slot = n_kept;
    for (int k = 0; k < n_kept; ++k) {
      // One solution, when closer than its residuals determine it (a polish that stopped near
      // one): the one with the smaller residual stays. Distinct as soon as one joint differs by
      // that much (both in (-pi, pi]: the gap around the circle).
      const double worse = std::max(p + o, kept[k].position_error + kept[k].orientation_error);
      const double same = kSame + kSameResidualFactor * worse;
      bool distinct = false;
      for (int i = 0; i < 6 && !distinct; ++i) {
        const double gap = std::abs(kept[k].x[i] - w[i]);
        distinct = std::min(gap, kTwoPi - gap) >= same;
      }
      if (distinct) continue;
      if (p + o >= kept[k].position_error + kept[k].orientation_error) return true;
      slot = k;
      break;
    }
    if (slot == n_kept) ++n_kept;
    detail::PolishedBranch& k = kept[slot];
    // Each value again, not a copy of w: a copy's 16-byte loads of w's 8-byte stores stall (10%
    // of solve_impl's own time).
    for (int i = 0; i < 6; ++i) k.x[i] = detail::wrap_angle(x[i]);
    k.position_error = p;
    k.orientation_error = o;
    k.singular = singular;
    return true;
  };
  for (int b = 0; b < br.count; ++b) {
    double* x = br.x[b];
    if (pos[b] * pos[b] + ori[b] * ori[b] <= 1e-26) {
      keep(x, pos[b], ori[b], br.singular[b]);
      continue;
    }
    double start[6], mirror[6];
    std::copy(x, x + 6, start);
    polish(s_, x, T, pos[b], ori[b]);
    // Near a fold of the exact chain (an elbow almost stretched, on a geometry the closed form
    // took as ideal within the tolerance) two solutions lie on either side of the ideal root,
    // and Newton found one: the other lies as far on the other side (none when Newton found
    // none: a target the exact chain misses).
    double moved = 0.0;
    for (int i = 0; i < 6; ++i) {
      mirror[i] = 2.0 * start[i] - x[i];
      moved = std::max(moved, std::abs(x[i] - start[i]));
    }
    if (keep(x, pos[b], ori[b], br.singular[b]) && moved > kFoldMove) {
      double p = 0.0, o = 0.0;
      polish(s_, mirror, T, p, o);
      keep(mirror, p, o, br.singular[b]);
    }
  }

  if (n_kept == 0) {
    result.solutions.clear();
    result.status = IkStatus::unreachable;
    if (std::isfinite(br.position_gap)) {
      result.distance_outside = br.position_gap;
      result.message = fmt::format(
          "the target lies outside the workspace: the wrist position misses by {:.6g} m",
          br.position_gap);
    } else if (std::isfinite(br.orientation_gap)) {
      result.message =
          fmt::format("the arm reaches the position but not the orientation (off by {:.3g})",
                      br.orientation_gap);
    } else if (std::isfinite(best_miss) && best_miss > 0.0) {
      result.distance_outside = best_miss;
      result.message = fmt::format(
          "no closed-form branch reaches the target: the closest misses its position by {:.3g} m",
          best_miss);
    } else if (std::isfinite(best_miss)) {
      result.message = fmt::format(
          "no closed-form branch reaches the target: the closest reaches its position but "
          "misses its orientation by {:.3g} rad",
          best_miss_orientation);
    } else {
      result.message =
          "no closed-form branch for this target: its position or orientation is "
          "out of reach";
    }
    return;
  }

  // Every +-2 pi copy within the limits (a joint with none keeps its closest copy, invalid),
  // valid first, then nearest the reference; or the first of them only.
  const detail::ChainJoints joints{s_.lower, s_.upper, s_.q_index};
  const Eigen::VectorXd& base = seed != nullptr ? *seed : default_q_;
  const std::span<const detail::PolishedBranch> branches(kept, static_cast<std::size_t>(n_kept));
  if (answer == Answer::all) {
    detail::write_all_solutions(branches, joints, ref, base, result.solutions);
  } else {
    detail::write_nearest_solution(branches, joints, ref, base, result.solutions);
  }
  const IkSolution& best = result.solutions.front();
  auto limit_name = [&](int q_index) -> const std::string& {
    for (int i = 0; i < 5; ++i) {
      if (s_.q_index[i] == q_index) return names_[i];
    }
    return names_[5];
  };
  if (!best.valid) {
    result.status = IkStatus::outside_limits;
    result.message = fmt::format(
        "reachable only outside the joint limits: the closest solution has joint '{}' {:.6g} rad "
        "outside its limits",
        limit_name(best.limit_joint), best.limit_excess);
  } else if (best.singular) {
    result.status = IkStatus::singular;
    singular_message(br.shoulder_free, result.message);
  } else {
    result.status = IkStatus::solved;
  }
}

}  // namespace armkin
