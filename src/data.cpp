#include "armkin/data.hpp"

namespace armkin {

Data::Data(const Model& model)
    : T_root_frame(model.frames().size(), Eigen::Isometry3d::Identity()),
      joint_values(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.joints().size()))),
      joint_sin(joint_values),
      joint_cos(joint_values) {}

}  // namespace armkin
