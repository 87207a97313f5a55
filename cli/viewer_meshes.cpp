#include "viewer_meshes.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>

#include "armkin/io/mesh_path.hpp"

namespace armkin::cli {

namespace fs = std::filesystem;

const fs::path* ViewerVisuals::find(std::string_view url_path) const {
  const auto it = files.find(url_path);
  return it == files.end() ? nullptr : &it->second;
}

std::string mesh_format(std::string_view file_name) {
  const size_t dot = file_name.rfind('.');
  if (dot == std::string_view::npos) return "";
  std::string extension(file_name.substr(dot + 1));
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension == "stl" || extension == "dae" || extension == "obj" ? extension : "";
}

std::vector<fs::path> mesh_search_path(const std::vector<std::string>& package_path,
                                       std::string_view ros_package_path,
                                       const fs::path& urdf_file) {
  std::vector<fs::path> dirs(package_path.begin(), package_path.end());
  for (fs::path& dir : split_package_path(ros_package_path)) dirs.push_back(std::move(dir));
  dirs.push_back(urdf_file.parent_path() / "meshes");
  return dirs;
}

namespace {

/// The last part of a path with every character other than letters, digits, '.', '_' and '-'
/// replaced by '_' (it only makes the URL readable: the URL is matched whole).
std::string url_name(const fs::path& file) {
  std::string name = file.filename().string();
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') c = '_';
  }
  return name.empty() ? std::string("mesh") : name;
}

}  // namespace

ViewerVisuals load_viewer_visuals(const std::string& urdf_file, const Model& model,
                                  std::vector<fs::path> package_dirs) {
  ViewerVisuals out;
  out.visuals = load_urdf_visuals_file(urdf_file, model);
  out.package_dirs = std::move(package_dirs);
  const fs::path urdf_dir = fs::path(urdf_file).parent_path();
  std::map<std::string, std::string> url_of_mesh;  // filename as written -> URL ("" not found)
  for (const UrdfVisual& visual : out.visuals) {
    if (visual.shape != VisualShape::mesh) {
      out.urls.emplace_back();
      continue;
    }
    const auto known = url_of_mesh.find(visual.mesh);
    if (known != url_of_mesh.end()) {
      out.urls.push_back(known->second);
      continue;
    }
    std::vector<std::string> tried;
    const auto path = resolve_mesh_path(visual.mesh, urdf_dir, out.package_dirs, &tried);
    std::string url;
    if (!path) {
      out.warnings.push_back(fmt::format(
          "mesh '{}' of link '{}' was not found (looked at {}); that link is drawn as the skeleton "
          "(--package-path DIR adds a package folder)",
          visual.mesh, visual.link,
          tried.empty() ? std::string("no path") : fmt::format("{}", fmt::join(tried, ", "))));
    } else if (mesh_format(path->string()).empty()) {
      out.warnings.push_back(fmt::format(
          "mesh '{}' of link '{}' is not STL, COLLADA (.dae) or OBJ, which the page loads; that "
          "link is drawn as the skeleton",
          visual.mesh, visual.link));
    } else {
      url = fmt::format("/mesh/{}/{}", out.files.size(), url_name(*path));
      out.files[url] = fs::absolute(*path);
    }
    url_of_mesh[visual.mesh] = url;
    out.urls.push_back(url);
  }
  return out;
}

}  // namespace armkin::cli
