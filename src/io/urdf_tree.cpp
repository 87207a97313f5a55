// UrdfTree: link lookups, paths and the choice of a default chain. Pure C++, no urdfdom here.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

#include "armkin/error.hpp"
#include "armkin/io/urdf.hpp"

namespace armkin {

namespace {

std::string joined(const std::vector<std::string>& names) {
  return fmt::format("{}", fmt::join(names, ", "));
}

std::vector<std::string> all_names(const UrdfTree& tree) {
  std::vector<std::string> names;
  for (const auto& link : tree.links) names.push_back(link.name);
  return names;
}

// True when `link` is `ancestor` or lies below it.
bool is_at_or_below(const UrdfTree& tree, const UrdfLink* link, std::string_view ancestor) {
  while (link != nullptr) {
    if (link->name == ancestor) return true;
    link = link->parent.empty() ? nullptr : tree.find(link->parent);
  }
  return false;
}

struct LeafCandidate {
  std::string name;
  int depth = 0;         // joints below base
  int moving_depth = 0;  // moving joints below base
};

std::string describe(const std::vector<LeafCandidate>& leaves) {
  std::vector<std::string> parts;
  for (const auto& leaf : leaves) {
    parts.push_back(fmt::format("{} ({} joint{}, {} moving)", leaf.name, leaf.depth,
                                leaf.depth == 1 ? "" : "s", leaf.moving_depth));
  }
  return joined(parts);
}

// The default tip below `base`: the deepest leaf whose path holds every moving joint below base.
std::string default_tip(const UrdfTree& tree, const UrdfLink& base) {
  std::vector<LeafCandidate> leaves;
  int moving_below = 0;
  for (const auto& link : tree.links) {
    if (link.name == base.name || !is_at_or_below(tree, &link, base.name)) continue;
    if (link.joint_type != "fixed") ++moving_below;
    if (link.leaf) {
      leaves.push_back({link.name, link.depth - base.depth, link.moving_depth - base.moving_depth});
    }
  }
  if (leaves.empty()) {
    throw Error(
        fmt::format("{}: no link below base link '{}': expected a base with a chain "
                    "below it",
                    tree.source, base.name));
  }
  std::stable_sort(leaves.begin(), leaves.end(), [](const auto& a, const auto& b) {
    return a.moving_depth != b.moving_depth ? a.moving_depth > b.moving_depth : a.depth > b.depth;
  });
  std::vector<LeafCandidate> complete;
  for (const auto& leaf : leaves) {
    if (leaf.moving_depth == moving_below) complete.push_back(leaf);
  }
  if (complete.empty()) {
    throw Error(fmt::format(
        "{}: cannot choose a default tip below '{}': the tree branches ({} moving joints on "
        "several branches); choose a tip, one of the leaves: {}",
        tree.source, base.name, moving_below, describe(leaves)));
  }
  // `complete` is sorted deepest first (equal moving depth), so the front is a deepest leaf.
  std::vector<LeafCandidate> tied;
  for (const auto& leaf : complete) {
    if (leaf.depth == complete.front().depth) tied.push_back(leaf);
  }
  if (tied.size() > 1) {
    throw Error(
        fmt::format("{}: cannot choose a default tip below '{}': {} leaves are equally "
                    "deep and carry every moving joint; choose a tip, one of: {}",
                    tree.source, base.name, tied.size(), describe(tied)));
  }
  return tied.front().name;
}

}  // namespace

const UrdfLink* UrdfTree::find(std::string_view name) const {
  for (const auto& link : links) {
    if (link.name == name) return &link;
  }
  return nullptr;
}

std::vector<std::string> UrdfTree::leaf_links(std::string_view below) const {
  const std::string_view top = below.empty() ? std::string_view(root_link) : below;
  if (find(top) == nullptr) {
    throw Error(fmt::format("{}: unknown link '{}': expected one of {}", source, top,
                            joined(all_names(*this))));
  }
  std::vector<std::string> leaves;
  for (const auto& link : links) {
    if (link.leaf && is_at_or_below(*this, &link, top)) leaves.push_back(link.name);
  }
  return leaves;
}

std::vector<std::string> UrdfTree::path(std::string_view base, std::string_view tip) const {
  const UrdfLink* base_link = find(base);
  if (base_link == nullptr) {
    throw Error(fmt::format("{}: unknown base link '{}': expected one of the {} links: {}", source,
                            base, links.size(), joined(all_names(*this))));
  }
  const UrdfLink* tip_link = find(tip);
  if (tip_link == nullptr) {
    throw Error(
        fmt::format("{}: unknown tip link '{}': expected a link below '{}', e.g. one of "
                    "the leaves: {}",
                    source, tip, base, joined(leaf_links(base))));
  }
  std::vector<std::string> reversed;
  for (const UrdfLink* link = tip_link; link != nullptr;
       link = link->parent.empty() ? nullptr : find(link->parent)) {
    reversed.push_back(link->name);
    if (link->name == base) return {reversed.rbegin(), reversed.rend()};
  }
  const std::vector<std::string> from_root(reversed.rbegin(), reversed.rend());
  throw Error(
      fmt::format("{}: tip link '{}' is not below base link '{}' (its path from the root "
                  "is {}); expected a link below '{}', e.g. one of the leaves: {}",
                  source, tip, base, fmt::join(from_root, " -> "), base, joined(leaf_links(base))));
}

ChainSelection UrdfTree::resolve(const ChainSelection& selection) const {
  ChainSelection out;
  out.base = selection.base.empty() ? root_link : selection.base;
  const UrdfLink* base = find(out.base);
  if (base == nullptr) {
    throw Error(fmt::format("{}: unknown base link '{}': expected one of the {} links: {}", source,
                            out.base, links.size(), joined(all_names(*this))));
  }
  out.tip = selection.tip.empty() ? default_tip(*this, *base) : selection.tip;
  if (out.tip == out.base) {
    throw Error(
        fmt::format("{}: tip link '{}' is the base link: expected a link below it, e.g. "
                    "one of the leaves: {}",
                    source, out.tip, joined(leaf_links(out.base))));
  }
  (void)path(out.base, out.tip);  // throws when the tip is unknown or not below the base
  return out;
}

}  // namespace armkin
