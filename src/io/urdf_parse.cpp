#include "urdf_parse.hpp"

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <mutex>
#include <string_view>

#include "armkin/error.hpp"
#include "urdf_checks.hpp"

namespace armkin::detail {

namespace {

// Collects console_bridge messages instead of printing them.
class CapturingHandler final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*file*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      errors.push_back(text);
    } else if (level == console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      warnings.push_back(text);
    }
  }
  std::vector<std::string> errors;
  std::vector<std::string> warnings;
};

// console_bridge has one global output handler: swap it under a lock.
std::mutex& console_mutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return T;
}

std::string urdf_joint_type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

namespace {

/// Throws Error unless `xml` looks like an XML document: after an optional UTF-8 byte-order mark
/// and white space, a '<' (urdfdom's own message for anything else is "Error document empty.").
void check_looks_like_xml(const std::string& xml, const std::string& source) {
  std::string_view text(xml);
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  const size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) {
    throw Error(fmt::format("{}: not a URDF: expected an XML document (<robot name=...>), got {}",
                            source, text.empty() ? "an empty file" : "only white space"));
  }
  if (text[first] == '<') return;
  std::string start(text.substr(first, 24));
  if (const size_t eol = start.find_first_of("\r\n"); eol != std::string::npos) start.resize(eol);
  for (char& c : start) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  }
  throw Error(
      fmt::format("{}: not a URDF: expected an XML document starting with '<' "
                  "(<robot name=...>), got text starting with '{}'",
                  source, start));
}

/// The warnings once each, in first-seen order (urdfdom gives some twice for one cause, e.g. an
/// undefined material: once for the link's visual, once for its list of visuals).
std::vector<std::string> once_each(const std::vector<std::string>& warnings) {
  std::vector<std::string> texts;
  for (const std::string& text : warnings) {
    if (std::find(texts.begin(), texts.end(), text) == texts.end()) texts.push_back(text);
  }
  return texts;
}

}  // namespace

urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& xml, const std::string& source,
                                         std::vector<std::string>* warnings) {
  check_looks_like_xml(xml, source);
  check_urdf_text(xml, source);  // before TinyXML, which recurses once per nesting level
  CapturingHandler capture;
  urdf::ModelInterfaceSharedPtr model;
  std::string exception_text;
  {
    const std::lock_guard<std::mutex> lock(console_mutex());
    console_bridge::useOutputHandler(&capture);
    try {
      model = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      exception_text = e.what();
      model.reset();
    }
    console_bridge::restorePreviousOutputHandler();
  }
  if (!exception_text.empty()) capture.errors.push_back(exception_text);
  if (!model || !model->getRoot()) {
    const std::string why = capture.errors.empty()
                                ? std::string("it gave no reason")
                                : fmt::format("{}", fmt::join(capture.errors, "; "));
    throw Error(fmt::format("{}: not a valid URDF, urdfdom says: {}", source, why));
  }
  check_urdf_tree(*model, source);
  if (warnings != nullptr) {
    for (const auto& text : once_each(capture.warnings)) warnings->push_back("urdfdom: " + text);
  }
  return model;
}

UrdfTree make_urdf_tree(const urdf::ModelInterface& model, const std::string& source) {
  UrdfTree tree;
  tree.source = source;
  tree.robot_name = model.getName();
  tree.root_link = model.getRoot()->name;
  struct Pending {
    urdf::LinkConstSharedPtr link;
    int depth;
    int moving_depth;
  };
  std::vector<Pending> stack{{model.getRoot(), 0, 0}};
  while (!stack.empty()) {
    const Pending item = stack.back();
    stack.pop_back();
    UrdfLink link;
    link.name = item.link->name;
    link.depth = item.depth;
    link.moving_depth = item.moving_depth;
    link.leaf = item.link->child_links.empty();
    if (const auto& joint = item.link->parent_joint) {
      link.parent = joint->parent_link_name;
      link.parent_joint = joint->name;
      link.joint_type = urdf_joint_type_name(joint->type);
    }
    tree.links.push_back(link);
    // Push children in reverse so that the first child is visited first.
    const auto& children = item.link->child_links;
    for (auto it = children.rbegin(); it != children.rend(); ++it) {
      const bool moving = (*it)->parent_joint && (*it)->parent_joint->type != urdf::Joint::FIXED;
      stack.push_back({*it, item.depth + 1, item.moving_depth + (moving ? 1 : 0)});
    }
  }
  tree.build_index();
  return tree;
}

}  // namespace armkin::detail
