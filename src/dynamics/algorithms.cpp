// Recursive Newton-Euler (inverse dynamics), composite rigid body (mass matrix) and L D L^T
// forward dynamics, in body coordinates (Featherstone, "Rigid Body Dynamics Algorithms", 2008,
// ch. 5-6), with spatial vectors kept as angular and linear 3-vectors.
#include "armkin/dynamics/algorithms.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "../detail/dynamics_plan.hpp"
#include "../detail/sincos.hpp"
#include "../detail/vec3_lanes.hpp"
#include "armkin/error.hpp"
#include "armkin/kinematics.hpp"

namespace armkin {

namespace {

using detail::cross;
using detail::cross_z;
using detail::dot;
using detail::DynamicsBody;
using detail::DynamicsPlan;
using detail::load_mat3;
using detail::load_v;
using detail::mul;
using detail::store_mat3;
using detail::store_v;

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

/// The placement of every body in its parent for q, into data.bodies: R = R0 Rot_z(value) and
/// its transpose for a revolute joint (see DynamicsBody's *_lanes), R = R0 and p = p0 + value z0
/// for a prismatic one. The sines and cosines come 8 at a time from the kinematics' branch-free
/// sincos_batch (a block on the stack, zero-padded, filled in one loop: a separate padding loop
/// stalls its vector loads), not from libm's sin and cos.
template <class V3>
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
      DynamicsData::BodyState& st = data.bodies[first + i];
      // A prismatic joint turns by nothing (c = 1, s = 0) and shifts by its value along z.
      const double c = body.prismatic ? 1.0 : cos[i], s = body.prismatic ? 0.0 : sin[i];
      const double shift = body.prismatic ? values[i] : 0.0;
      const detail::Mat3<V3> R0 = detail::load_mat3<V3>(body.R0_lanes);
      const detail::Mat3<V3> P = detail::load_mat3<V3>(body.rows_cos);
      const detail::Mat3<V3> Q = detail::load_mat3<V3>(body.rows_sin);
      const detail::Mat3<V3> Z = detail::load_mat3<V3>(body.rows_fixed);
      store_mat3<V3>(st.R_parent_body.data(),
                     {R0.c0 * c + R0.c1 * s, R0.c1 * c - R0.c0 * s, R0.c2});
      store_mat3<V3>(
          st.Rt_parent_body.data(),
          {P.c0 * c + Q.c0 * s + Z.c0, P.c1 * c + Q.c1 * s + Z.c1, P.c2 * c + Q.c2 * s + Z.c2});
      store_v(st.p_parent_body.data(), load_v<V3>(body.p0_lanes) + R0.c2 * shift);
    }
  }
}

/// What recursive Newton-Euler computes: everything, the bias C qd + g (qdd = 0) or gravity
/// alone (qd = qdd = 0: no velocities, so no velocity products).
enum class Terms { all, bias, gravity };

/// Recursive Newton-Euler into data.tau (placements already in data); `qd` is unused for
/// Terms::gravity, `qdd` unless Terms::all. The root moves with acceleration a_root (minus
/// gravity, or zero). Body axes have z along the joint, so the joint's motion is a component.
template <class V3, Terms kTerms>
[[gnu::always_inline]] inline void rnea(const Model& model, DynamicsData& data,
                                        const Eigen::Ref<const Eigen::VectorXd>& qd,
                                        const Eigen::Ref<const Eigen::VectorXd>& qdd,
                                        const Vector3d& a_root, bool wrench) {
  constexpr bool kVelocity = kTerms != Terms::gravity;
  const DynamicsPlan& plan = model.dynamics_plan();
  const size_t n_bodies = plan.bodies.size();
  DynamicsData::BodyState* states = data.bodies.data();
  const V3 zero = {0.0, 0.0, 0.0, 0.0};
  const V3 dv_root = {a_root.x(), a_root.y(), a_root.z(), 0.0};
  const V3 e_z = {0.0, 0.0, 1.0, 0.0};
  // Forward: velocities, accelerations and the force each body needs (Newton-Euler).
  for (size_t b = 0; b < n_bodies; ++b) {
    const DynamicsBody& body = plan.bodies[b];
    DynamicsData::BodyState& st = states[b];
    const double rate = kVelocity ? body.gain * qd[body.q_index] : 0.0;
    const double accel = kTerms == Terms::all ? body.gain * qdd[body.q_index] : 0.0;
    const detail::Mat3<V3> Rt = load_mat3<V3>(st.Rt_parent_body.data());
    V3 w = zero, v = zero, dw = zero, dv;
    if (body.parent < 0) {  // the root: still, accelerating by a_root
      dv = mul(Rt, dv_root);
    } else {
      const DynamicsData::BodyState& parent = states[body.parent];
      const V3 p = load_v<V3>(st.p_parent_body.data());
      const V3 dwp = load_v<V3>(parent.dw.data());
      if constexpr (kVelocity) {
        const V3 wp = load_v<V3>(parent.w.data());
        w = mul(Rt, wp);
        v = mul(Rt, load_v<V3>(parent.v.data()) + cross(wp, p));
      }
      dw = mul(Rt, dwp);
      dv = mul(Rt, load_v<V3>(parent.dv.data()) + cross(dwp, p));
    }
    if (body.prismatic) {
      if constexpr (kVelocity) {
        v += e_z * rate;
        dv += cross_z(w, rate);
      }
      dv += e_z * accel;
    } else {
      if constexpr (kVelocity) {
        w += e_z * rate;
        dw += cross_z(w, rate);
        dv += cross_z(v, rate);
      }
      dw += e_z * accel;
    }
    // The force I a + v x* (I v), with the momentum I v = (I w + h x v, m v - h x w).
    const detail::Mat3<V3> I = load_mat3<V3>(body.I_lanes);
    const V3 h = load_v<V3>(body.h_lanes);
    const double m = body.mass;
    if constexpr (kVelocity) {
      const V3 hv = mul(I, w) + cross(h, v);
      const V3 lv = v * m - cross(h, w);
      store_v(st.n.data(), mul(I, dw) + cross(h, dv) + cross(w, hv) + cross(v, lv));
      store_v(st.f.data(), dv * m - cross(h, dw) + cross(w, lv));
      store_v(st.w.data(), w);
      store_v(st.v.data(), v);
    } else {
      store_v(st.n.data(), mul(I, dw) + cross(h, dv));
      store_v(st.f.data(), dv * m - cross(h, dw));
    }
    store_v(st.dw.data(), dw);
    store_v(st.dv.data(), dv);
  }
  const int tool_body = plan.frame_body[static_cast<size_t>(model.tool_frame())];
  if (wrench && tool_body >= 0 && !data.wrench_tool_root.isZero(0.0)) {
    // The body's rotation in the root frame, then the wrench in body axes about its origin.
    const auto tb = static_cast<size_t>(tool_body);
    Matrix3d R_root_body = Matrix3d::Identity();
    for (int b = tool_body; b >= 0; b = plan.bodies[static_cast<size_t>(b)].parent) {
      R_root_body = states[b].R_parent_body.topRows<3>() * R_root_body;
    }
    const Vector3d t = plan.T_body_frame[static_cast<size_t>(model.tool_frame())].translation();
    const Vector3d F = R_root_body.transpose() * data.wrench_tool_root.head<3>();
    const Vector3d N = R_root_body.transpose() * data.wrench_tool_root.tail<3>() + t.cross(F);
    states[tb].f.head<3>() -= F;
    states[tb].n.head<3>() -= N;
  }
  // Backward: joint forces (the z components), each body's force passed on to its parent.
  data.tau.setZero();
  double* tau = data.tau.data();
  for (size_t b = n_bodies; b-- > 0;) {
    const DynamicsBody& body = plan.bodies[b];
    const DynamicsData::BodyState& st = states[b];
    const V3 f = load_v<V3>(st.f.data()), n = load_v<V3>(st.n.data());
    tau[body.q_index] += body.gain * (body.prismatic ? f[2] : n[2]);
    if (body.parent < 0) continue;
    DynamicsData::BodyState& parent = states[body.parent];
    const detail::Mat3<V3> R = load_mat3<V3>(st.R_parent_body.data());
    const V3 Rf = mul(R, f);
    store_v(parent.f.data(), load_v<V3>(parent.f.data()) + Rf);
    store_v(parent.n.data(), load_v<V3>(parent.n.data()) + mul(R, n) +
                                 cross(load_v<V3>(st.p_parent_body.data()), Rf));
  }
}

/// Body b's pose in the root frame into data.composites (its parent's there already).
template <class V3>
[[gnu::always_inline]] inline void place_in_root(const DynamicsPlan& plan, DynamicsData& data,
                                                 size_t b) {
  const DynamicsData::BodyState& st = data.bodies[b];
  DynamicsData::CompositeState& c = data.composites[b];
  const int parent = plan.bodies[b].parent;
  if (parent < 0) {
    c.R_root_body = st.R_parent_body;
    c.p_root_body = st.p_parent_body;
  } else {
    const DynamicsData::CompositeState& cp = data.composites[static_cast<size_t>(parent)];
    const detail::Mat3<V3> R_root_parent = load_mat3<V3>(cp.R_root_body.data());
    const detail::Mat3<V3> R = load_mat3<V3>(st.R_parent_body.data());
    store_mat3<V3>(c.R_root_body.data(),
                   {mul(R_root_parent, R.c0), mul(R_root_parent, R.c1), mul(R_root_parent, R.c2)});
    store_v(c.p_root_body.data(), load_v<V3>(cp.p_root_body.data()) +
                                      mul(R_root_parent, load_v<V3>(st.p_parent_body.data())));
  }
}

/// Composite rigid body algorithm into data.M (placements already in data), in root axes about
/// the root origin: each body's inertia and joint motion are moved there once, the composites are
/// then plain sums, and each entry M_ji = S_j . (Ic_i S_i) is a 6-term dot product (no force
/// carried up the chain body by body).
template <class V3>
[[gnu::always_inline]] inline void crba(const DynamicsPlan& plan, DynamicsData& data) {
  const size_t n_bodies = plan.bodies.size();
  const V3 zero = {0.0, 0.0, 0.0, 0.0};
  // Root to tip: the pose in the root, the joint motion S (z of the body in root axes), the body's
  // inertia about the root origin. Rotated: R I R^T = sum_k lambda_k (R u_k) (R u_k)^T, from its
  // eigen decomposition. Shifting an inertia (m, h, I) by p: h' = h + m p and I' = I - ([h][p] +
  // [p][h] + m [p][p]); as [a][b] = b a^T - (a . b) 1, the bracket is p g^T + g p^T - 2 (p . g) 1,
  // g = h + m p / 2.
  for (size_t b = 0; b < n_bodies; ++b) {
    const DynamicsBody& body = plan.bodies[b];
    place_in_root<V3>(plan, data, b);
    DynamicsData::CompositeState& c = data.composites[b];
    const detail::Mat3<V3> R = load_mat3<V3>(c.R_root_body.data());
    const V3 p = load_v<V3>(c.p_root_body.data());
    const V3 axis = R.c2;
    store_v(c.S_w_root.data(), body.prismatic ? zero : axis);
    store_v(c.S_v_root.data(), body.prismatic ? axis : cross(p, axis));
    const double m = body.mass;
    const V3 h = mul(R, load_v<V3>(body.h_lanes));  // about the body origin, root axes
    const V3 g = h + p * (0.5 * m);
    const detail::Mat3<V3> U = load_mat3<V3>(body.U_lanes);
    const V3 u0 = mul(R, U.c0), u1 = mul(R, U.c1), u2 = mul(R, U.c2);
    const V3 l0 = u0 * body.lambda[0], l1 = u1 * body.lambda[1], l2 = u2 * body.lambda[2];
    const double twice_pg = 2.0 * dot(p, g);
    const V3 diag = {twice_pg, twice_pg, twice_pg, 0.0};
    const V3 e0 = {1.0, 0.0, 0.0, 0.0}, e1 = {0.0, 1.0, 0.0, 0.0}, e2 = {0.0, 0.0, 1.0, 0.0};
    store_mat3<V3>(c.Ic_rot.data(),
                   {l0 * u0[0] + l1 * u1[0] + l2 * u2[0] - p * g[0] - g * p[0] + diag * e0,
                    l0 * u0[1] + l1 * u1[1] + l2 * u2[1] - p * g[1] - g * p[1] + diag * e1,
                    l0 * u0[2] + l1 * u1[2] + l2 * u2[2] - p * g[2] - g * p[2] + diag * e2});
    store_v(c.Ic_h.data(), h + p * m);
    c.Ic_mass = m;
  }
  // Tip to root: composite inertias, all about the same point in the same axes.
  for (size_t b = n_bodies; b-- > 0;) {
    const int parent = plan.bodies[b].parent;
    if (parent < 0) continue;
    DynamicsData::CompositeState& cp = data.composites[static_cast<size_t>(parent)];
    const DynamicsData::CompositeState& c = data.composites[b];
    const detail::Mat3<V3> I = load_mat3<V3>(c.Ic_rot.data()), Ip = load_mat3<V3>(cp.Ic_rot.data());
    store_mat3<V3>(cp.Ic_rot.data(), {Ip.c0 + I.c0, Ip.c1 + I.c1, Ip.c2 + I.c2});
    store_v(cp.Ic_h.data(), load_v<V3>(cp.Ic_h.data()) + load_v<V3>(c.Ic_h.data()));
    cp.Ic_mass += c.Ic_mass;
  }
  data.M.setZero();
  for (size_t i = 0; i < n_bodies; ++i) {
    const DynamicsBody& body = plan.bodies[i];
    const DynamicsData::CompositeState& c = data.composites[i];
    const V3 sw = load_v<V3>(c.S_w_root.data()), sv = load_v<V3>(c.S_v_root.data());
    const V3 h = load_v<V3>(c.Ic_h.data());
    // F = Ic S (n = I w + h x v, f = m v - h x w): the force that accelerates the composite body
    // by the joint's unit motion; its share along joint j's motion is S_j . F.
    const V3 n = mul(load_mat3<V3>(c.Ic_rot.data()), sw) + cross(h, sv);
    const V3 f = sv * c.Ic_mass - cross(h, sw);
    const int qi = body.q_index;
    data.M(qi, qi) += body.gain * body.gain * dot(sw, n) + body.gain * body.gain * dot(sv, f);
    for (int j = body.parent; j >= 0; j = plan.bodies[static_cast<size_t>(j)].parent) {
      const auto jb = static_cast<size_t>(j);
      const DynamicsBody& other = plan.bodies[jb];
      const DynamicsData::CompositeState& cj = data.composites[jb];
      const V3 share = load_v<V3>(cj.S_w_root.data()) * n + load_v<V3>(cj.S_v_root.data()) * f;
      const double value = body.gain * other.gain * (share[0] + share[1] + share[2]);
      data.M(qi, other.q_index) += value;
      data.M(other.q_index, qi) += value;
    }
  }
}

/// Solves M qdd = tau - data.tau (the bias) into data.qdd by the factors M = L D L^T of data.M
/// (L unit lower triangular, D on its diagonal, in data.L; its strict upper triangle scratch):
/// no square roots on the chain of dependent steps, as a Cholesky factor L L^T would put there.
[[gnu::always_inline]] inline void solve_ldlt(const Model& model, DynamicsData& data,
                                              const Eigen::Ref<const Eigen::VectorXd>& tau) {
  const Eigen::Index n = model.dof();
  const double* M = data.M.data();
  double* L = data.L.data();  // column-major, n x n: L[i + n k] = L(i, k)
  double* x = data.qdd.data();
  const double scale = data.M.diagonal().cwiseAbs().maxCoeff();
  for (Eigen::Index j = 0; j < n; ++j) {
    // a_k = L(j, k) D_k for k < j, kept in column j above the diagonal.
    for (Eigen::Index k = 0; k < j; ++k) L[k + n * j] = L[j + n * k] * L[k + n * k];
    double d = M[j + n * j];
    for (Eigen::Index k = 0; k < j; ++k) d -= L[j + n * k] * L[k + n * j];
    if (!(d > 1e-14 * scale)) {
      throw Error(fmt::format(
          "forward dynamics of model '{}': the mass matrix is not positive definite at joint "
          "'{}' (does it move no mass? give its links <inertial>)",
          model.name(), model.dof_names()[static_cast<size_t>(j)]));
    }
    L[j + n * j] = d;
    const double inv = 1.0 / d;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double e = M[i + n * j];
      for (Eigen::Index k = 0; k < j; ++k) e -= L[i + n * k] * L[k + n * j];
      L[i + n * j] = e * inv;
    }
  }
  const double* bias = data.tau.data();
  for (Eigen::Index i = 0; i < n; ++i) {  // L y = tau - bias
    double e = tau[i] - bias[i];
    for (Eigen::Index k = 0; k < i; ++k) e -= L[i + n * k] * x[k];
    x[i] = e;
  }
  for (Eigen::Index i = 0; i < n; ++i) x[i] /= L[i + n * i];  // D z = y
  for (Eigen::Index i = n; i-- > 0;) {                        // L^T qdd = z
    double e = x[i];
    for (Eigen::Index k = i + 1; k < n; ++k) e -= L[k + n * i] * x[k];
    x[i] = e;
  }
}

// The entry points run their algorithms on 4-lane vectors in an x86-64-v3 (AVX2, FMA) function
// when the processor has it, else on pairs of 2-lane vectors (SSE2, NEON: 4-lane vectors wider
// than the registers would live on the stack), the algorithms inlined into each.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(ARMKIN_NO_CLONES)
#define ARMKIN_DYNAMICS_AVX2 1
template <class F>
[[gnu::target("arch=x86-64-v3")]] [[gnu::noinline]] decltype(auto) run_avx2(F& f) {
  return f.template operator()<detail::Lane4>();
}
#endif

/// f.operator()<V>(), V the vector type for this processor (see above).
template <class F>
[[gnu::always_inline]] inline decltype(auto) run(F&& f) {
#if ARMKIN_DYNAMICS_AVX2
  static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  if (avx2) return run_avx2(f);
#endif
  return f.template operator()<detail::Pair>();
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
  return run([&]<class V>() __attribute__((always_inline))->const Eigen::VectorXd& {
    place_bodies<V>(model.dynamics_plan(), data, q);
    rnea<V, Terms::all>(model, data, qd, qdd, -data.gravity_root, true);
    return data.tau;
  });
}

const Eigen::VectorXd& gravity_torques(const Model& model, DynamicsData& data,
                                       const Eigen::Ref<const Eigen::VectorXd>& q) {
  constexpr const char* where = "gravity torques";
  check_data(model, data, where);
  check_vector(model, q, where, "q");
  return run([&]<class V>() __attribute__((always_inline))->const Eigen::VectorXd& {
    place_bodies<V>(model.dynamics_plan(), data, q);
    rnea<V, Terms::gravity>(model, data, data.zeros, data.zeros, -data.gravity_root, true);
    return data.tau;
  });
}

const Eigen::VectorXd& coriolis_torques(const Model& model, DynamicsData& data,
                                        const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& qd) {
  constexpr const char* where = "Coriolis torques";
  check_data(model, data, where);
  check_vector(model, q, where, "q");
  check_vector(model, qd, where, "qd");
  return run([&]<class V>() __attribute__((always_inline))->const Eigen::VectorXd& {
    place_bodies<V>(model.dynamics_plan(), data, q);
    rnea<V, Terms::bias>(model, data, qd, data.zeros, Vector3d::Zero(), false);
    return data.tau;
  });
}

const Eigen::MatrixXd& mass_matrix(const Model& model, DynamicsData& data,
                                   const Eigen::Ref<const Eigen::VectorXd>& q) {
  constexpr const char* where = "mass matrix";
  check_data(model, data, where);
  check_vector(model, q, where, "q");
  return run([&]<class V>() __attribute__((always_inline))->const Eigen::MatrixXd& {
    place_bodies<V>(model.dynamics_plan(), data, q);
    crba<V>(model.dynamics_plan(), data);
    return data.M;
  });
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
  // Placements once, the bias C qd + g (and the tool wrench), the mass matrix, then L D L^T.
  return run([&]<class V>() __attribute__((always_inline))->const Eigen::VectorXd& {
    place_bodies<V>(model.dynamics_plan(), data, q);
    rnea<V, Terms::bias>(model, data, qd, data.zeros, -data.gravity_root, true);
    crba<V>(model.dynamics_plan(), data);
    solve_ldlt(model, data, tau);
    return data.qdd;
  });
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
  place_bodies<detail::Pair>(plan, data, q);  // not a hot path: the portable vectors
  double energy = 0.0;
  for (size_t b = 0; b < plan.bodies.size(); ++b) {
    place_in_root<detail::Pair>(plan, data, b);
    // m g . c_root = g . (m p + R h)
    const DynamicsData::CompositeState& c = data.composites[b];
    const Vector3d first_moment = plan.bodies[b].mass * c.p_root_body.head<3>() +
                                  c.R_root_body.topRows<3>() * plan.bodies[b].h;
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
