#pragma once
// The <visual> geometry of a URDF (boxes, cylinders, spheres, meshes), placed on the frames of a
// chain loaded by load_urdf_*: what the robot looks like, for drawing it.
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "armkin/model.hpp"

namespace armkin {

/// The shape of a URDF <visual>.
enum class VisualShape { box, cylinder, sphere, mesh };

/// "box", "cylinder", "sphere" or "mesh".
std::string_view to_string(VisualShape shape);

/// One <visual> of a URDF link, on the Model frame it moves with.
struct UrdfVisual {
  std::string
      frame;  ///< the Model frame: the link itself, or the chain link a fixed joint holds it to
  std::string link;  ///< the URDF link that declares it
  VisualShape shape = VisualShape::box;
  Eigen::Isometry3d T_frame_visual = Eigen::Isometry3d::Identity();  ///< m
  /// box: edge lengths x, y, z; cylinder: (radius, radius, length along z); sphere: (r, r, r); m.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  std::string mesh;                                      ///< mesh filename as written in the URDF
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();  ///< the mesh's scale per axis
  std::optional<Eigen::Vector4d> rgba;                   ///< material colour (r, g, b, a in 0..1)
  std::string material;                                  ///< material name; may be empty
};

/// The visuals of the links of `model` (a chain of the URDF text `xml`, as load_urdf_string
/// loaded it), and of the links hung from them by fixed joints only (flanges, hands not on the
/// chain), in link order. Links above the model's root and on other branches are left out.
/// Throws Error as load_urdf_string does when the text does not parse.
std::vector<UrdfVisual> load_urdf_visuals_string(const std::string& xml, const Model& model,
                                                 const std::string& source_name = "<string>");

/// As load_urdf_visuals_string, from a URDF file.
std::vector<UrdfVisual> load_urdf_visuals_file(const std::string& path, const Model& model);

}  // namespace armkin
