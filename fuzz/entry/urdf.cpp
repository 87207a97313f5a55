// Fuzz target "urdf": URDF text through urdfdom into the link tree (inspect_urdf_string) and a
// chain Model (load_urdf_string), default chain and the chain to the last leaf.
#include "armkin/io/urdf.hpp"

#include <fmt/format.h>

#include <string>
#include <vector>

#include "../fuzz_targets.hpp"
#include "armkin/error.hpp"
#include "model_checks.hpp"

namespace armkin::fuzz {

void fuzz_urdf(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  UrdfTree tree;
  try {
    tree = inspect_urdf_string(xml, "fuzz.urdf");
  } catch (const Error& e) {
    expect(std::string_view(e.what()).starts_with("fuzz.urdf: "),
           fmt::format("a URDF error that does not name the source: '{}'", e.what()));
    return;
  }
  expect(!tree.links.empty() && tree.links.front().name == tree.root_link,
         "the link tree does not start at the root");
  std::vector<ChainSelection> chains = {ChainSelection{}};
  const std::vector<std::string> leaves = tree.leaf_links();
  expect(!leaves.empty(), "a URDF tree without leaves");
  if (leaves.back() != tree.root_link) chains.push_back({tree.root_link, leaves.back()});
  for (const ChainSelection& chain : chains) {
    std::vector<std::string> notes;
    Model model;
    try {
      model = load_urdf_string(xml, chain, "fuzz.urdf", &notes);
    } catch (const Error& e) {
      expect(std::string_view(e.what()).starts_with("fuzz.urdf: "),
             fmt::format("a URDF error that does not name the source: '{}'", e.what()));
      continue;
    }
    check_model(model, true);
  }
}

}  // namespace armkin::fuzz
