#pragma once
// URDF loading (parsed by urdfdom): one chain base -> tip of a URDF tree as a Model, and the
// tree itself for choosing that chain.
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "armkin/model.hpp"

namespace armkin {

/// Which chain of a URDF tree to load. An empty base means the root link; an empty tip means the
/// default tip (see docs/models.md): the end of the one longest chain of moving joints below
/// base, extended through fixed joints to its deepest link. When the tree has several arms of
/// equal length, loading throws an Error that lists the leaves by moving depth.
struct ChainSelection {
  std::string base;  ///< link name of the Model's root frame
  std::string tip;   ///< link name of the Model's last frame (Model::tool_frame())
};

/// One link of a URDF tree.
struct UrdfLink {
  std::string name;
  std::string parent;        ///< parent link; empty for the root
  std::string parent_joint;  ///< joint from the parent; empty for the root
  std::string joint_type;    ///< that joint's URDF type ("revolute", "fixed", "planar", ...)
  int depth = 0;             ///< joints between the root and this link
  int moving_depth = 0;      ///< non-fixed joints between the root and this link
  bool leaf = false;         ///< has no child link
};

/// The link tree of a URDF, depth-first from the root (children in urdfdom's order).
struct UrdfTree {
  std::string source;      ///< file path or source name, for messages
  std::string robot_name;  ///< the <robot name="...">
  std::string root_link;
  std::vector<UrdfLink> links;
  std::unordered_map<std::string, size_t> index;  ///< link name -> position in links

  /// Fills `index` from `links` (the loaders do; call it after editing links).
  void build_index();
  /// The link called `name`, or nullptr (a hash lookup while `index` matches `links`).
  const UrdfLink* find(std::string_view name) const;
  /// Names of the leaf links at or below `below` (the root when empty), depth-first. Throws
  /// Error when `below` is not a link.
  std::vector<std::string> leaf_links(std::string_view below = {}) const;
  /// Link names from `base` down to `tip`, both included. Throws Error naming the link when
  /// either is unknown or tip is not below base.
  std::vector<std::string> path(std::string_view base, std::string_view tip) const;
  /// The chain `selection` resolves to (defaults filled in). Throws Error as load_urdf_* does.
  ChainSelection resolve(const ChainSelection& selection) const;
};

/// Parses a URDF file and returns its link tree. Throws Error naming the path when the file
/// cannot be read, and naming the file and urdfdom's complaint when it does not parse.
UrdfTree inspect_urdf_file(const std::string& path);

/// Parses URDF text and returns its link tree; `source_name` stands for the file in messages.
UrdfTree inspect_urdf_string(const std::string& xml, const std::string& source_name = "<string>");

/// Names of the leaf links of a URDF file, depth-first: the candidate tips.
std::vector<std::string> urdf_leaf_links(const std::string& path);

/// Loads the chain base -> tip of a URDF file as a Model (root frame = base link, last frame =
/// tip link, fixed joints kept as frames, q in chain order, SI units). Supported joint types on
/// the chain: revolute, continuous, prismatic, fixed; floating or planar ones throw Error naming
/// the joint. A mimic joint follows its source when the source is on the chain; when it is not,
/// the mimic becomes an independent degree of freedom with its own limits and a note says so.
/// `notes`, when given, receives one sentence per such change and each urdfdom warning.
Model load_urdf_file(const std::string& path, const ChainSelection& chain = {},
                     std::vector<std::string>* notes = nullptr);

/// As load_urdf_file, from URDF text; `source_name` stands for the file in messages.
Model load_urdf_string(const std::string& xml, const ChainSelection& chain = {},
                       const std::string& source_name = "<string>",
                       std::vector<std::string>* notes = nullptr);

}  // namespace armkin
