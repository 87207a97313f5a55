#pragma once
// The files of the viewer page, read once into memory when `armkin serve` starts. Only these
// files are ever served, by exact URL path, so no request can reach anything else on disk.
#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace armkin::cli {

/// One served file.
struct Asset {
  std::string content;
  std::string mime_type;  ///< e.g. "text/javascript; charset=utf-8"
};

/// Most bytes the asset folder may hold (a guard against pointing --assets at a large folder).
inline constexpr std::size_t kMaxAssetBytes = 32u * 1024u * 1024u;

/// The viewer's files by URL path ("/index.html", "/vendor/three/three.module.js").
class ViewerAssets {
 public:
  /// Reads every regular file under `dir` (symbolic links are skipped). Throws Error when `dir`
  /// holds no index.html or no vendor/three/three.module.js (three.js not installed), or more
  /// than kMaxAssetBytes.
  static ViewerAssets load(const std::filesystem::path& dir);

  /// The file at a URL path; "/" is "/index.html". Empty for anything not loaded.
  const Asset* find(std::string_view url_path) const;
  /// The folder the files came from.
  const std::filesystem::path& dir() const { return dir_; }
  /// Number of files loaded.
  std::size_t size() const { return files_.size(); }

 private:
  std::filesystem::path dir_;
  std::map<std::string, Asset, std::less<>> files_;
};

/// MIME type for a file name, by its extension; "application/octet-stream" when unknown.
std::string mime_type_for(std::string_view file_name);

/// The folders `armkin serve` looks in for its page, in order, when --assets is not given:
/// <folder of the executable>/viewer (the build tree) and <that folder>/../share/armkin/viewer
/// (an installed tree). `executable` is the running binary's path; empty gives no folder.
std::vector<std::filesystem::path> default_asset_dirs(const std::filesystem::path& executable);

/// The path of the running executable (/proc/self/exe); empty when it cannot be read.
std::filesystem::path executable_path();

}  // namespace armkin::cli
