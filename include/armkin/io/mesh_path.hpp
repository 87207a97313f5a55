#pragma once
// Where the mesh files a URDF names lie on disk: package://NAME/..., file://... and paths
// relative to the URDF, found through a search path of package folders (as ROS does).
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace armkin {

/// The file a URDF mesh filename names, or nullopt when none exists.
/// - `package://NAME/REST`: DIR/NAME/REST for the first DIR of `package_dirs` that holds it, or
///   DIR/REST when DIR itself is called NAME;
/// - `file:///ABSOLUTE` or `file://RELATIVE`: that path (relative to `urdf_dir`);
/// - anything else: a path, relative to `urdf_dir` unless absolute.
/// `tried`, when given, receives every path looked at (for a message when none exists).
std::optional<std::filesystem::path> resolve_mesh_path(
    std::string_view filename, const std::filesystem::path& urdf_dir,
    const std::vector<std::filesystem::path>& package_dirs,
    std::vector<std::string>* tried = nullptr);

/// The folders of a ROS_PACKAGE_PATH value (separated by ':'; empty entries dropped).
std::vector<std::filesystem::path> split_package_path(std::string_view value);

}  // namespace armkin
