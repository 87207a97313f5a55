// Recursive Newton-Euler (inverse dynamics), composite rigid body (mass matrix) and Cholesky
// forward dynamics, in body coordinates (Featherstone, "Rigid Body Dynamics Algorithms", 2008,
// ch. 5-6), with spatial vectors kept as angular and linear 3-vectors.
#include "armkin/dynamics/algorithms.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "../detail/dynamics_plan.hpp"
#include "../detail/lanes.hpp"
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

/// The placement of every body in its parent for q, into data.bodies: R = R0 Rot_z(value) for
/// a revolute joint (columns 0 and 1 of R0 mixed), p = p0 + value z0 for a prismatic one. The
/// sines and cosines come 8 at a time from the kinematics' branch-free sincos_batch (a block on
/// the stack, zero-padded, filled in one loop: a separate padding loop stalls its vector loads),
/// not from libm's sin and cos.
[[gnu::always_inline]] inline void place_bodies(const DynamicsPlan& plan, DynamicsData& data,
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
      const DynamicsBody& body = plan.bodies[first + i];
      DynamicsData::BodyState& state = data.bodies[first + i];
      const Matrix3d& R0 = body.R_parent_joint;
      if (body.prismatic) {
        state.R_parent_body = R0;
        state.p_parent_body = body.p_parent_joint + values[i] * R0.col(2);
      } else {
        const double s = sin[i], c = cos[i];
        state.R_parent_body.col(0) = c * R0.col(0) + s * R0.col(1);
        state.R_parent_body.col(1) = c * R0.col(1) - s * R0.col(0);
        state.R_parent_body.col(2) = R0.col(2);
        state.p_parent_body = body.p_parent_joint;
      }
    }
  }
}

/// What recursive Newton-Euler computes: everything, the bias C qd + g (qdd = 0) or gravity
/// alone (qd = qdd = 0: no velocities, so no velocity products).
enum class Terms { all, bias, gravity };

/// x x (0, 0, r): the cross product with a motion along z.
[[gnu::always_inline]] inline Vector3d cross_z(const Vector3d& x, double r) {
  return Vector3d(x.y() * r, -x.x() * r, 0.0);
}

/// Recursive Newton-Euler into data.tau (placements already in data); `qd` is unused for
/// Terms::gravity, `qdd` unless Terms::all. The root moves with acceleration a_root (minus
/// gravity, or zero). Body axes have z along the joint, so the joint's motion is a component.
template <Terms kTerms>
[[gnu::always_inline]] inline void rnea(const Model& model, DynamicsData& data,
                                        const Eigen::Ref<const Eigen::VectorXd>& qd,
                                        const Eigen::Ref<const Eigen::VectorXd>& qdd,
                                        const Vector3d& a_root, bool wrench) {
  constexpr bool kVelocity = kTerms != Terms::gravity;
  const DynamicsPlan& plan = model.dynamics_plan();
  const size_t n_bodies = plan.bodies.size();
  DynamicsData::BodyState* states = data.bodies.data();
  // Forward: velocities, accelerations and the force each body needs (Newton-Euler).
  for (size_t b = 0; b < n_bodies; ++b) {
    const DynamicsBody& body = plan.bodies[b];
    DynamicsData::BodyState& st = states[b];
    const Matrix3d& R = st.R_parent_body;
    const Vector3d& p = st.p_parent_body;
    const double rate = kVelocity ? body.gain * qd[body.q_index] : 0.0;
    const double accel = kTerms == Terms::all ? body.gain * qdd[body.q_index] : 0.0;
    Vector3d w, v, dw, dv;
    if (body.parent < 0) {  // the root: still, accelerating by a_root
      w.setZero();
      v.setZero();
      dw.setZero();
      dv.noalias() = R.transpose() * a_root;
    } else {
      const DynamicsData::BodyState& parent = states[body.parent];
      if constexpr (kVelocity) {
        w.noalias() = R.transpose() * parent.w;
        v.noalias() = R.transpose() * (parent.v + parent.w.cross(p));
      }
      dw.noalias() = R.transpose() * parent.dw;
      dv.noalias() = R.transpose() * (parent.dv + parent.dw.cross(p));
    }
    if (body.prismatic) {
      if constexpr (kVelocity) {
        v.z() += rate;
        dv += cross_z(w, rate);
      }
      dv.z() += accel;
    } else {
      if constexpr (kVelocity) {
        w.z() += rate;
        dw += cross_z(w, rate);
        dv += cross_z(v, rate);
      }
      dw.z() += accel;
    }
    // The force I a + v x* (I v), with the momentum I v = (I w + h x v, m v - h x w).
    const Vector3d& h = body.h;
    if constexpr (kVelocity) {
      const Vector3d hv = body.I_origin * w + h.cross(v);
      const Vector3d lv = body.mass * v - h.cross(w);
      st.n.noalias() = body.I_origin * dw + h.cross(dv) + w.cross(hv) + v.cross(lv);
      st.f.noalias() = body.mass * dv - h.cross(dw) + w.cross(lv);
      st.w = w;
      st.v = v;
    } else {
      st.n.noalias() = body.I_origin * dw + h.cross(dv);
      st.f.noalias() = body.mass * dv - h.cross(dw);
    }
    st.dw = dw;
    st.dv = dv;
  }
  const int tool_body = plan.frame_body[static_cast<size_t>(model.tool_frame())];
  if (wrench && tool_body >= 0 && !data.wrench_tool_root.isZero(0.0)) {
    // The body's rotation in the root frame, then the wrench in body axes about its origin.
    const auto tb = static_cast<size_t>(tool_body);
    Matrix3d R_root_body = Matrix3d::Identity();
    for (int b = tool_body; b >= 0; b = plan.bodies[static_cast<size_t>(b)].parent) {
      R_root_body = states[b].R_parent_body * R_root_body;
    }
    const Vector3d t = plan.T_body_frame[static_cast<size_t>(model.tool_frame())].translation();
    const Vector3d F = R_root_body.transpose() * data.wrench_tool_root.head<3>();
    const Vector3d N = R_root_body.transpose() * data.wrench_tool_root.tail<3>() + t.cross(F);
    states[tb].f -= F;
    states[tb].n -= N;
  }
  // Backward: joint forces (the z components), each body's force passed on to its parent.
  data.tau.setZero();
  double* tau = data.tau.data();
  for (size_t b = n_bodies; b-- > 0;) {
    const DynamicsBody& body = plan.bodies[b];
    const DynamicsData::BodyState& st = states[b];
    tau[body.q_index] += body.gain * (body.prismatic ? st.f.z() : st.n.z());
    if (body.parent < 0) continue;
    DynamicsData::BodyState& parent = states[body.parent];
    const Vector3d Rf = st.R_parent_body * st.f;
    parent.f += Rf;
    parent.n += st.R_parent_body * st.n + st.p_parent_body.cross(Rf);
  }
}

/// Each body's pose in the root frame into data.composites (placements already in data).
[[gnu::always_inline]] inline void place_in_root(const DynamicsPlan& plan, DynamicsData& data) {
  const size_t n_bodies = plan.bodies.size();
  for (size_t b = 0; b < n_bodies; ++b) {
    const DynamicsData::BodyState& st = data.bodies[b];
    DynamicsData::CompositeState& c = data.composites[b];
    const int parent = plan.bodies[b].parent;
    if (parent < 0) {
      c.R_root_body = st.R_parent_body;
      c.p_root_body = st.p_parent_body;
    } else {
      const DynamicsData::CompositeState& cp = data.composites[static_cast<size_t>(parent)];
      c.R_root_body.noalias() = cp.R_root_body * st.R_parent_body;
      c.p_root_body.noalias() = cp.p_root_body + cp.R_root_body * st.p_parent_body;
    }
  }
}

/// Composite rigid body algorithm into data.M (placements already in data), in root axes about
/// the root origin: each body's inertia and joint motion are moved there once, the composites are
/// then plain sums, and each entry M_ji = S_j . (Ic_i S_i) is a 6-term dot product (no force
/// carried up the chain body by body).
[[gnu::always_inline]] inline void crba(const DynamicsPlan& plan, DynamicsData& data) {
  const size_t n_bodies = plan.bodies.size();
  // Root to tip: the pose in the root, the joint motion S (z of the body in root axes), the body's inertia about the root origin.
  // Shifting an inertia (m, h, I) by p: h' = h + m p and I' = I - ([h][p] + [p][h] + m [p][p]);
  // as [a][b] = b a^T - (a . b) 1, the bracket is p g^T + g p^T - 2 (p . g) 1, g = h + m p / 2.
  for (size_t b = 0; b < n_bodies; ++b) {
    const DynamicsBody& body = plan.bodies[b];
    DynamicsData::CompositeState& c = data.composites[b];
    const DynamicsData::BodyState& st = data.bodies[b];
    Matrix3d& R = c.R_root_body;
    Vector3d& p = c.p_root_body;
    if (body.parent < 0) {
      R = st.R_parent_body;
      p = st.p_parent_body;
    } else {
      const DynamicsData::CompositeState& cp = data.composites[static_cast<size_t>(body.parent)];
      R.noalias() = cp.R_root_body * st.R_parent_body;
      p.noalias() = cp.p_root_body + cp.R_root_body * st.p_parent_body;
    }
    const Vector3d axis_root = R.col(2);
    if (body.prismatic) {
      c.S_w_root.setZero();
      c.S_v_root = axis_root;
    } else {
      c.S_w_root = axis_root;
      c.S_v_root = p.cross(axis_root);
    }
    const double m = body.mass;
    const Vector3d h = R * body.h;  // about the body origin, root axes
    const Vector3d g = h + 0.5 * m * p;
    Matrix3d RI;
    RI.noalias() = R * body.I_origin;
    Matrix3d& I = c.Ic_rot;
    I.noalias() = RI * R.transpose();
    I.noalias() -= p * g.transpose() + g * p.transpose();
    I.diagonal().array() += 2.0 * p.dot(g);
    c.Ic_h = h + m * p;
    c.Ic_mass = m;
  }
  // Tip to root: composite inertias, all about the same point in the same axes.
  for (size_t b = n_bodies; b-- > 0;) {
    const int parent = plan.bodies[b].parent;
    if (parent < 0) continue;
    DynamicsData::CompositeState& cp = data.composites[static_cast<size_t>(parent)];
    const DynamicsData::CompositeState& c = data.composites[b];
    cp.Ic_rot += c.Ic_rot;
    cp.Ic_h += c.Ic_h;
    cp.Ic_mass += c.Ic_mass;
  }
  data.M.setZero();
  for (size_t i = 0; i < n_bodies; ++i) {
    const DynamicsBody& body = plan.bodies[i];
    const DynamicsData::CompositeState& c = data.composites[i];
    const Vector3d& sw = c.S_w_root;
    const Vector3d& sv = c.S_v_root;
    const Vector3d& h = c.Ic_h;
    // F = Ic S (n = I w + h x v, f = m v - h x w): the force that accelerates the composite body
    // by the joint's unit motion; its share along joint j's motion is S_j . F.
    const Vector3d n = c.Ic_rot * sw + h.cross(sv);
    const Vector3d f = c.Ic_mass * sv - h.cross(sw);
    const int qi = body.q_index;
    data.M(qi, qi) += body.gain * body.gain * (sw.dot(n) + sv.dot(f));
    for (int j = body.parent; j >= 0; j = plan.bodies[static_cast<size_t>(j)].parent) {
      const auto jb = static_cast<size_t>(j);
      const DynamicsBody& other = plan.bodies[jb];
      const DynamicsData::CompositeState& cj = data.composites[jb];
      const double value = body.gain * other.gain * (cj.S_w_root.dot(n) + cj.S_v_root.dot(f));
      data.M(qi, other.q_index) += value;
      data.M(other.q_index, qi) += value;
    }
  }
}

/// Solves M qdd = tau - data.tau (the bias) into data.qdd by the Cholesky factor L of data.M.
[[gnu::always_inline]] inline void solve_cholesky(const Model& model, DynamicsData& data,
                                                  const Eigen::Ref<const Eigen::VectorXd>& tau) {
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
}

}  // namespace

// The entry points: one clone per vector unit (ARMKIN_CLONES), with the algorithms inlined.

ARMKIN_CLONES const Eigen::VectorXd& inverse_dynamics(const Model& model, DynamicsData& data,
                                                      const Eigen::Ref<const Eigen::VectorXd>& q,
                                                      const Eigen::Ref<const Eigen::VectorXd>& qd,
                                                      const Eigen::Ref<const Eigen::VectorXd>& qdd) {
  constexpr const char* where = "inverse dynamics";
  check_data(model, data, where);
  check_vector(model, q, where, "q");
  check_vector(model, qd, where, "qd");
  check_vector(model, qdd, where, "qdd");
  place_bodies(model.dynamics_plan(), data, q);
  rnea<Terms::all>(model, data, qd, qdd, -data.gravity_root, true);
  return data.tau;
}

ARMKIN_CLONES const Eigen::VectorXd& gravity_torques(const Model& model, DynamicsData& data,
                                                     const Eigen::Ref<const Eigen::VectorXd>& q) {
  constexpr const char* where = "gravity torques";
  check_data(model, data, where);
  check_vector(model, q, where, "q");
  place_bodies(model.dynamics_plan(), data, q);
  rnea<Terms::gravity>(model, data, data.zeros, data.zeros, -data.gravity_root, true);
  return data.tau;
}

ARMKIN_CLONES const Eigen::VectorXd& coriolis_torques(const Model& model, DynamicsData& data,
                                                      const Eigen::Ref<const Eigen::VectorXd>& q,
                                                      const Eigen::Ref<const Eigen::VectorXd>& qd) {
  constexpr const char* where = "Coriolis torques";
  check_data(model, data, where);
  check_vector(model, q, where, "q");
  check_vector(model, qd, where, "qd");
  place_bodies(model.dynamics_plan(), data, q);
  rnea<Terms::bias>(model, data, qd, data.zeros, Vector3d::Zero(), false);
  return data.tau;
}

ARMKIN_CLONES const Eigen::MatrixXd& mass_matrix(const Model& model, DynamicsData& data,
                                                 const Eigen::Ref<const Eigen::VectorXd>& q) {
  constexpr const char* where = "mass matrix";
  check_data(model, data, where);
  check_vector(model, q, where, "q");
  place_bodies(model.dynamics_plan(), data, q);
  crba(model.dynamics_plan(), data);
  return data.M;
}

ARMKIN_CLONES const Eigen::VectorXd& forward_dynamics(const Model& model, DynamicsData& data,
                                                      const Eigen::Ref<const Eigen::VectorXd>& q,
                                                      const Eigen::Ref<const Eigen::VectorXd>& qd,
                                                      const Eigen::Ref<const Eigen::VectorXd>& tau) {
  constexpr const char* where = "forward dynamics";
  check_data(model, data, where);
  check_vector(model, q, where, "q");
  check_vector(model, qd, where, "qd");
  check_vector(model, tau, where, "tau");
  // Placements once, the bias C qd + g (and the tool wrench), the mass matrix, then Cholesky.
  place_bodies(model.dynamics_plan(), data, q);
  rnea<Terms::bias>(model, data, qd, data.zeros, -data.gravity_root, true);
  crba(model.dynamics_plan(), data);
  solve_cholesky(model, data, tau);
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
  place_in_root(plan, data);
  double energy = 0.0;
  for (size_t b = 0; b < plan.bodies.size(); ++b) {
    // m g . c_root = g . (m p + R h)
    const DynamicsData::CompositeState& c = data.composites[b];
    const Vector3d first_moment =
        plan.bodies[b].mass * c.p_root_body + c.R_root_body * plan.bodies[b].h;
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
