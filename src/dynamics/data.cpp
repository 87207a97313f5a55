#include "armkin/dynamics/data.hpp"

#include "../detail/dynamics_plan.hpp"

namespace armkin {

DynamicsData::DynamicsData(const Model& model) {
  const auto& plan = model.dynamics_plan();
  const auto dof = static_cast<Eigen::Index>(model.dof());
  const size_t n_bodies = plan.bodies.size();
  tau = Eigen::VectorXd::Zero(dof);
  M = Eigen::MatrixXd::Zero(dof, dof);
  L = M;
  qdd = tau;
  zeros = tau;
  BodyState body;
  body.R_parent_body.setIdentity();
  body.Rt_parent_body.setIdentity();
  for (auto* x : {&body.p_parent_body, &body.w, &body.v, &body.dw, &body.dv, &body.n, &body.f}) {
    x->setZero();
  }
  bodies.assign(n_bodies, body);
  CompositeState composite;
  composite.R_root_body.setIdentity();
  composite.Ic_rot.setZero();
  for (auto* x :
       {&composite.p_root_body, &composite.S_w_root, &composite.S_v_root, &composite.Ic_h}) {
    x->setZero();
  }
  composites.assign(n_bodies, composite);
  model_id = &plan;
}

}  // namespace armkin
