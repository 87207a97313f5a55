// UrdfTree: link lookups, paths and the choice of a default chain. Pure C++, no urdfdom here.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>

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

// For every link of the tree, whether it is `ancestor` or lies below it. Each link's walk up stops
// at the first link already decided, so the whole tree costs O(n log n), not O(n^2) per query.
std::vector<char> at_or_below(const UrdfTree& tree, std::string_view ancestor) {
  const size_t n = tree.links.size();
  std::map<std::string_view, size_t> index;
  for (size_t i = 0; i < n; ++i) index.emplace(tree.links[i].name, i);
  std::vector<signed char> state(n, -1);  // -1 unknown, 0 not below, 1 at or below
  std::vector<size_t> walk;
  for (size_t i = 0; i < n; ++i) {
    walk.clear();
    size_t k = i;
    signed char found = 0;
    while (walk.size() <= n) {  // a cycle (not a tree) ends the walk: not below
      if (state[k] >= 0) {
        found = state[k];
        break;
      }
      walk.push_back(k);
      if (tree.links[k].name == ancestor) {
        found = 1;
        break;
      }
      const auto parent = tree.links[k].parent.empty() ? index.end()
                                                       : index.find(tree.links[k].parent);
      if (parent == index.end()) break;
      k = parent->second;
    }
    for (size_t j : walk) state[j] = found;
  }
  return {state.begin(), state.end()};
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
  const std::vector<char> below = at_or_below(tree, base.name);
  for (size_t i = 0; i < tree.links.size(); ++i) {
    const UrdfLink& link = tree.links[i];
    if (link.name == base.name || !below[i]) continue;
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
  const std::vector<char> in_subtree = at_or_below(*this, top);
  for (size_t i = 0; i < links.size(); ++i) {
    if (links[i].leaf && in_subtree[i]) leaves.push_back(links[i].name);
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
