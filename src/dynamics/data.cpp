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
  for (auto* rotations : {&R_parent_body, &R_root_body, &Ic_rot}) {
    rotations->assign(n_bodies, Eigen::Matrix3d::Identity());
  }
  for (auto* vectors :
       {&p_parent_body, &w, &v, &dw, &dv, &n, &f, &Ic_h, &p_root_body, &S_w_root, &S_v_root}) {
    vectors->assign(n_bodies, Eigen::Vector3d::Zero());
  }
  Ic_mass.assign(n_bodies, 0.0);
  model_id = &plan;
}

}  // namespace armkin
