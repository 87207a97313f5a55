#pragma once
// What `armkin serve` knows of a URDF robot's looks: its <visual> elements and, for each mesh
// they name, the file found on disk and the one URL it is served at. Only those files are
// served, by exact URL, so no request can reach any other file.
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "armkin/io/urdf_visuals.hpp"
#include "armkin/model.hpp"

namespace armkin::cli {

/// The visuals of the served robot and the mesh files they name.
struct ViewerVisuals {
  std::vector<UrdfVisual> visuals;
  /// Per visual: the URL of its mesh ("/mesh/3/base.dae"), or "" (not a mesh, or not found).
  std::vector<std::string> urls;
  /// One sentence per mesh file that was not found or whose format the page cannot load.
  std::vector<std::string> warnings;
  /// The folders package:// names were looked up in, in order.
  std::vector<std::filesystem::path> package_dirs;

  /// The file served at `url_path`, or nullptr for any other path.
  const std::filesystem::path* find(std::string_view url_path) const;

  std::map<std::string, std::filesystem::path, std::less<>> files;  ///< URL path -> file
};

/// "stl", "dae" or "obj" for a mesh file name the page can load (any case), else "".
std::string mesh_format(std::string_view file_name);

/// The package search path: the `package_path` folders (--package-path), then those of
/// `ros_package_path` (the ROS_PACKAGE_PATH value, ':'-separated), then `<urdf dir>/meshes`.
std::vector<std::filesystem::path> mesh_search_path(const std::vector<std::string>& package_path,
                                                    std::string_view ros_package_path,
                                                    const std::filesystem::path& urdf_file);

/// The visuals of `model`, a chain of `urdf_file`, with their meshes looked up in `package_dirs`.
/// Throws Error when the file does not parse; a missing mesh is a warning, not an error.
ViewerVisuals load_viewer_visuals(const std::string& urdf_file, const Model& model,
                                  std::vector<std::filesystem::path> package_dirs);

}  // namespace armkin::cli
