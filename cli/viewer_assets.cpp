#include "viewer_assets.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <system_error>

#include "armkin/error.hpp"

namespace armkin::cli {

namespace fs = std::filesystem;

namespace {

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("serve: cannot read viewer file '{}'", path.string()));
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

}  // namespace

std::string mime_type_for(std::string_view file_name) {
  struct Type {
    std::string_view extension;
    std::string_view mime;
  };
  static constexpr Type types[] = {{".html", "text/html; charset=utf-8"},
                                   {".js", "text/javascript; charset=utf-8"},
                                   {".mjs", "text/javascript; charset=utf-8"},
                                   {".css", "text/css; charset=utf-8"},
                                   {".svg", "image/svg+xml"},
                                   {".png", "image/png"},
                                   {".json", "application/json"},
                                   {".txt", "text/plain; charset=utf-8"},
                                   {".ico", "image/x-icon"}};
  for (const Type& type : types) {
    if (file_name.size() >= type.extension.size() &&
        file_name.substr(file_name.size() - type.extension.size()) == type.extension) {
      return std::string(type.mime);
    }
  }
  return "application/octet-stream";
}

ViewerAssets ViewerAssets::load(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_regular_file(dir / "index.html", ec)) {
    throw Error(
        fmt::format("serve: no viewer page in '{}' (expected index.html there): build "
                    "it with `cmake --build` (it copies viewer/ next to the armkin "
                    "binary) or pass --assets DIR",
                    dir.string()));
  }
  if (!fs::is_regular_file(dir / "vendor" / "three" / "three.module.js", ec)) {
    throw Error(
        fmt::format("serve: the viewer page in '{}' lacks three.js "
                    "(vendor/three/three.module.js): run viewer/setup.sh (npm ci in "
                    "viewer/, see docs/viewer.md), then build again",
                    dir.string()));
  }
  ViewerAssets assets;
  assets.dir_ = dir;
  std::size_t total = 0;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::end(it);
       it.increment(ec)) {
    if (it->is_symlink(ec) || !it->is_regular_file(ec)) continue;
    const std::string relative = fs::relative(it->path(), dir, ec).generic_string();
    if (ec || relative.empty() || relative.front() == '.') continue;
    std::string content = read_file(it->path());
    total += content.size();
    if (total > kMaxAssetBytes) {
      throw Error(
          fmt::format("serve: the viewer folder '{}' holds more than {} MiB; expected "
                      "only the page and three.js",
                      dir.string(), kMaxAssetBytes >> 20));
    }
    assets.files_["/" + relative] = Asset{std::move(content), mime_type_for(relative)};
  }
  if (ec) {
    throw Error(
        fmt::format("serve: cannot list the viewer folder '{}': {}", dir.string(), ec.message()));
  }
  return assets;
}

const Asset* ViewerAssets::find(std::string_view url_path) const {
  if (url_path == "/") url_path = "/index.html";
  const auto it = files_.find(url_path);
  return it == files_.end() ? nullptr : &it->second;
}

std::vector<fs::path> default_asset_dirs(const fs::path& executable) {
  if (executable.empty()) return {};
  const fs::path bin = executable.parent_path();
  return {bin / "viewer", bin.parent_path() / "share" / "armkin" / "viewer"};
}

fs::path executable_path() {
  std::error_code ec;
  fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : self;
}

}  // namespace armkin::cli
