#pragma once
// Speed limits of a model's joints from the URDF it was loaded from (<limit velocity>).
#include <Eigen/Core>
#include <string>

#include "armkin/model.hpp"

namespace armkin {

/// The <limit velocity> (rad/s or m/s) of each degree of freedom of `model`, matched by joint
/// name in the URDF text `xml` (`source_name` stands for it in messages); +inf where the joint
/// has none or 0 (urdfdom's reading of a missing value). Throws Error when the URDF does not
/// parse or lacks a joint of the model.
Eigen::VectorXd urdf_velocity_limits_string(const std::string& xml, const Model& model,
                                            const std::string& source_name = "<string>");
/// The same from a URDF file.
Eigen::VectorXd urdf_velocity_limits_file(const std::string& path, const Model& model);

}  // namespace armkin
