#pragma once
// The branch-free kernels behind rrp_fk_batch and rrp_ik_batch, one per instruction set. Internal
// to armkin (the tests and bench_rrp call them directly to compare and time every variant).
#include <cstddef>
#include <string_view>

#include "armkin/ik/result.hpp"
#include "armkin/robots/rrp.hpp"

namespace armkin::detail {

/// The instruction sets the kernels are compiled for (GCC on x86-64; elsewhere the baseline
/// only). avx512 (AVX-512F) and avx2 (AVX2 and FMA) use fused multiply-adds through std::fma and
/// nothing the compiler may fuse or reorder (-ffp-contract=off), so they give the same bits; the
/// baseline (SSE2) has no FMA: its results differ from theirs by a few ulp. Decisions (status,
/// branch) are the same in all three: each keeps a slack away from solve()'s boundaries.
enum class RrpSimd { baseline, avx2, avx512 };

std::string_view to_string(RrpSimd simd);
/// Whether this build has the variant and this processor (and OS) runs it.
bool rrp_simd_supported(RrpSimd simd);
/// The variant rrp_fk_batch and rrp_ik_batch use: the widest supported, chosen once.
RrpSimd rrp_simd_selected();

/// Status written by rrp_ik_kernel where RrpIk::solve must decide (not an IkStatus value).
inline constexpr IkStatus kRrpIkPending = static_cast<IkStatus>(0x7f);

/// The constants of the IK fast path, from the canonical parameters: solve()'s decision
/// boundaries moved inwards by a slack that covers the fast path's rounding (see rrp_ik_fast).
struct RrpIkFast {
  double L1, L2;          ///< shoulder height, boom offset at d = 0 (m)
  double h_min;           ///< solved needs h > h_min (off the base axis)
  double r_lo, r_hi;      ///< solved needs r_lo < r < r_hi (reach and d limits)
  double t1_lo, t1_hi;    ///< solved needs t1_lo <= theta1 <= t1_hi (limits, first turn)
  double t2_lo, t2_hi;    ///< solved needs t2_lo <= theta2 <= t2_hi
  double u_lo, u_hi;      ///< unreachable when r < u_lo or r > u_hi (finite targets)
  bool unreachable_fast;  ///< reach_lo >= 0: no reversed boom, so unreachable is that simple
};
RrpIkFast rrp_ik_fast(const RrpParameters& canonical);

/// Tool positions of n configurations (theta1, theta2, d) -> (x, y, z), with sincos_one. Returns
/// whether some angle is outside |angle| <= kSincosRangeLimit (or not finite): those points'
/// outputs are meaningless and must be recomputed with libm by the caller.
bool rrp_fk_kernel(RrpSimd simd, const RrpParameters& p, const double* t1, const double* t2,
                   const double* d, double* x, double* y, double* z, std::size_t n);

/// IK fast path of n targets: where it is certain to give solve()'s status (solved with the
/// principal branch, or unreachable), writes the joints (0 when unreachable) and the status;
/// elsewhere writes kRrpIkPending. Returns the number of pending points.
std::size_t rrp_ik_kernel(RrpSimd simd, const RrpIkFast& k, const double* x, const double* y,
                          const double* z, double* t1, double* t2, double* d, IkStatus* status,
                          std::size_t n);

}  // namespace armkin::detail
