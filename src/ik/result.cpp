#include "armkin/ik/result.hpp"

namespace armkin {

std::string_view to_string(IkStatus status) {
  switch (status) {
    case IkStatus::solved:
      return "solved";
    case IkStatus::singular:
      return "singular";
    case IkStatus::unreachable:
      return "unreachable";
    case IkStatus::outside_limits:
      return "outside_limits";
    case IkStatus::not_converged:
      return "not_converged";
    case IkStatus::invalid_input:
      return "invalid_input";
  }
  return "unknown";
}

}  // namespace armkin
