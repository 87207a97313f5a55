#pragma once
// Private to the URDF loader: urdfdom parsing with its console output captured, and the
// conversion of a parsed model to an armkin::UrdfTree.
#include <urdf_model/model.h>
#include <urdf_world/types.h>

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "armkin/io/urdf.hpp"

namespace armkin::detail {

/// Parses URDF text with urdfdom while capturing console_bridge's output (nothing is printed).
/// Throws Error naming `source` and quoting urdfdom's errors when it fails. Warnings are appended
/// to `warnings` when given.
urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& xml, const std::string& source,
                                         std::vector<std::string>* warnings);

/// The link tree of a parsed model, depth-first from its root.
UrdfTree make_urdf_tree(const urdf::ModelInterface& model, const std::string& source);

/// A urdfdom pose (m, quaternion) as an isometry.
Eigen::Isometry3d to_isometry(const urdf::Pose& pose);

/// The URDF name of a joint type ("revolute", "planar", ...).
std::string urdf_joint_type_name(int type);

}  // namespace armkin::detail
