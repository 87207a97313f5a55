#include "wrist_lanes.hpp"

#include <Eigen/Geometry>

#include "lane_vec3.hpp"
#include "wrist_roots.hpp"

namespace armkin::detail {

using namespace lane;

ARMKIN_CLONES void solve_wrist_lanes(const WristAxes& axes, const WristLanes& in, double singular,
                                     double exact, WristLaneRoots& out) {
  const V3 u{load4(in.u[0]), load4(in.u[1]), load4(in.u[2])};
  const V3 v{load4(in.v[0]), load4(in.v[1]), load4(in.v[2])};
  const WristRoots<Lane4v> roots = wrist_roots(axes, u, v, singular, exact);
  for (int l = 0; l < 4; ++l) {
    for (int root = 0; root < 2; ++root) {
      for (int j = 0; j < 3; ++j) {
        out.c[l][root][j] = roots.c[root][j][l];
        out.s[l][root][j] = roots.s[root][j][l];
      }
    }
    out.regular[l] = roots.regular[l] != 0;
  }
}

}  // namespace armkin::detail
