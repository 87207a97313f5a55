#include "armkin/robots/planar.hpp"

#include <fmt/format.h>

#include <cmath>

#include "armkin/error.hpp"

namespace armkin {

DhTable planar_dh_table(const std::string& name, const std::vector<double>& lengths, double limit) {
  if (lengths.empty()) throw Error(fmt::format("{}: expected at least one link length", name));
  if (!std::isfinite(limit) || limit <= 0.0) {
    throw Error(fmt::format("{}: joint limit {} rad: expected a finite value > 0", name, limit));
  }
  DhTable t;
  t.name = name;
  t.convention = DhConvention::standard;
  for (size_t i = 0; i < lengths.size(); ++i) {
    if (!std::isfinite(lengths[i]) || lengths[i] <= 0.0) {
      throw Error(fmt::format("{}: link length L{} = {} m: expected a finite value > 0", name,
                              i + 1, lengths[i]));
    }
    t.rows.push_back(DhRow{"", JointType::revolute, lengths[i], 0.0, 0.0, 0.0, -limit, limit});
    t.parameters.push_back({fmt::format("L{}", i + 1), lengths[i], "m"});
  }
  return t;
}

}  // namespace armkin
