#pragma once
// Reading a whole text file for the model loaders, with an armkin::Error naming the path.
#include <string>
#include <string_view>

namespace armkin::detail {

/// The whole content of the file at `path`. Throws Error "cannot read <kind> '<path>': <why>"
/// when it does not exist, is a directory or cannot be read.
std::string read_text_file(const std::string& path, std::string_view kind);

}  // namespace armkin::detail
