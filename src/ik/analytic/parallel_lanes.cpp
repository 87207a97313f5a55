#include "parallel_lanes.hpp"

#include "lane_vec3.hpp"
#include "parallel_roots.hpp"
#include "subproblems.hpp"

namespace armkin::detail {

using namespace lane;

ParallelConstants parallel_constants(const AnalyticStructure& s, double singular) {
  ParallelConstants k;
  for (int i = 0; i < 6; ++i) k.h[i] = s.h[i], k.p[i] = s.p[i];
  k.u2 = perpendicular(s.h[1]);
  k.sign3 = s.h[2].dot(s.h[1]) > 0.0 ? 1.0 : -1.0;
  k.sign4 = s.h[3].dot(s.h[1]) > 0.0 ? 1.0 : -1.0;
  k.singular = singular;
  k.elbow = elbow_terms(s.h[2], s.p[3] - s.p[2], s.p[1] - s.p[2]);
  return k;
}

ARMKIN_CLONES void solve_parallel_lanes(const ParallelProblem& problem, const ParallelLanes& in,
                                        ParallelLaneRoots& out) {
  ParallelRoots<Lane4v> roots;
  parallel_roots(problem.k, problem.G, load4(in.c1), load4(in.s1), load4(in.c5), load4(in.s5),
                 roots);
  const Mask4 regular = roots.regular & (roots.cosa < 1.0) & (roots.cosa > -1.0);
  for (int l = 0; l < 4; ++l) {
    for (int root = 0; root < 2; ++root) {
      for (int j = 0; j < 6; ++j) {
        out.c[l][root][j] = roots.c[root][j][l];
        out.s[l][root][j] = roots.s[root][j][l];
      }
    }
    out.regular[l] = regular[l] != 0;
  }
}

}  // namespace armkin::detail
