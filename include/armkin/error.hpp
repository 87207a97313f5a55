#pragma once
// The one exception type of armkin: bad input at a boundary (file, CLI, API precondition).
#include <stdexcept>
#include <string>

namespace armkin {

/// Thrown for bad input: the message says what was expected, what came, and where.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace armkin
