// UrdfTree: link lookups, paths and the choice of a default chain. Pure C++, no urdfdom here.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <map>

#include "armkin/error.hpp"
#include "armkin/io/urdf.hpp"

namespace armkin {

namespace {

std::string joined(const std::vector<std::string>& names) {
  return fmt::format("{}", fmt::join(names, ", "));
}

/// The link names for a message: the first 20 and how many more.
std::vector<std::string> all_names(const UrdfTree& tree) {
  constexpr size_t kListed = 20;
  std::vector<std::string> names;
  for (size_t i = 0; i < tree.links.size() && i < kListed; ++i) names.push_back(tree.links[i].name);
  if (tree.links.size() > kListed)
    names.push_back(fmt::format("and {} more", tree.links.size() - kListed));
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
      const auto parent =
          tree.links[k].parent.empty() ? index.end() : index.find(tree.links[k].parent);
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
    parts.push_back(fmt::format("{} ({} moving joint{}, {} in all)", leaf.name, leaf.moving_depth,
                                leaf.moving_depth == 1 ? "" : "s", leaf.depth));
  }
  return joined(parts);
}

bool moving(const UrdfLink& link) {
  return !link.parent.empty() && link.joint_type != "fixed";
}

/// Whether `name` reads like a tool frame ("tool0", "tcp"), for breaking ties.
bool tool_like(std::string_view name) {
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return lower.find("tool") != std::string::npos || lower.find("tcp") != std::string::npos;
}

// The default tip below `base` (docs/models.md): follow the one longest chain of moving joints
// down from base; a tie between branches that are shorter than the chain so far is an end
// effector (gripper fingers), and the arm ends there; a tie between longer branches is a real
// tree (two arms) and an error listing the leaves by moving depth. From the arm's last link, the
// deepest link reached through fixed joints only is the tip. Linear in the links.
std::string default_tip(const UrdfTree& tree, const UrdfLink& base) {
  const size_t n = tree.links.size();
  std::vector<std::vector<size_t>> children(n);
  for (size_t i = 0; i < n; ++i) {
    if (const UrdfLink* parent =
            tree.links[i].parent.empty() ? nullptr : tree.find(tree.links[i].parent)) {
      children[static_cast<size_t>(parent - tree.links.data())].push_back(i);
    }
  }
  const auto base_index = static_cast<size_t>(&base - tree.links.data());
  // The subtree of base in depth-first preorder; heights (moving joints on the longest way down)
  // from the leaves up.
  std::vector<size_t> order{base_index};
  for (size_t k = 0; k < order.size(); ++k) {
    for (size_t c : children[order[k]]) order.push_back(c);
  }
  std::vector<int> height(n, 0);
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    for (size_t c : children[*it]) {
      height[*it] = std::max(height[*it], height[c] + (moving(tree.links[c]) ? 1 : 0));
    }
  }
  if (children[base_index].empty()) {
    throw Error(
        fmt::format("{}: no link below base link '{}': expected a base with a chain "
                    "below it",
                    tree.source, base.name));
  }
  size_t arm_end = base_index;
  int moving_so_far = 0;
  for (;;) {
    const int best = height[arm_end];
    if (best == 0) break;
    std::vector<size_t> tied;
    for (size_t c : children[arm_end]) {
      if (height[c] + (moving(tree.links[c]) ? 1 : 0) == best) tied.push_back(c);
    }
    if (tied.size() > 1) {
      if (best < moving_so_far) break;  // fingers of a gripper: the arm ends here
      std::vector<LeafCandidate> leaves;
      for (size_t i : order) {
        const UrdfLink& link = tree.links[i];
        if (link.leaf) {
          leaves.push_back(
              {link.name, link.depth - base.depth, link.moving_depth - base.moving_depth});
        }
      }
      std::stable_sort(leaves.begin(), leaves.end(), [](const auto& a, const auto& b) {
        return a.moving_depth > b.moving_depth;
      });
      constexpr size_t kListed = 12;
      const size_t unlisted = leaves.size() > kListed ? leaves.size() - kListed : 0;
      leaves.resize(leaves.size() - unlisted);
      throw Error(fmt::format(
          "{}: cannot choose a default tip below '{}': the tree branches at link '{}' into {} "
          "branches of {} moving joints each (several arms); choose a tip with --tip, one of "
          "the leaves, by moving joints: {}{}",
          tree.source, base.name, tree.links[arm_end].name, tied.size(), best, describe(leaves),
          unlisted > 0 ? fmt::format(" and {} more", unlisted) : std::string()));
    }
    arm_end = tied.front();
    moving_so_far += moving(tree.links[arm_end]) ? 1 : 0;
  }
  // The deepest links below the arm's end through fixed joints only.
  std::vector<size_t> deepest{arm_end};
  std::vector<size_t> fixed_below{arm_end};
  for (size_t k = 0; k < fixed_below.size(); ++k) {
    for (size_t c : children[fixed_below[k]]) {
      if (moving(tree.links[c])) continue;
      fixed_below.push_back(c);
      const int depth = tree.links[c].depth;
      if (depth > tree.links[deepest.front()].depth) deepest.clear();
      if (deepest.empty() || depth == tree.links[deepest.front()].depth) deepest.push_back(c);
    }
  }
  // Ties (UR's ee_link and tool0): a tool-like link or joint name first, then depth-first order.
  const auto tool = std::find_if(deepest.begin(), deepest.end(), [&](size_t i) {
    return tool_like(tree.links[i].name) || tool_like(tree.links[i].parent_joint);
  });
  const size_t tip =
      tool != deepest.end() ? *tool : *std::min_element(deepest.begin(), deepest.end());
  if (tip == base_index) {
    throw Error(
        fmt::format("{}: no link below base link '{}' moves or extends it: expected a base "
                    "with a chain below it",
                    tree.source, base.name));
  }
  return tree.links[tip].name;
}

}  // namespace

void UrdfTree::build_index() {
  index.clear();
  index.reserve(links.size());
  for (size_t i = 0; i < links.size(); ++i) index.emplace(links[i].name, i);
}

const UrdfLink* UrdfTree::find(std::string_view name) const {
  if (index.size() == links.size()) {
    const auto it = index.find(std::string(name));
    return it == index.end() ? nullptr : &links[it->second];
  }
  for (const auto& link : links) {  // links edited by hand since build_index()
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
