#pragma once
// Private to the URDF loader: checks of URDF text and of the parsed link graph that urdfdom does
// not make (limits in docs/bad-input.md, "URDF limits").
#include <urdf_model/model.h>

#include <cstddef>
#include <string>

namespace armkin::detail {

/// Largest URDF text read (bytes): beyond it urdfdom's memory (about 2 kB per link) would grow
/// without bound.
inline constexpr size_t kUrdfMaxBytes = size_t{512} << 20;
/// Deepest XML element nesting accepted (a URDF needs about 5): TinyXML parses recursively.
inline constexpr int kUrdfMaxNesting = 100;

/// Most links accepted: urdfdom recurses once per link of a chain, and a chain of a million links
/// overflows its stack.
inline constexpr size_t kUrdfMaxLinks = 100000;

/// Throws Error naming `source` when `xml` is larger than kUrdfMaxBytes, has more than
/// kUrdfMaxLinks links or nests elements deeper than kUrdfMaxNesting (with the line of the element
/// that goes too deep). One linear pass that skips comments, CDATA, declarations, processing
/// instructions and quoted attribute values. `max_bytes` lowers the size limit (for tests).
void check_urdf_text(const std::string& xml, const std::string& source,
                     size_t max_bytes = kUrdfMaxBytes);

/// Throws Error naming `source` and the joint or links when the joints do not form a tree below
/// the root: a joint whose parent and child are the same link, a link that is the child of two
/// joints, or links that a cycle of joints keeps apart from the root. Linear in the links.
void check_urdf_tree(const urdf::ModelInterface& model, const std::string& source);

}  // namespace armkin::detail
