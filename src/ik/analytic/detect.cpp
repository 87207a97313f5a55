// Detection of the closed-form 6R families from the axis lines of a chain.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "armkin/data.hpp"
#include "armkin/error.hpp"
#include "armkin/ik/analytic.hpp"
#include "armkin/ik/serial_chain.hpp"
#include "armkin/kinematics.hpp"

namespace armkin {

std::string_view to_string(AnalyticFamily family) {
  switch (family) {
    case AnalyticFamily::spherical_wrist:
      return "spherical wrist";
    case AnalyticFamily::three_parallel:
      return "three parallel axes";
    case AnalyticFamily::intersecting_shoulder:
      return "spherical wrist, intersecting shoulder";
  }
  return "spherical wrist";
}

namespace {

/// Sine of the angle between two unit axes (0: parallel or antiparallel).
double off_parallel(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return a.cross(b).norm();
}

/// Distance between the lines (pa, ha) and (pb, hb), m.
double line_distance(const Eigen::Vector3d& pa, const Eigen::Vector3d& ha,
                     const Eigen::Vector3d& pb, const Eigen::Vector3d& hb) {
  const Eigen::Vector3d n = ha.cross(hb);
  const double s = n.norm();
  if (s < 1e-9) return (pb - pa).cross(ha).norm();
  return std::abs((pb - pa).dot(n)) / s;
}

/// The point closest to the given lines (least squares) and the largest distance from it to any.
Eigen::Vector3d meeting_point(const AnalyticStructure& s, std::initializer_list<int> axes,
                              double& worst) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (int i : axes) {
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - s.h[i] * s.h[i].transpose();
    A += P;
    b += P * s.p[i];
  }
  const Eigen::Vector3d c = A.ldlt().solve(b);
  worst = 0.0;
  for (int i : axes) worst = std::max(worst, (c - s.p[i]).cross(s.h[i]).norm());
  return c;
}

/// How reasons number the axes: as the chain has them, or (read from the tip) axis i of the
/// reversed chain as the original axis 7 - i, so that the user reads the model's numbers.
struct Numbering {
  bool reversed = false;
  /// 1-based number of chain axis i (0-based) of the chain being tested.
  int operator()(int i) const { return reversed ? 6 - i : i + 1; }
  /// "axes a, b, c" of chain axes i, j, k.
  std::string axes(int i, int j, int k) const {
    return fmt::format("axes {}, {}, {}", (*this)(i), (*this)(j), (*this)(k));
  }
  /// Name of the meeting point of chain axes 1 and 2 (the shoulder) or 4, 5, 6 (the centre).
  std::string shoulder() const {
    return reversed ? fmt::format("point where axes {} and {} meet", (*this)(0), (*this)(1))
                    : "shoulder point";
  }
  std::string centre() const {
    return reversed ? "point where " + axes(3, 4, 5) + " meet" : "wrist centre";
  }
};

/// What a test that wants axes apart (not parallel, a line off a point) asks, in tolerances: the
/// sine of their angle or the distance (m) at least this many (a chain within it would be solved
/// by ill-conditioned subproblems: a rounded URDF's nearly collinear or concurrent axes).
constexpr double kLeverFactor = 1000.0;

std::string check_parallel(const AnalyticStructure& s, int a, int b, double tolerance, bool want,
                           const Numbering& n) {
  const double d = off_parallel(s.h[a], s.h[b]);
  if (want && d > tolerance) {
    return fmt::format("axes {} and {} are not parallel (sine of their angle {:.3g} > {:.0e})",
                       n(a), n(b), d, tolerance);
  }
  if (!want && d <= kLeverFactor * tolerance) {  // nearly parallel: ill-conditioned subproblems
    return fmt::format("axes {} and {} are parallel (sine {:.3g} <= {:.0e})", n(a), n(b), d,
                       kLeverFactor * tolerance);
  }
  return "";
}

/// Runs check_parallel over `tests` until one fails; "" when all pass.
template <std::size_t N>
std::string check_all(const AnalyticStructure& s, const std::tuple<int, int, bool> (&tests)[N],
                      double tolerance, const Numbering& n) {
  for (auto [a, b, want] : tests) {
    if (std::string r = check_parallel(s, a, b, tolerance, want, n); !r.empty()) return r;
  }
  return "";
}

/// Axes 4, 5, 6 through one point (sets s.centre); "" when they are.
std::string check_wrist_point(AnalyticStructure& s, double tolerance, const Numbering& n) {
  double worst = 0.0;
  s.centre = meeting_point(s, {3, 4, 5}, worst);
  if (worst <= tolerance) return "";
  return fmt::format("{} miss a common point by {:.4g} m (> {:.0e} m)", n.axes(3, 4, 5), worst,
                     tolerance);
}

/// Spherical wrist: axes 4, 5, 6 through one point; axes 2 and 3 parallel; 1 not parallel to 2;
/// 4 not parallel to 5, nor 5 to 6. Sets s.centre; "" when it applies.
std::string check_spherical(AnalyticStructure& s, double tolerance, const Numbering& n) {
  if (std::string r = check_wrist_point(s, tolerance, n); !r.empty()) return r;
  const std::tuple<int, int, bool> tests[] = {
      {1, 2, true}, {0, 1, false}, {3, 4, false}, {4, 5, false}};
  return check_all(s, tests, tolerance, n);
}

/// Three parallel: axes 2, 3, 4 parallel, 5 and 6 meet (s.centre), 1 and 5 not parallel to 2.
std::string check_three_parallel(AnalyticStructure& s, double tolerance, const Numbering& n) {
  const std::tuple<int, int, bool> tests[] = {
      {1, 2, true}, {1, 3, true}, {0, 1, false}, {1, 4, false}, {4, 5, false}};
  if (std::string r = check_all(s, tests, tolerance, n); !r.empty()) return r;
  const double d = line_distance(s.p[4], s.h[4], s.p[5], s.h[5]);
  if (d > tolerance) {
    return fmt::format("axes {} and {} miss each other by {:.4g} m (> {:.0e} m)", n(4), n(5), d,
                       tolerance);
  }
  double worst = 0.0;
  s.centre = meeting_point(s, {4, 5}, worst);
  return "";
}

/// Spherical wrist with intersecting shoulder (solve_intersecting.cpp): axes 4, 5, 6 meet in the
/// wrist centre, axes 1 and 2 in the shoulder point, and axis 3 passes kLeverFactor tolerances
/// from both (on it, q3 could not change their distance). Sets s.centre and s.shoulder; "" when
/// it applies.
std::string check_intersecting(AnalyticStructure& s, double tolerance, const Numbering& n) {
  if (std::string r = check_wrist_point(s, tolerance, n); !r.empty()) return r;
  const std::tuple<int, int, bool> tests[] = {{0, 1, false}, {3, 4, false}, {4, 5, false}};
  if (std::string r = check_all(s, tests, tolerance, n); !r.empty()) return r;
  const double d = line_distance(s.p[0], s.h[0], s.p[1], s.h[1]);
  if (d > tolerance) {
    return fmt::format("axes {} and {} miss each other by {:.4g} m (> {:.0e} m)", n(0), n(1), d,
                       tolerance);
  }
  double worst = 0.0;
  s.shoulder = meeting_point(s, {0, 1}, worst);
  const double off_shoulder = (s.shoulder - s.p[2]).cross(s.h[2]).norm();
  const double off_centre = (s.centre - s.p[2]).cross(s.h[2]).norm();
  // Joint 3 sets |C - S| through these lever arms (kLeverFactor).
  const double lever = std::min(off_shoulder, off_centre);
  if (lever <= kLeverFactor * tolerance) {
    return fmt::format("axis {} passes through the {} ({:.3g} m <= {:.0e} m)", n(2),
                       off_shoulder <= off_centre ? n.shoulder() : n.centre(), lever,
                       kLeverFactor * tolerance);
  }
  return "";
}

/// Tries the families in order on s (setting s.family and its points); "" when one fits, else
/// each family's failed test.
std::string find_family(AnalyticStructure& s, double tolerance, const Numbering& n) {
  const std::string spherical = check_spherical(s, tolerance, n);
  if (spherical.empty()) {
    s.family = AnalyticFamily::spherical_wrist;
    return "";
  }
  const std::string parallel = check_three_parallel(s, tolerance, n);
  if (parallel.empty()) {
    s.family = AnalyticFamily::three_parallel;
    return "";
  }
  const std::string intersecting = check_intersecting(s, tolerance, n);
  if (intersecting.empty()) {
    s.family = AnalyticFamily::intersecting_shoulder;
    return "";
  }
  return fmt::format(
      "spherical wrist: {}; three parallel axes: {}; spherical wrist, "
      "intersecting shoulder: {}",
      spherical, parallel, intersecting);
}

/// AnalyticStructure::ideal_gap_m of s, whose family is set.
double ideal_gap(const AnalyticStructure& s) {
  const double length = chain_length(s);
  double gap = 0.0;
  auto meet = [&](std::initializer_list<int> axes) {
    double worst = 0.0;
    meeting_point(s, axes, worst);
    gap = std::max(gap, worst);
  };
  auto parallel = [&](int a, int b) { gap = std::max(gap, off_parallel(s.h[a], s.h[b]) * length); };
  switch (s.family) {
    case AnalyticFamily::spherical_wrist:
      meet({3, 4, 5});
      parallel(1, 2);
      break;
    case AnalyticFamily::three_parallel:
      parallel(1, 2);
      parallel(1, 3);
      meet({4, 5});
      break;
    case AnalyticFamily::intersecting_shoulder:
      meet({3, 4, 5});
      meet({0, 1});
      break;
  }
  return gap;
}

}  // namespace

AnalyticDetection detect_analytic(const Model& model, int tip_frame, double tolerance) {
  AnalyticDetection out;
  std::optional<SerialChain> chain;
  try {
    chain.emplace(model, tip_frame);
  } catch (const Error& e) {
    out.reason = e.what();
    return out;
  }
  const auto& links = chain->links();
  if (links.size() != 6 || chain->variables() != 6) {
    out.reason = fmt::format("not a six-joint chain ({} moving joints, {} variables)", links.size(),
                             chain->variables());
    return out;
  }
  AnalyticStructure s;
  Data data(model);
  forward_kinematics(model, data, Eigen::VectorXd::Zero(model.dof()));
  for (int i = 0; i < 6; ++i) {
    const SerialChain::Link& link = links[static_cast<size_t>(i)];
    const Joint& joint = model.joints()[static_cast<size_t>(link.joint)];
    if (link.prismatic || link.variable != i || link.gain != 1.0 || link.offset != 0.0) {
      out.reason = fmt::format(
          "joint {} ('{}') is {}: only six independent revolute joints have "
          "a closed form here",
          i + 1, joint.name, link.prismatic ? "prismatic" : "a mimic joint");
      return out;
    }
    const Eigen::Isometry3d& T = data.T_root_frame[static_cast<size_t>(joint.child_frame)];
    s.h[i] = (T.linear() * joint.axis).normalized();
    s.p[i] = T.translation();
    s.q_index[i] = chain->dofs()[static_cast<size_t>(i)];
    s.lower[i] = chain->lower()[i];
    s.upper[i] = chain->upper()[i];
  }
  s.M = data.T_root_frame[static_cast<size_t>(tip_frame)];

  const std::string forward = find_family(s, tolerance, Numbering{false});
  if (forward.empty()) {
    s.ideal_gap_m = ideal_gap(s);
    out.structure = s;
    return out;
  }
  // Read from the tip: the same tests on the reversed chain, reported in this chain's numbers.
  AnalyticStructure r = reversed_chain(s);
  const std::string backward = find_family(r, tolerance, Numbering{true});
  if (backward.empty()) {
    s.family = r.family;
    s.reversed = true;
    s.centre = r.centre;
    s.shoulder = r.shoulder;
    s.ideal_gap_m = ideal_gap(r);
    out.structure = s;
    return out;
  }
  out.reason =
      fmt::format("no closed-form family, read from the base: {}; nor read from the tip: {}",
                  forward, backward);
  return out;
}

double chain_length(const AnalyticStructure& s) {
  double length = 0.0;
  for (int i = 0; i < 5; ++i) length += (s.p[i + 1] - s.p[i]).norm();
  return length + (s.M.translation() - s.p[5]).norm();
}

AnalyticStructure reversed_chain(const AnalyticStructure& s) {
  AnalyticStructure r = s;
  const Eigen::Isometry3d M_inv = s.M.inverse(Eigen::Isometry);
  for (int i = 0; i < 6; ++i) {
    r.h[i] = -(M_inv.linear() * s.h[5 - i]);
    r.p[i] = M_inv * s.p[5 - i];
    r.q_index[i] = s.q_index[5 - i];
    r.lower[i] = s.lower[5 - i];
    r.upper[i] = s.upper[5 - i];
  }
  r.M = M_inv;
  return r;
}

}  // namespace armkin
