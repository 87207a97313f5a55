// URDF <visual> elements -> armkin::UrdfVisual, on the frames of a loaded chain.
#include "armkin/io/urdf_visuals.hpp"

#include <fmt/format.h>

#include "text_file.hpp"
#include "urdf_parse.hpp"

namespace armkin {

std::string_view to_string(VisualShape shape) {
  switch (shape) {
    case VisualShape::box:
      return "box";
    case VisualShape::cylinder:
      return "cylinder";
    case VisualShape::sphere:
      return "sphere";
    case VisualShape::mesh:
      return "mesh";
  }
  return "box";
}

namespace {

/// The visual's geometry in `out`; false for a visual without geometry.
bool read_geometry(const urdf::Geometry& geometry, UrdfVisual& out) {
  switch (geometry.type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(geometry);
      out.shape = VisualShape::box;
      out.size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
      return true;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(geometry);
      out.shape = VisualShape::cylinder;
      out.size = Eigen::Vector3d(cylinder.radius, cylinder.radius, cylinder.length);
      return true;
    }
    case urdf::Geometry::SPHERE: {
      const auto& sphere = static_cast<const urdf::Sphere&>(geometry);
      out.shape = VisualShape::sphere;
      out.size = Eigen::Vector3d::Constant(sphere.radius);
      return true;
    }
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(geometry);
      out.shape = VisualShape::mesh;
      out.mesh = mesh.filename;
      out.mesh_scale = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
      return true;
    }
  }
  return false;
}

/// Appends the visuals of `link` (placed at T_frame_link on `frame`) and of the links below it
/// that hang from it by fixed joints and are not frames of the model themselves.
void collect(const urdf::Link& link, const std::string& frame,
             const Eigen::Isometry3d& T_frame_link, const Model& model,
             std::vector<UrdfVisual>& out) {
  for (const auto& visual : link.visual_array) {
    if (!visual || !visual->geometry) continue;
    UrdfVisual v;
    v.frame = frame;
    v.link = link.name;
    v.T_frame_visual = T_frame_link * detail::to_isometry(visual->origin);
    if (!read_geometry(*visual->geometry, v)) continue;
    if (visual->material) {
      v.material = visual->material->name;
      const urdf::Color& c = visual->material->color;
      if (visual->material->texture_filename.empty() || c.r != 0 || c.g != 0 || c.b != 0) {
        v.rgba = Eigen::Vector4d(c.r, c.g, c.b, c.a);
      }
    }
    out.push_back(std::move(v));
  }
  for (const auto& child : link.child_links) {
    if (!child || !child->parent_joint || model.find_frame(child->name)) continue;
    if (child->parent_joint->type != urdf::Joint::FIXED) continue;
    collect(
        *child, frame,
        T_frame_link * detail::to_isometry(child->parent_joint->parent_to_joint_origin_transform),
        model, out);
  }
}

}  // namespace

std::vector<UrdfVisual> load_urdf_visuals_string(const std::string& xml, const Model& model,
                                                 const std::string& source_name) {
  const auto urdf = detail::parse_urdf(xml, source_name, nullptr);
  std::vector<UrdfVisual> out;
  for (const Frame& frame : model.frames()) {
    const auto link = urdf->getLink(frame.name);
    if (link) collect(*link, frame.name, Eigen::Isometry3d::Identity(), model, out);
  }
  return out;
}

std::vector<UrdfVisual> load_urdf_visuals_file(const std::string& path, const Model& model) {
  return load_urdf_visuals_string(detail::read_text_file(path, "URDF file"), model, path);
}

}  // namespace armkin
