#include "armkin/dynamics/inertia.hpp"

#include <fmt/format.h>

#include <cmath>

#include "armkin/error.hpp"

namespace armkin {

namespace {

// [v]x [v]x = v v^T - |v|^2 I: the parallel-axis term is -m [c]x^2.
Eigen::Matrix3d parallel_axis(double mass, const Eigen::Vector3d& c) {
  return mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
}

}  // namespace

Inertia Inertia::from_principal_frame(double mass, const Eigen::Isometry3d& T_link_F,
                                      const Eigen::Matrix3d& I_F) {
  Inertia inertia;
  inertia.mass = mass;
  inertia.com = T_link_F.translation();
  const Eigen::Matrix3d& R = T_link_F.linear();
  inertia.I_com = R * I_F * R.transpose();
  return inertia;
}

Eigen::Matrix3d Inertia::I_origin() const {
  return I_com + parallel_axis(mass, com);
}

Inertia Inertia::expressed_in(const Eigen::Isometry3d& T_A_link) const {
  Inertia out;
  out.mass = mass;
  out.com = T_A_link * com;
  const Eigen::Matrix3d& R = T_A_link.linear();
  out.I_com = R * I_com * R.transpose();
  return out;
}

void Inertia::validate(std::string_view where) const {
  if (!std::isfinite(mass) || mass < 0.0) {
    throw Error(fmt::format("{}: mass {} kg: expected a finite value >= 0", where, mass));
  }
  if (!com.allFinite() || !I_com.allFinite()) {
    throw Error(fmt::format("{}: centre of mass and inertia tensor must be finite", where));
  }
  const double scale = std::max(1.0, I_com.cwiseAbs().maxCoeff());
  if ((I_com - I_com.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
    throw Error(fmt::format("{}: inertia tensor is not symmetric", where));
  }
}

Inertia combined(const Inertia& a, const Inertia& b) {
  Inertia out;
  out.mass = a.mass + b.mass;
  if (out.mass > 0.0) out.com = (a.mass * a.com + b.mass * b.com) / out.mass;
  out.I_com = a.I_com + parallel_axis(a.mass, a.com - out.com) + b.I_com +
              parallel_axis(b.mass, b.com - out.com);
  return out;
}

}  // namespace armkin
