// Cartesian path geometry: lines, arcs through three points, corner blends tangent to two lines,
// grouped into runs between stops, and the time-optimal scaling of a run under piecewise limits.
#include "path_geometry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "armkin/error.hpp"

namespace armkin::detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Points closer than this (m) are the same point for an arc.
constexpr double kSamePoint_m = 1e-9;
/// |a x b| / (|a| |b|) (the sine of the angle at the start between the via point and the end)
/// below this: three points on one line (a via point just off it would give a huge circle).
constexpr double kCollinear = 1e-6;
/// Lines shorter than this (m) are not blended.
constexpr double kShortLine_m = 1e-12;
/// Two lines turning by less than this (rad) are blended by a straight piece.
constexpr double kStraightTurn = 1e-9;
/// cos of the turn above which a corner is blended: a reversal (turn of pi) stops instead.
constexpr double kReversalCos = -1.0 + 1e-9;

std::string point_text(const Eigen::Vector3d& p) {
  return fmt::format("({:.6g}, {:.6g}, {:.6g})", p.x(), p.y(), p.z());
}

/// Sets the coordinate length and the limits of `p` whose position moves `position_m` (m).
void set_limits(PathPiece& p, double position_m, const CartesianOptions& o) {
  const double rotation = o.position_only ? 0.0 : p.q_from.angularDistance(p.q_to);
  if (position_m > 0.0) {
    p.length = position_m;
    p.v_max =
        std::min(o.max_speed, rotation > 0 ? o.max_angular_speed * position_m / rotation : kInf);
    // The centripetal acceleration v^2 / r within the tool's acceleration.
    if (p.is_arc) p.v_max = std::min(p.v_max, std::sqrt(o.max_acceleration * p.radius_m));
    p.a_max = std::min(o.max_acceleration,
                       rotation > 0 ? o.max_angular_acceleration * position_m / rotation : kInf);
  } else {  // a pure rotation: the coordinate is the angle
    p.length = rotation;
    p.v_max = o.max_angular_speed;
    p.a_max = o.max_angular_acceleration;
  }
}

/// A straight piece from A to B.
PathPiece line_piece(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B,
                     const CartesianOptions& o) {
  PathPiece p;
  p.T_from = A;
  p.T_to = B;
  p.q_from = Eigen::Quaterniond(A.linear());
  p.q_to = Eigen::Quaterniond(B.linear());
  set_limits(p, (B.translation() - A.translation()).norm(), o);
  return p;
}

/// The arc from A through p_via to B (waypoint `index` in messages).
PathPiece arc_piece(const Eigen::Isometry3d& A, const Eigen::Vector3d& p_via,
                    const Eigen::Isometry3d& B, size_t index, const CartesianOptions& o) {
  const Eigen::Vector3d pa = A.translation(), pb = B.translation();
  const auto fail = [&](const std::string& why) {
    throw Error(fmt::format(
        "cartesian path: waypoint {} (an arc from {} through {} to {} m): {}; expected three "
        "distinct points off one line",
        index, point_text(pa), point_text(p_via), point_text(pb), why));
  };
  const Eigen::Vector3d a = p_via - pa, b = pb - pa;
  if (a.norm() < kSamePoint_m) fail("the via point is the start");
  if ((pb - p_via).norm() < kSamePoint_m) fail("the via point is the end");
  if (b.norm() < kSamePoint_m) fail("the end is the start (a full circle has no single plane)");
  const Eigen::Vector3d n = a.cross(b);
  if (n.norm() < kCollinear * a.norm() * b.norm()) {
    const double s = a.dot(b) / b.squaredNorm();
    fail(s > 0.0 && s < 1.0 ? "the via point lies on the line between the start and the end"
                            : "the via point lies on the line through the start and the end, "
                              "not between them");
  }
  PathPiece p;
  p.is_arc = true;
  p.T_from = A;
  p.T_to = B;
  p.q_from = Eigen::Quaterniond(A.linear());
  p.q_to = Eigen::Quaterniond(B.linear());
  // The circumcentre, from the start: ((|a|^2 b - |b|^2 a) x (a x b)) / (2 |a x b|^2).
  p.center_m = pa + (a.squaredNorm() * b - b.squaredNorm() * a).cross(n) / (2.0 * n.squaredNorm());
  p.radius_m = (pa - p.center_m).norm();
  p.e1 = (pa - p.center_m) / p.radius_m;
  p.e2 = n.normalized().cross(p.e1);  // the travel turns about n: start, via, end
  const Eigen::Vector3d cb = pb - p.center_m;
  double sweep = std::atan2(cb.dot(p.e2), cb.dot(p.e1));
  if (sweep <= 0.0) sweep += 2.0 * std::numbers::pi;
  set_limits(p, p.radius_m * sweep, o);
  return p;
}

/// One waypoint's segment before blending.
struct Segment {
  bool is_arc = false;
  Eigen::Isometry3d T_from, T_to;
  Eigen::Quaterniond q_from, q_to;
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  ///< line: unit, from T_from to T_to
  double length_m = 0.0;                                ///< line
  PathPiece arc;                                        ///< arc

  /// The line's pose at distance x (m) from its start (the ends exactly at 0 and length).
  Eigen::Isometry3d at(double x) const {
    if (x <= 0.0) return T_from;
    if (x >= length_m) return T_to;
    const double f = x / length_m;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = T_from.translation() + f * (T_to.translation() - T_from.translation());
    T.linear() = q_from.slerp(f, q_to).toRotationMatrix();
    return T;
  }
};

void add_piece(PathRun& run, PathPiece piece) {
  if (!(piece.length > 0.0)) return;
  run.start.push_back(run.length);
  run.length += piece.length;
  run.pieces.push_back(std::move(piece));
}

}  // namespace

Eigen::Isometry3d PathPiece::pose(double s) const {
  if (!(s < length)) return T_to;
  if (!(s > 0.0)) return T_from;
  const double f = s / length;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (is_arc) {
    const double phi = s / radius_m;
    T.translation() = center_m + radius_m * (std::cos(phi) * e1 + std::sin(phi) * e2);
  } else {
    T.translation() = T_from.translation() + f * (T_to.translation() - T_from.translation());
  }
  T.linear() = q_from.slerp(f, q_to).toRotationMatrix();
  return T;
}

Eigen::Isometry3d PathRun::pose(double u) const {
  // The end exactly: u - start.back() can fall short of the last piece's length by rounding
  // (seen in the baseline build, not the FMA one), and the waypoint must be hit bit for bit.
  if (pieces.empty() || !(u < length)) return T_end;
  const auto it = std::upper_bound(start.begin(), start.end(), u);
  const size_t i = it == start.begin() ? 0 : static_cast<size_t>(it - start.begin()) - 1;
  return pieces[i].pose(u - start[i]);
}

std::vector<PathRun> build_path(const Eigen::Isometry3d& T_start,
                                std::span<const CartesianWaypoint> waypoints,
                                const CartesianOptions& o) {
  std::vector<Segment> segments(waypoints.size());
  Eigen::Isometry3d from = T_start;
  for (size_t k = 0; k < waypoints.size(); ++k) {
    const CartesianWaypoint& w = waypoints[k];
    if (!w.T_root_tool.matrix().allFinite()) {
      throw Error(fmt::format("cartesian path: pose {} is not finite", k));
    }
    Segment& s = segments[k];
    s.T_from = from;
    s.T_to = w.T_root_tool;
    s.q_from = Eigen::Quaterniond(from.linear());
    s.q_to = Eigen::Quaterniond(w.T_root_tool.linear());
    if (w.kind == CartesianSegment::arc) {
      if (!w.p_via_m.allFinite()) {
        throw Error(fmt::format("cartesian path: waypoint {}: the via point {} is not finite", k,
                                point_text(w.p_via_m)));
      }
      s.is_arc = true;
      s.arc = arc_piece(from, w.p_via_m, w.T_root_tool, k, o);
    } else {
      const Eigen::Vector3d d = w.T_root_tool.translation() - from.translation();
      s.length_m = d.norm();
      if (s.length_m > 0.0) s.direction = d / s.length_m;
    }
    from = w.T_root_tool;
  }
  // blend[k]: the corner at the end of segment k is blended, its tangent points d[k] (m) away.
  std::vector<double> d(segments.size(), 0.0);
  std::vector<char> blend(segments.size(), 0);
  for (size_t k = 0; o.blend_radius_m > 0.0 && k + 1 < segments.size(); ++k) {
    const Segment &in = segments[k], &out = segments[k + 1];
    if (in.is_arc || out.is_arc || !(in.length_m > kShortLine_m) ||
        !(out.length_m > kShortLine_m) || in.direction.dot(out.direction) <= kReversalCos) {
      continue;
    }
    blend[k] = 1;
    d[k] = std::min({o.blend_radius_m, in.length_m / 2.0, out.length_m / 2.0});
  }
  std::vector<PathRun> runs;
  PathRun run;
  for (size_t k = 0; k < segments.size(); ++k) {
    const Segment& s = segments[k];
    if (s.is_arc) {
      add_piece(run, s.arc);
    } else {
      const double x0 = k > 0 && blend[k - 1] ? d[k - 1] : 0.0;
      const double x1 = blend[k] ? s.length_m - d[k] : s.length_m;
      if (!(s.length_m > 0.0)) {  // a pure rotation (or the same pose: no piece)
        add_piece(run, line_piece(s.T_from, s.T_to, o));
      } else if (x1 > x0) {
        add_piece(run, line_piece(s.at(x0), s.at(x1), o));
      }
    }
    if (blend[k]) {  // the arc tangent to both lines from A to B
      const Segment& next = segments[k + 1];
      const Eigen::Isometry3d A = s.at(s.length_m - d[k]), B = next.at(d[k]);
      const double cos_turn = std::clamp(s.direction.dot(next.direction), -1.0, 1.0);
      const double turn = std::acos(cos_turn);
      PathPiece p = line_piece(A, B, o);
      if (turn > kStraightTurn) {
        p.is_arc = true;
        p.radius_m = d[k] / std::tan(turn / 2.0);
        const Eigen::Vector3d corner = s.T_to.translation();
        p.center_m =
            corner + (next.direction - s.direction).normalized() * (d[k] / std::sin(turn / 2.0));
        p.e1 = (A.translation() - p.center_m).normalized();
        p.e2 = s.direction;
        set_limits(p, p.radius_m * turn, o);
      }
      run.waypoint_u.push_back(run.length + p.length / 2.0);
      add_piece(run, std::move(p));
      continue;
    }
    run.waypoint_u.push_back(run.length);
    run.T_end = s.T_to;
    run.last_waypoint = static_cast<int>(k);
    runs.push_back(std::move(run));
    run = PathRun();
  }
  return runs;
}

PathTiming::PathTiming(const PathRun& run, double slowdown) : length_(run.length) {
  const size_t m = run.pieces.size();
  if (m == 0) return;
  const auto v_of = [&](size_t i) { return run.pieces[i].v_max / slowdown; };
  const auto a_of = [&](size_t i) { return run.pieces[i].a_max / (slowdown * slowdown); };
  // The speed at each piece boundary: at rest at both ends, within the limits of the pieces on
  // both sides, reachable from the previous boundary (forward) and able to stop by the next one
  // (backward).
  std::vector<double> V(m + 1, 0.0);
  for (size_t i = 0; i + 1 < m; ++i) {
    const double len = run.pieces[i].length;
    V[i + 1] = std::min({v_of(i), v_of(i + 1), std::sqrt(V[i] * V[i] + 2.0 * a_of(i) * len)});
  }
  for (size_t i = m - 1; i > 0; --i) {
    V[i] = std::min(V[i], std::sqrt(V[i + 1] * V[i + 1] + 2.0 * a_of(i) * run.pieces[i].length));
  }
  // Each piece: accelerate to its peak, cruise, decelerate to the next boundary's speed.
  double t = 0.0;
  for (size_t i = 0; i < m; ++i) {
    const double len = run.pieces[i].length, a = a_of(i), v0 = V[i], v1 = V[i + 1];
    const double vp = std::min(v_of(i), std::sqrt(0.5 * (v0 * v0 + v1 * v1) + a * len));
    if (!std::isfinite(vp) || !(vp > 0.0)) {
      throw Error(fmt::format(
          "cartesian path: no finite tool speed on piece {} (speed limit {}, acceleration limit "
          "{}): expected a finite speed or acceleration limit",
          i, v_of(i), a));
    }
    const bool finite_a = std::isfinite(a);
    const double d1 = finite_a ? (vp * vp - v0 * v0) / (2.0 * a) : 0.0;
    const double d3 = finite_a ? (vp * vp - v1 * v1) / (2.0 * a) : 0.0;
    const double d2 = std::max(0.0, len - d1 - d3);
    double u = run.start[i];
    if (finite_a && vp > v0) {
      phases_.push_back({t, u, v0, a});
      t += (vp - v0) / a;
      u += d1;
    }
    if (d2 > 0.0) {
      phases_.push_back({t, u, vp, 0.0});
      t += d2 / vp;
      u += d2;
    }
    if (finite_a && vp > v1) {
      phases_.push_back({t, u, vp, -a});
      t += (vp - v1) / a;
    }
  }
  duration_ = t;
}

double PathTiming::coordinate(double t) const {
  if (phases_.empty() || !(t > 0.0)) return 0.0;
  if (!(t < duration_)) return length_;
  const auto it = std::upper_bound(phases_.begin(), phases_.end(), t,
                                   [](double time, const Phase& p) { return time < p.t0; });
  const size_t i = it == phases_.begin() ? 0 : static_cast<size_t>(it - phases_.begin()) - 1;
  const Phase& p = phases_[i];
  const double tau = t - p.t0;
  const double end = i + 1 < phases_.size() ? phases_[i + 1].u0 : length_;
  return std::clamp(p.u0 + p.v0 * tau + 0.5 * p.a * tau * tau, p.u0, end);
}

double PathTiming::time_at(double u) const {
  if (phases_.empty() || !(u > 0.0)) return 0.0;
  if (!(u < length_)) return duration_;
  const auto it = std::upper_bound(phases_.begin(), phases_.end(), u,
                                   [](double x, const Phase& p) { return x < p.u0; });
  const size_t i = it == phases_.begin() ? 0 : static_cast<size_t>(it - phases_.begin()) - 1;
  const Phase& p = phases_[i];
  const double du = u - p.u0;
  // u0 + v0 tau + a tau^2 / 2 = u, the first root, in a form stable for a -> 0.
  const double root = p.v0 + std::sqrt(std::max(0.0, p.v0 * p.v0 + 2.0 * p.a * du));
  return p.t0 + (root > 0.0 ? 2.0 * du / root : 0.0);
}

}  // namespace armkin::detail
