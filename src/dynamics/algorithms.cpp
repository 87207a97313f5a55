// Recursive Newton-Euler (inverse dynamics), composite rigid body (mass matrix) and Cholesky
// forward dynamics, in body coordinates (Featherstone, "Rigid Body Dynamics Algorithms", 2008,
// ch. 5-6), with spatial vectors kept as angular and linear 3-vectors.
#include "armkin/dynamics/algorithms.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "../detail/axis_rotation.hpp"
#include "../detail/dynamics_plan.hpp"
#include "../detail/sincos.hpp"
#include "armkin/error.hpp"
#include "armkin/kinematics.hpp"

namespace armkin {

namespace {

using detail::DynamicsBody;
using detail::DynamicsPlan;
using Eigen::Matrix3d;
using Eigen::Vector3d;

void check_data(const Model& model, const DynamicsData& data, const char* where) {
  if (data.model_id != &model.dynamics_plan()) {
    throw Error(fmt::format("{}: the DynamicsData was built for another model than '{}'", where,
                            model.name()));
  }
}

void check_vector(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& x, const char* where,
                  const char* what) {
  if (x.size() != model.dof() || !x.allFinite()) {
    check_configuration(model, x, fmt::format("{}: {}", where, what));
  }
}

/// data.R_parent_body and data.p_parent_body of every body for q. The sines and cosines come 8
/// at a time from the kinematics' branch-free sincos_batch (a block on the stack, zero-padded),
/// not from libm's sin and cos (a quarter of the mass matrix's time when they did).
void place_bodies(const DynamicsPlan& plan, DynamicsData& data,
                  const Eigen::Ref<const Eigen::VectorXd>& q) {
  constexpr size_t kBlock = 8;
  alignas(64) double values[kBlock], sin[kBlock], cos[kBlock];
  const size_t n_bodies = plan.bodies.size();
  for (size_t first = 0; first < n_bodies; first += kBlock) {
    const size_t count = std::min(kBlock, n_bodies - first);
    for (size_t i = 0; i < kBlock; ++i) {
      const DynamicsBody* body = i < count ? &plan.bodies[first + i] : nullptr;
      values[i] = body ? body->gain * q[body->q_index] + body->offset : 0.0;
    }
    detail::sincos_batch(values, sin, cos, static_cast<int>(kBlock));
    for (size_t i = 0; i < count; ++i) {
      const size_t b = first + i;
      const DynamicsBody& body = plan.bodies[b];
      if (body.prismatic) {
        data.R_parent_body[b] = body.R_parent_joint;
        data.p_parent_body[b] = body.p_parent_joint + body.R_parent_joint * (body.axis * values[i]);
      } else if (body.axis_index >= 0) {
        // R0 Rot(axis k, value): columns a and b of R0 mixed, column k kept.
        const int k = body.axis_index, ka = (k + 1) % 3, kb = (k + 2) % 3;
        const double s = body.axis_sign * sin[i], c = cos[i];
        const Matrix3d& R0 = body.R_parent_joint;
        Matrix3d& R = data.R_parent_body[b];
        R.col(k) = R0.col(k);
        R.col(ka) = c * R0.col(ka) + s * R0.col(kb);
        R.col(kb) = c * R0.col(kb) - s * R0.col(ka);
        data.p_parent_body[b] = body.p_parent_joint;
      } else {
        data.R_parent_body[b].noalias() =
            body.R_parent_joint * detail::axis_rotation(body.axis, sin[i], cos[i]);
        data.p_parent_body[b] = body.p_parent_joint;
      }
    }
  }
}

/// axis . x, a component pick when the joint axis is a coordinate axis (most URDF arms).
inline double along_axis(const DynamicsBody& body, const Vector3d& x) {
  return body.axis_index >= 0 ? body.axis_sign * x[body.axis_index] : body.axis.dot(x);
}

/// The joint's share of a body force (n, f): its torque (revolute) or force (prismatic).
inline double joint_force(const DynamicsBody& body, const Vector3d& n, const Vector3d& f) {
  return along_axis(body, body.prismatic ? f : n);
}

/// Recursive Newton-Euler into data.tau; qd or qdd may be data.zeros. With `gravity` false,
/// neither gravity nor the tool wrench acts.
void rnea(const Model& model, DynamicsData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
          const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& qdd,
          bool gravity) {
  const DynamicsPlan& plan = model.dynamics_plan();
  place_bodies(plan, data, q);
  const Vector3d a_root = gravity ? Vector3d(-data.gravity_root) : Vector3d::Zero();
  const Vector3d zero = Vector3d::Zero();
  const size_t n_bodies = plan.bodies.size();
  // Forward: velocities, accelerations and the force each body needs (Newton-Euler).
  for (size_t b = 0; b < n_bodies; ++b) {
    const DynamicsBody& body = plan.bodies[b];
    const Matrix3d& R = data.R_parent_body[b];
    const Vector3d& p = data.p_parent_body[b];
    const int parent = body.parent;
    const auto pb = static_cast<size_t>(parent);
    const Vector3d& wp = parent < 0 ? zero : data.w[pb];
    const Vector3d& vp = parent < 0 ? zero : data.v[pb];
    const Vector3d& dwp = parent < 0 ? zero : data.dw[pb];
    const Vector3d& dvp = parent < 0 ? a_root : data.dv[pb];
    const double rate = body.gain * qd[body.q_index];
    const double accel = body.gain * qdd[body.q_index];
    Vector3d w = R.transpose() * wp;
    Vector3d v = R.transpose() * (vp + wp.cross(p));
    Vector3d dw = R.transpose() * dwp;
    Vector3d dv = R.transpose() * (dvp + dwp.cross(p));
    const Vector3d s_rate = body.axis * rate;
    if (body.prismatic) {
      v += s_rate;
      dv += body.axis * accel + w.cross(s_rate);
    } else {
      w += s_rate;
      dw += body.axis * accel + w.cross(s_rate);
      dv += v.cross(s_rate);
    }
    // Momentum (I v) and force I a + v x* (I v).
    const Vector3d hv = body.I_origin * w + body.h.cross(v);
    const Vector3d lv = body.mass * v - body.h.cross(w);
    data.n[b] = body.I_origin * dw + body.h.cross(dv) + w.cross(hv) + v.cross(lv);
    data.f[b] = body.mass * dv - body.h.cross(dw) + w.cross(lv);
    data.w[b] = w;
    data.v[b] = v;
    data.dw[b] = dw;
    data.dv[b] = dv;
  }
  const int tool_body = plan.frame_body[static_cast<size_t>(model.tool_frame())];
  if (gravity && tool_body >= 0 && !data.wrench_tool_root.isZero(0.0)) {
    // The body's rotation in the root frame, then the wrench in body axes about its origin.
    const auto tb = static_cast<size_t>(tool_body);
    Matrix3d R_root_body = Matrix3d::Identity();
    for (int b = tool_body; b >= 0; b = plan.bodies[static_cast<size_t>(b)].parent) {
      R_root_body = data.R_parent_body[static_cast<size_t>(b)] * R_root_body;
    }
    const Vector3d t = plan.T_body_frame[static_cast<size_t>(model.tool_frame())].translation();
    const Vector3d F = R_root_body.transpose() * data.wrench_tool_root.head<3>();
    const Vector3d N = R_root_body.transpose() * data.wrench_tool_root.tail<3>() + t.cross(F);
    data.f[tb] -= F;
    data.n[tb] -= N;
  }
  // Backward: joint forces, and each body's force passed on to its parent.
  data.tau.setZero();
  for (size_t b = n_bodies; b-- > 0;) {
    const DynamicsBody& body = plan.bodies[b];
    data.tau[body.q_index] += body.gain * joint_force(body, data.n[b], data.f[b]);
    if (body.parent < 0) continue;
    const auto pb = static_cast<size_t>(body.parent);
    const Vector3d Rf = data.R_parent_body[b] * data.f[b];
    data.f[pb] += Rf;
    data.n[pb] += data.R_parent_body[b] * data.n[b] + data.p_parent_body[b].cross(Rf);
  }
}

/// Composite rigid body algorithm into data.M (placements already in data), in root axes about
/// the root origin: each body's inertia and joint motion are moved there once, the composites are
/// then plain sums, and each entry M_ji = S_j . (Ic_i S_i) is a 6-term dot product (no force
/// carried up the chain body by body).
void crba(const DynamicsPlan& plan, DynamicsData& data) {
  const size_t n_bodies = plan.bodies.size();
  // Root to tip: pose in the root, the joint motion S, the body's inertia about the root origin.
  // Shifting an inertia (m, h, I) by p: h' = h + m p and I' = I - ([h][p] + [p][h] + m [p][p]);
  // as [a][b] = b a^T - (a . b) 1, the bracket is p g^T + g p^T - 2 (p . g) 1, g = h + m p / 2.
  for (size_t b = 0; b < n_bodies; ++b) {
    const DynamicsBody& body = plan.bodies[b];
    Matrix3d& R = data.R_root_body[b];
    Vector3d& p = data.p_root_body[b];
    if (body.parent < 0) {
      R = data.R_parent_body[b];
      p = data.p_parent_body[b];
    } else {
      const auto pb = static_cast<size_t>(body.parent);
      R.noalias() = data.R_root_body[pb] * data.R_parent_body[b];
      p = data.p_root_body[pb] + data.R_root_body[pb] * data.p_parent_body[b];
    }
    const Vector3d axis_root = body.axis_index >= 0
                                   ? Vector3d(body.axis_sign * R.col(body.axis_index))
                                   : Vector3d(R * body.axis);
    if (body.prismatic) {
      data.S_w_root[b].setZero();
      data.S_v_root[b] = axis_root;
    } else {
      data.S_w_root[b] = axis_root;
      data.S_v_root[b] = p.cross(axis_root);
    }
    const double m = body.mass;
    const Vector3d h = R * body.h;  // about the body origin, root axes
    const Vector3d g = h + 0.5 * m * p;
    Matrix3d RI;
    RI.noalias() = R * body.I_origin;
    Matrix3d& I = data.Ic_rot[b];
    I.noalias() = RI * R.transpose();
    I.noalias() -= p * g.transpose() + g * p.transpose();
    I.diagonal().array() += 2.0 * p.dot(g);
    data.Ic_h[b] = h + m * p;
    data.Ic_mass[b] = m;
  }
  // Tip to root: composite inertias, all about the same point in the same axes.
  for (size_t b = n_bodies; b-- > 0;) {
    const int parent = plan.bodies[b].parent;
    if (parent < 0) continue;
    const auto pb = static_cast<size_t>(parent);
    data.Ic_rot[pb] += data.Ic_rot[b];
    data.Ic_h[pb] += data.Ic_h[b];
    data.Ic_mass[pb] += data.Ic_mass[b];
  }
  data.M.setZero();
  for (size_t i = 0; i < n_bodies; ++i) {
    const DynamicsBody& body = plan.bodies[i];
    const Vector3d& sw = data.S_w_root[i];
    const Vector3d& sv = data.S_v_root[i];
    const Vector3d& h = data.Ic_h[i];
    // F = Ic S (n = I w + h x v, f = m v - h x w): the force that accelerates the composite body
    // by the joint's unit motion; its share along joint j's motion is S_j . F.
    const Vector3d n = data.Ic_rot[i] * sw + h.cross(sv);
    const Vector3d f = data.Ic_mass[i] * sv - h.cross(sw);
    const int qi = body.q_index;
    data.M(qi, qi) += body.gain * body.gain * (sw.dot(n) + sv.dot(f));
    for (int j = body.parent; j >= 0; j = plan.bodies[static_cast<size_t>(j)].parent) {
      const auto jb = static_cast<size_t>(j);
      const DynamicsBody& other = plan.bodies[jb];
      const double value =
          body.gain * other.gain * (data.S_w_root[jb].dot(n) + data.S_v_root[jb].dot(f));
      data.M(qi, other.q_index) += value;
      data.M(other.q_index, qi) += value;
    }
  }
}

}  // namespace

const Eigen::VectorXd& inverse_dynamics(const Model& model, DynamicsData& data,
                                        const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& qd,
                                        const Eigen::Ref<const Eigen::VectorXd>& qdd) {
  constexpr const char* where = "inverse dynamics";
  check_data(model, data, where);
  check_vector(model, q, where, "q");
  check_vector(model, qd, where, "qd");
  check_vector(model, qdd, where, "qdd");
  rnea(model, data, q, qd, qdd, true);
  return data.tau;
}

const Eigen::VectorXd& gravity_torques(const Model& model, DynamicsData& data,
                                       const Eigen::Ref<const Eigen::VectorXd>& q) {
  constexpr const char* where = "gravity torques";
  check_data(model, data, where);
  check_vector(model, q, where, "q");
  rnea(model, data, q, data.zeros, data.zeros, true);
  return data.tau;
}

const Eigen::VectorXd& coriolis_torques(const Model& model, DynamicsData& data,
                                        const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& qd) {
  constexpr const char* where = "Coriolis torques";
  check_data(model, data, where);
  check_vector(model, q, where, "q");
  check_vector(model, qd, where, "qd");
  rnea(model, data, q, qd, data.zeros, false);
  return data.tau;
}

const Eigen::MatrixXd& mass_matrix(const Model& model, DynamicsData& data,
                                   const Eigen::Ref<const Eigen::VectorXd>& q) {
  constexpr const char* where = "mass matrix";
  check_data(model, data, where);
  check_vector(model, q, where, "q");
  place_bodies(model.dynamics_plan(), data, q);
  crba(model.dynamics_plan(), data);
  return data.M;
}

const Eigen::VectorXd& forward_dynamics(const Model& model, DynamicsData& data,
                                        const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& qd,
                                        const Eigen::Ref<const Eigen::VectorXd>& tau) {
  constexpr const char* where = "forward dynamics";
  check_data(model, data, where);
  check_vector(model, q, where, "q");
  check_vector(model, qd, where, "qd");
  check_vector(model, tau, where, "tau");
  rnea(model, data, q, qd, data.zeros, true);  // bias C qd + g, placements
  crba(model.dynamics_plan(), data);
  const Eigen::Index dof = model.dof();
  auto& L = data.L;
  auto& x = data.qdd;
  x = tau - data.tau;
  // Cholesky M = L L^T, column by column (lower triangle only).
  const double scale = data.M.diagonal().cwiseAbs().maxCoeff();
  for (Eigen::Index j = 0; j < dof; ++j) {
    double d = data.M(j, j);
    for (Eigen::Index k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    if (!(d > 1e-14 * scale)) {
      throw Error(fmt::format(
          "forward dynamics of model '{}': the mass matrix is not positive definite at joint "
          "'{}' (does it move no mass? give its links <inertial>)",
          model.name(), model.dof_names()[static_cast<size_t>(j)]));
    }
    L(j, j) = std::sqrt(d);
    const double inv = 1.0 / L(j, j);
    for (Eigen::Index i = j + 1; i < dof; ++i) {
      double e = data.M(i, j);
      for (Eigen::Index k = 0; k < j; ++k) e -= L(i, k) * L(j, k);
      L(i, j) = e * inv;
    }
  }
  for (Eigen::Index i = 0; i < dof; ++i) {  // L y = x
    double e = x[i];
    for (Eigen::Index k = 0; k < i; ++k) e -= L(i, k) * x[k];
    x[i] = e / L(i, i);
  }
  for (Eigen::Index i = dof; i-- > 0;) {  // L^T qdd = y
    double e = x[i];
    for (Eigen::Index k = i + 1; k < dof; ++k) e -= L(k, i) * x[k];
    x[i] = e / L(i, i);
  }
  return data.qdd;
}

double kinetic_energy(const Model& model, DynamicsData& data,
                      const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& qd) {
  check_vector(model, qd, "kinetic energy", "qd");
  mass_matrix(model, data, q);
  double twice = 0.0;  // qd^T M qd without a temporary vector
  for (Eigen::Index j = 0; j < qd.size(); ++j) twice += qd[j] * data.M.col(j).dot(qd);
  return 0.5 * twice;
}

double potential_energy(const Model& model, DynamicsData& data,
                        const Eigen::Ref<const Eigen::VectorXd>& q) {
  constexpr const char* where = "potential energy";
  check_data(model, data, where);
  check_vector(model, q, where, "q");
  const DynamicsPlan& plan = model.dynamics_plan();
  place_bodies(plan, data, q);
  double energy = 0.0;
  std::vector<Vector3d>& p_root = data.v;  // body origins in the root frame (scratch)
  for (size_t b = 0; b < plan.bodies.size(); ++b) {
    const int parent = plan.bodies[b].parent;
    if (parent < 0) {
      data.R_root_body[b] = data.R_parent_body[b];
      p_root[b] = data.p_parent_body[b];
    } else {
      const auto pb = static_cast<size_t>(parent);
      data.R_root_body[b] = data.R_root_body[pb] * data.R_parent_body[b];
      p_root[b] = p_root[pb] + data.R_root_body[pb] * data.p_parent_body[b];
    }
    // m g . c_root = g . (m p + R h)
    const Vector3d first_moment =
        plan.bodies[b].mass * p_root[b] + data.R_root_body[b] * plan.bodies[b].h;
    energy -= data.gravity_root.dot(first_moment);
  }
  return energy;
}

double moving_mass(const Model& model) {
  double mass = 0.0;
  for (const auto& body : model.dynamics_plan().bodies) mass += body.mass;
  return mass;
}

double total_mass(const Model& model) {
  return moving_mass(model) + model.dynamics_plan().base_mass;
}

}  // namespace armkin
