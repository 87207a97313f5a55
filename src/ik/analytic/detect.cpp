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

std::string check_parallel(const AnalyticStructure& s, int a, int b, double tolerance, bool want) {
  const double d = off_parallel(s.h[a], s.h[b]);
  if (want && d > tolerance) {
    return fmt::format("axes {} and {} are not parallel (sine of their angle {:.3g} > {:.0e})",
                       a + 1, b + 1, d, tolerance);
  }
  if (!want && d <= tolerance) {
    return fmt::format("axes {} and {} are parallel (sine {:.3g})", a + 1, b + 1, d);
  }
  return "";
}

/// Spherical wrist with intersecting shoulder (solve_intersecting.cpp): axes 4, 5, 6 meet in the
/// wrist centre, axes 1 and 2 in the shoulder point, and neither point lies on axis 3 (else q3
/// could not change their distance). Sets s.centre and s.shoulder; "" when it applies.
std::string check_intersecting(AnalyticStructure& s, double tolerance) {
  double worst = 0.0;
  s.centre = meeting_point(s, {3, 4, 5}, worst);
  if (worst > tolerance) {
    return fmt::format("axes 4, 5, 6 miss a common point by {:.4g} m (> {:.0e} m)", worst,
                       tolerance);
  }
  const std::tuple<int, int, bool> tests[] = {{0, 1, false}, {3, 4, false}, {4, 5, false}};
  for (auto [a, b, want] : tests) {
    if (std::string r = check_parallel(s, a, b, tolerance, want); !r.empty()) return r;
  }
  const double d = line_distance(s.p[0], s.h[0], s.p[1], s.h[1]);
  if (d > tolerance) {
    return fmt::format("axes 1 and 2 miss each other by {:.4g} m (> {:.0e} m)", d, tolerance);
  }
  s.shoulder = meeting_point(s, {0, 1}, worst);
  const double off_shoulder = (s.shoulder - s.p[2]).cross(s.h[2]).norm();
  const double off_centre = (s.centre - s.p[2]).cross(s.h[2]).norm();
  if (std::min(off_shoulder, off_centre) <= tolerance) {
    return fmt::format("axis 3 passes through the {} ({:.3g} m <= {:.0e} m)",
                       off_shoulder <= off_centre ? "shoulder point" : "wrist centre",
                       std::min(off_shoulder, off_centre), tolerance);
  }
  return "";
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

  // Spherical wrist: axes 4, 5, 6 through one point; axes 2 and 3 parallel; 1 not parallel to 2;
  // 4 not parallel to 5, nor 5 to 6.
  std::string spherical;
  {
    double worst = 0.0;
    s.centre = meeting_point(s, {3, 4, 5}, worst);
    if (worst > tolerance) {
      spherical = fmt::format("axes 4, 5, 6 miss a common point by {:.4g} m (> {:.0e} m)", worst,
                              tolerance);
    }
    const std::tuple<int, int, bool> tests[] = {
        {1, 2, true}, {0, 1, false}, {3, 4, false}, {4, 5, false}};
    for (auto [a, b, want] : tests) {
      if (!spherical.empty()) break;
      spherical = check_parallel(s, a, b, tolerance, want);
    }
    if (spherical.empty()) {
      s.family = AnalyticFamily::spherical_wrist;
      out.structure = s;
      return out;
    }
  }
  // Three parallel: axes 2, 3, 4 parallel, 5 and 6 meet, 1 and 5 not parallel to 2.
  std::string parallel;
  const std::tuple<int, int, bool> tests[] = {
      {1, 2, true}, {1, 3, true}, {0, 1, false}, {1, 4, false}, {4, 5, false}};
  for (auto [a, b, want] : tests) {
    if (!parallel.empty()) break;
    parallel = check_parallel(s, a, b, tolerance, want);
  }
  if (parallel.empty()) {
    const double d = line_distance(s.p[4], s.h[4], s.p[5], s.h[5]);
    if (d > tolerance) {
      parallel = fmt::format("axes 5 and 6 miss each other by {:.4g} m (> {:.0e} m)", d, tolerance);
    } else {
      double worst = 0.0;
      s.centre = meeting_point(s, {4, 5}, worst);
      s.family = AnalyticFamily::three_parallel;
      out.structure = s;
      return out;
    }
  }
  const std::string intersecting = check_intersecting(s, tolerance);
  if (intersecting.empty()) {
    s.family = AnalyticFamily::intersecting_shoulder;
    out.structure = s;
    return out;
  }
  out.reason = fmt::format(
      "no closed-form family: spherical wrist: {}; three parallel axes: {}; spherical wrist, "
      "intersecting shoulder: {}",
      spherical, parallel, intersecting);
  return out;
}

}  // namespace armkin
