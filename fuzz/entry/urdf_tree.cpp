// Fuzz target "urdf_tree": URDF structure generated from the bytes, not byte-mutated text: up to
// 48 links and 64 joints whose parents and children the bytes choose (so self-loops, second
// parents, cycles beside the tree and disconnected links come up at once), every joint type,
// origins from tiny to overflowing, and elements nested up to 160 deep around the robot's parts.
// Checks that loading ends (no hang, no crash), that every Error names the source, that a
// structure which is a tree is accepted as one, that one which is not is refused, and that
// nesting beyond the limit is refused by the pre-scan with the limit named.
#include <fmt/format.h>

#include <string>
#include <vector>

#include "../fuzz_input.hpp"
#include "../fuzz_targets.hpp"
#include "armkin/error.hpp"
#include "armkin/io/urdf.hpp"
#include "model_checks.hpp"

namespace armkin::fuzz {

namespace {

struct GeneratedJoint {
  int parent = 0;
  int child = 0;
  int type = 0;  // index into kTypes
};

constexpr const char* kTypes[] = {"revolute", "continuous", "prismatic",
                                  "fixed",    "floating",   "planar"};

/// Whether the joints make the links one tree: one parent per link (never itself), one link
/// without a parent, every link reachable from it. Quadratic, independent of the loader's check.
bool is_tree(int links, const std::vector<GeneratedJoint>& joints) {
  std::vector<int> parent(static_cast<size_t>(links), -1);
  for (const auto& j : joints) {
    if (j.parent == j.child || parent[static_cast<size_t>(j.child)] >= 0) return false;
    parent[static_cast<size_t>(j.child)] = j.parent;
  }
  int roots = 0;
  for (int i = 0; i < links; ++i) {
    if (parent[static_cast<size_t>(i)] < 0) ++roots;
    int k = i;
    for (int steps = 0; parent[static_cast<size_t>(k)] >= 0; ++steps) {
      if (steps > links) return false;  // a cycle
      k = parent[static_cast<size_t>(k)];
    }
  }
  return roots == 1;
}

std::string origin_value(FuzzInput& in) {
  static constexpr double kValues[] = {0.0, 0.1, -0.25, 1e-300, 1e150, 1e300, 1.7e308};
  return fmt::format("{}", kValues[in.integer(0, 6)]);
}

}  // namespace

void fuzz_urdf_tree(const std::uint8_t* data, std::size_t size) {
  FuzzInput in(data, size);
  const int links = in.integer(1, 48);
  const int joint_count = in.integer(0, 64);
  const int nesting = in.flag() ? in.integer(0, 160) : 0;
  std::vector<GeneratedJoint> joints;
  for (int j = 0; j < joint_count; ++j) {
    GeneratedJoint g;
    // Mostly a chain or tree (parent before child), sometimes any pair.
    g.child = in.integer(0, links - 1);
    g.parent = in.flag() || g.child == 0 ? in.integer(0, links - 1) : in.integer(0, g.child - 1);
    g.type = in.integer(0, 5);
    joints.push_back(g);
  }
  std::string xml = "<?xml version=\"1.0\"?>\n<robot name=\"gen\">\n";
  for (int i = 0; i < nesting; ++i) xml += "<group>";
  for (int i = 0; i < links; ++i) xml += fmt::format("<link name=\"l{}\"/>\n", i);
  for (size_t j = 0; j < joints.size(); ++j) {
    const GeneratedJoint& g = joints[j];
    xml += fmt::format(
        "<joint name=\"j{}\" type=\"{}\"><parent link=\"l{}\"/><child link=\"l{}\"/>"
        "<origin xyz=\"{} {} {}\" rpy=\"0 {} 0\"/><axis xyz=\"0 {} 1\"/>"
        "<limit lower=\"-1\" upper=\"{}\" effort=\"1\" velocity=\"1\"/></joint>\n",
        j, kTypes[g.type], g.parent, g.child, origin_value(in), origin_value(in), origin_value(in),
        in.integer(0, 3), in.integer(0, 1), in.flag() ? "1" : "1e200");
  }
  for (int i = 0; i < nesting; ++i) xml += "</group>";
  xml += "</robot>\n";

  const bool too_deep = nesting + 1 > 100;  // <robot> is the first level
  const bool tree = is_tree(links, joints);
  UrdfTree parsed;
  try {
    parsed = inspect_urdf_string(xml, "gen.urdf");
  } catch (const Error& e) {
    const std::string_view what = e.what();
    expect(what.starts_with("gen.urdf"),
           fmt::format("a URDF error that does not name the source: '{}'", what));
    expect(!too_deep || what.find("the nesting limit") != std::string_view::npos,
           fmt::format("nesting of {} refused without naming the limit: '{}'", nesting, what));
    // urdfdom refuses some trees (unknown joint types are read, limits checked): not a cycle.
    expect(!tree || what.find("cycle") == std::string_view::npos,
           fmt::format("a tree refused as a cycle: '{}'", what));
    return;
  }
  expect(!too_deep, fmt::format("elements nested {} deep were accepted", nesting + 1));
  expect(tree, "a structure that is not a tree was accepted");
  expect(parsed.links.size() == static_cast<size_t>(links), "the tree lost or repeated links");
  try {
    check_model(load_urdf_string(xml, {}, "gen.urdf"), true);
  } catch (const Error& e) {
    expect(std::string_view(e.what()).starts_with("gen.urdf"),
           fmt::format("a URDF error that does not name the source: '{}'", e.what()));
  }
}

}  // namespace armkin::fuzz
