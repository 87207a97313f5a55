// The table of fuzz targets and the invariant check they share.
#include "../fuzz_targets.hpp"

namespace armkin::fuzz {

void expect(bool condition, std::string_view what) {
  if (!condition) throw InvariantViolation(std::string(what));
}

const std::vector<FuzzTarget>& fuzz_targets() {
  static const std::vector<FuzzTarget> targets = {
      {"urdf", fuzz_urdf},
      {"dh", fuzz_dh},
      {"csv", fuzz_csv},
      {"rrp_ik", fuzz_rrp_ik},
      {"numeric_ik", fuzz_numeric_ik},
      {"analytic_ik", fuzz_analytic_ik},
      {"api", fuzz_api},
      {"urdf_tree", fuzz_urdf_tree},
      {"http", fuzz_http},
  };
  return targets;
}

}  // namespace armkin::fuzz
