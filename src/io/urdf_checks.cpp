#include "urdf_checks.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "armkin/error.hpp"
#include "armkin/message_text.hpp"

namespace armkin::detail {

namespace {

/// Line number (from 1) of byte `offset` of `text`.
size_t line_of(const std::string& text, size_t offset) {
  return 1 + static_cast<size_t>(
                 std::count(text.begin(), text.begin() + static_cast<long>(offset), '\n'));
}

/// Offset just past the first `end` at or after `from`, or npos.
size_t skip_past(const std::string& text, size_t from, const char* end) {
  const size_t at = text.find(end, from);
  return at == std::string::npos ? std::string::npos : at + std::strlen(end);
}

}  // namespace

void check_urdf_text(const std::string& xml, const std::string& source, size_t max_bytes) {
  if (xml.size() > max_bytes) {
    throw Error(fmt::format("{}: the URDF has {} bytes: at most {} are read (the size limit)",
                            source, xml.size(), max_bytes));
  }
  int depth = 0;
  size_t links = 0;
  size_t i = 0;
  while ((i = xml.find('<', i)) != std::string::npos) {
    if (xml.compare(i, 4, "<!--") == 0) {
      i = skip_past(xml, i + 4, "-->");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      i = skip_past(xml, i + 9, "]]>");
    } else if (xml.compare(i, 2, "<?") == 0) {
      i = skip_past(xml, i + 2, "?>");
    } else if (xml.compare(i, 2, "<!") == 0) {
      i = skip_past(xml, i + 2, ">");
    } else if (xml.compare(i, 2, "</") == 0) {
      depth = std::max(0, depth - 1);
      i = skip_past(xml, i + 2, ">");
    } else {
      // A start tag: find its end outside quoted attribute values; "/>" closes it at once.
      const size_t start = i;
      char quote = 0;
      size_t k = i + 1;
      for (; k < xml.size(); ++k) {
        const char c = xml[k];
        if (quote != 0) {
          if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
          quote = c;
        } else if (c == '>') {
          break;
        }
      }
      if (k >= xml.size()) break;  // cut short: urdfdom says so
      if (xml.compare(start, 5, "<link") == 0 &&
          (std::isspace(static_cast<unsigned char>(xml[start + 5])) != 0 || xml[start + 5] == '/' ||
           xml[start + 5] == '>') &&
          ++links > kUrdfMaxLinks) {
        throw Error(fmt::format(
            "{}:{}: the URDF has more than {} links (the link limit: urdfdom recurses once per "
            "link of a chain)",
            source, line_of(xml, start), kUrdfMaxLinks));
      }
      if (xml[k - 1] != '/' && ++depth > kUrdfMaxNesting) {
        throw Error(fmt::format(
            "{}:{}: XML elements nest more than {} deep (the nesting limit): expected a URDF, "
            "whose elements nest about 5 deep",
            source, line_of(xml, start), kUrdfMaxNesting));
      }
      i = k + 1;
    }
    if (i == std::string::npos) break;
  }
}

void check_urdf_tree(const urdf::ModelInterface& model, const std::string& source) {
  // The parent link of every link, from the joints; a second parent or a self-loop is an error.
  std::unordered_map<std::string, const urdf::Joint*> parent_joint;
  parent_joint.reserve(model.joints_.size());
  for (const auto& [name, joint] : model.joints_) {
    if (joint->parent_link_name == joint->child_link_name) {
      throw Error(
          fmt::format("{}: joint '{}' has link '{}' as both parent and child: expected "
                      "the joints to form a tree (no cycles)",
                      source, printable(name), printable(joint->child_link_name)));
    }
    const auto [it, inserted] = parent_joint.emplace(joint->child_link_name, joint.get());
    if (!inserted) {
      throw Error(fmt::format(
          "{}: link '{}' is the child of two joints, '{}' and '{}': expected the joints to form "
          "a tree (one parent per link, no cycles)",
          source, printable(joint->child_link_name), printable(it->second->name), printable(name)));
    }
  }
  // Every link reaches the root by walking up; the links a walk passes are decided once, so the
  // whole check is linear. A walk that meets itself has found a cycle.
  enum class State : char { unknown, on_walk, rooted };
  std::unordered_map<std::string_view, State> state;
  state.reserve(model.links_.size());
  for (const auto& [name, link] : model.links_) state.emplace(name, State::unknown);
  std::vector<std::string_view> walk;
  for (const auto& [name, link] : model.links_) {
    walk.clear();
    std::string_view current = name;
    for (;;) {
      auto it = state.find(current);
      if (it == state.end() || it->second == State::rooted) break;  // unknown names: urdfdom's
      if (it->second == State::on_walk) {
        const auto first = std::find(walk.begin(), walk.end(), current);
        std::vector<std::string> cycle;
        for (auto k = first; k != walk.end(); ++k) cycle.push_back(printable(*k));
        cycle.push_back(printable(current));
        std::reverse(cycle.begin(), cycle.end());
        throw Error(fmt::format(
            "{}: the joints form a cycle through the links {}: expected a tree below the root "
            "link",
            source, fmt::join(cycle, " -> ")));
      }
      it->second = State::on_walk;
      walk.push_back(current);
      const auto parent = parent_joint.find(std::string(current));
      if (parent == parent_joint.end()) break;  // a root
      current = parent->second->parent_link_name;
    }
    for (std::string_view link_name : walk) state[link_name] = State::rooted;
  }
}

}  // namespace armkin::detail
