// URDF chain -> Model: joints of the path base -> tip, their origins, axes, limits and mimics.
#include "armkin/io/urdf.hpp"

#include <fmt/format.h>

#include <set>

#include "armkin/error.hpp"
#include "text_file.hpp"
#include "urdf_parse.hpp"

namespace armkin {

namespace {

JointType to_joint_type(const urdf::Joint& joint, const std::string& source,
                        const ChainSelection& chain) {
  switch (joint.type) {
    case urdf::Joint::REVOLUTE:
      return JointType::revolute;
    case urdf::Joint::CONTINUOUS:
      return JointType::continuous;
    case urdf::Joint::PRISMATIC:
      return JointType::prismatic;
    case urdf::Joint::FIXED:
      return JointType::fixed;
    default:
      break;
  }
  throw Error(fmt::format(
      "{}: joint '{}' on the chain {} -> {} is {}: expected revolute, "
      "continuous, prismatic or fixed joints (choose a chain without it)",
      source, joint.name, chain.base, chain.tip, detail::urdf_joint_type_name(joint.type)));
}

// Runs a ModelBuilder step, prefixing its Error with the source.
template <typename Step>
void with_source(const std::string& source, Step&& step) {
  try {
    step();
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", source, e.what()));
  }
}

// Makes the mimic joints of the chain follow their source. A source off the chain is followed
// through its own mimic (if any) to a joint on the chain; when there is none, the follower stays
// an independent degree of freedom and a note says so.
void apply_mimics(const urdf::ModelInterface& urdf,
                  const std::vector<urdf::JointConstSharedPtr>& path, const std::string& source,
                  ModelBuilder& builder, std::vector<std::string>* notes) {
  std::set<std::string> on_chain;
  for (const auto& joint : path) on_chain.insert(joint->name);
  for (const auto& joint : path) {
    if (!joint->mimic || joint->type == urdf::Joint::FIXED) continue;
    std::string current = joint->mimic->joint_name;
    double multiplier = joint->mimic->multiplier;
    double offset = joint->mimic->offset;
    for (size_t steps = 0;; ++steps) {
      const auto source_joint = urdf.getJoint(current);
      if (!source_joint) {
        throw Error(fmt::format("{}: joint '{}' mimics '{}', which the URDF does not define",
                                source, joint->name, current));
      }
      if (on_chain.count(current) != 0) {
        with_source(source, [&] { builder.set_mimic(joint->name, current, multiplier, offset); });
        break;
      }
      if (steps > urdf.joints_.size()) {
        throw Error(
            fmt::format("{}: the mimic joints from '{}' form a cycle", source, joint->name));
      }
      if (!source_joint->mimic) {
        if (notes != nullptr) {
          notes->push_back(fmt::format(
              "joint '{}' mimics '{}', which is not on the chain: it is an independent degree "
              "of freedom of this model",
              joint->name, joint->mimic->joint_name));
        }
        break;
      }
      // q_current = m q_next + o, so q_joint = (multiplier m) q_next + (offset + multiplier o).
      offset += multiplier * source_joint->mimic->offset;
      multiplier *= source_joint->mimic->multiplier;
      current = source_joint->mimic->joint_name;
    }
  }
}

Inertia to_inertia(const urdf::Inertial& inertial) {
  Eigen::Matrix3d I;
  I << inertial.ixx, inertial.ixy, inertial.ixz, inertial.ixy, inertial.iyy, inertial.iyz,
      inertial.ixz, inertial.iyz, inertial.izz;
  return Inertia::from_principal_frame(inertial.mass, detail::to_isometry(inertial.origin), I);
}

// Gives every link of the chain its <inertial>, plus those of the links fixed to it off the chain
// (a gripper behind the tip), found through fixed joints only and expressed in the chain link's
// frame. Links behind a moving joint off the chain are left out (docs/dynamics.md).
void add_inertias(const urdf::ModelInterface& urdf, const std::vector<std::string>& links,
                  const std::string& source, ModelBuilder& builder) {
  const std::set<std::string> on_chain(links.begin(), links.end());
  for (const auto& name : links) {
    // Depth-first through the fixed joints below `name`, with each link's pose in it.
    std::vector<std::pair<urdf::LinkConstSharedPtr, Eigen::Isometry3d>> stack = {
        {urdf.getLink(name), Eigen::Isometry3d::Identity()}};
    while (!stack.empty()) {
      // Not a structured binding: clang 14 (the fuzz build) cannot capture one in a lambda.
      const urdf::LinkConstSharedPtr link = stack.back().first;
      const Eigen::Isometry3d T_chain_link = stack.back().second;
      stack.pop_back();
      if (link->inertial) {
        with_source(source, [&] {
          builder.add_inertia(name, to_inertia(*link->inertial).expressed_in(T_chain_link));
        });
      }
      for (const auto& joint : link->child_joints) {
        if (on_chain.count(joint->child_link_name) != 0) continue;
        if (joint->type != urdf::Joint::FIXED) continue;
        stack.emplace_back(
            urdf.getLink(joint->child_link_name),
            T_chain_link * detail::to_isometry(joint->parent_to_joint_origin_transform));
      }
    }
  }
}

Model build_chain(const urdf::ModelInterface& urdf, const UrdfTree& tree,
                  const ChainSelection& chain, std::vector<std::string>* notes) {
  const std::string& source = tree.source;
  const std::vector<std::string> links = tree.path(chain.base, chain.tip);
  std::vector<urdf::JointConstSharedPtr> path;
  for (size_t i = 1; i < links.size(); ++i) path.push_back(urdf.getLink(links[i])->parent_joint);

  ModelBuilder builder(urdf.getName(), chain.base);
  for (const auto& joint : path) {
    const JointType type = to_joint_type(*joint, source, chain);
    double lower = 0.0;
    double upper = 0.0;
    if (type == JointType::revolute || type == JointType::prismatic) {
      if (!joint->limits) {
        throw Error(
            fmt::format("{}: {} joint '{}' has no <limit>: expected lower and upper "
                        "limits",
                        source, to_string(type), joint->name));
      }
      lower = joint->limits->lower;
      upper = joint->limits->upper;
      if (lower == 0.0 && upper == 0.0 && notes != nullptr) {
        notes->push_back(
            fmt::format("{} joint '{}' has limits [0, 0] (urdfdom reads a missing "
                        "lower or upper as 0): it cannot move within its limits",
                        to_string(type), joint->name));
      }
    }
    const Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
    with_source(source, [&] {
      builder.add_joint(joint->name, type, joint->parent_link_name, joint->child_link_name,
                        detail::to_isometry(joint->parent_to_joint_origin_transform), axis, lower,
                        upper);
    });
  }
  apply_mimics(urdf, path, source, builder, notes);
  add_inertias(urdf, links, source, builder);
  Model model;
  with_source(source, [&] { model = std::move(builder).build(); });
  return model;
}

}  // namespace

UrdfTree inspect_urdf_string(const std::string& xml, const std::string& source_name) {
  const auto urdf = detail::parse_urdf(xml, source_name, nullptr);
  return detail::make_urdf_tree(*urdf, source_name);
}

UrdfTree inspect_urdf_file(const std::string& path) {
  return inspect_urdf_string(detail::read_text_file(path, "URDF file"), path);
}

std::vector<std::string> urdf_leaf_links(const std::string& path) {
  return inspect_urdf_file(path).leaf_links();
}

Model load_urdf_string(const std::string& xml, const ChainSelection& chain,
                       const std::string& source_name, std::vector<std::string>* notes) {
  const auto urdf = detail::parse_urdf(xml, source_name, notes);
  const UrdfTree tree = detail::make_urdf_tree(*urdf, source_name);
  return build_chain(*urdf, tree, tree.resolve(chain), notes);
}

Model load_urdf_file(const std::string& path, const ChainSelection& chain,
                     std::vector<std::string>* notes) {
  return load_urdf_string(detail::read_text_file(path, "URDF file"), chain, path, notes);
}

}  // namespace armkin
