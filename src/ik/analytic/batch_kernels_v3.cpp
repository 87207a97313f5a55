// The batch kernels for x86-64-v3 (this file is compiled with -march=x86-64-v3; see
// parallel_batch_kernel.hpp).
#include "parallel_batch_kernel.hpp"
#include "spherical_batch_kernel.hpp"

namespace armkin::detail {

void solve_parallel_batch_v3(const ParallelBatchChain& chain, const BatchTargets& in,
                             BatchAnswers& out) {
  parallel_batch_kernel(chain, in, out);
}

void solve_spherical_batch_v3(const SphericalBatchChain& chain, const BatchTargets& in,
                              BatchAnswers& out) {
  spherical_batch_kernel(chain, in, out);
}

}  // namespace armkin::detail
