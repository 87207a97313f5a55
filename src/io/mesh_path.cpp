#include "armkin/io/mesh_path.hpp"

namespace armkin {

namespace fs = std::filesystem;

namespace {

std::optional<fs::path> first_file(const std::vector<fs::path>& candidates,
                                   std::vector<std::string>* tried) {
  for (const fs::path& candidate : candidates) {
    if (tried != nullptr) tried->push_back(candidate.string());
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec)) return candidate;
  }
  return std::nullopt;
}

}  // namespace

std::optional<fs::path> resolve_mesh_path(std::string_view filename, const fs::path& urdf_dir,
                                          const std::vector<fs::path>& package_dirs,
                                          std::vector<std::string>* tried) {
  constexpr std::string_view kPackage = "package://";
  constexpr std::string_view kFile = "file://";
  std::vector<fs::path> candidates;
  if (filename.substr(0, kPackage.size()) == kPackage) {
    const std::string_view rest = filename.substr(kPackage.size());
    const size_t slash = rest.find('/');
    const std::string package(rest.substr(0, slash));
    const fs::path inside(slash == std::string_view::npos ? std::string()
                                                          : std::string(rest.substr(slash + 1)));
    if (package.empty() || inside.empty()) return std::nullopt;
    for (const fs::path& dir : package_dirs) {
      if (dir.filename() == package) candidates.push_back(dir / inside);
      candidates.push_back(dir / package / inside);
    }
  } else {
    const fs::path path(std::string(
        filename.substr(0, kFile.size()) == kFile ? filename.substr(kFile.size()) : filename));
    if (path.empty()) return std::nullopt;
    candidates.push_back(path.is_absolute() ? path : urdf_dir / path);
  }
  return first_file(candidates, tried);
}

std::vector<fs::path> split_package_path(std::string_view value) {
  std::vector<fs::path> out;
  while (!value.empty()) {
    const size_t colon = value.find(':');
    const std::string_view entry = value.substr(0, colon);
    if (!entry.empty()) out.emplace_back(std::string(entry));
    if (colon == std::string_view::npos) break;
    value.remove_prefix(colon + 1);
  }
  return out;
}

}  // namespace armkin
