// The branch-free kernels of rrp_fk_batch and rrp_ik_batch (rrp_batch.cpp), one per instruction
// set. Built with -fno-math-errno, so that std::sqrt vectorises (no libm call is made here: the
// same IEEE square roots), and -ffp-contract=off, so that only the explicit std::fma of the FMA
// variants fuse (CMakeLists.txt).
#include "rrp_batch_kernels.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "../detail/atan2.hpp"
#include "../detail/fma.hpp"
#include "../detail/sincos.hpp"
#include "armkin/ik/rrp.hpp"

// GCC on x86-64: each kernel is compiled three times from one always-inline body: AVX-512F and
// AVX2 + FMA, both with fused multiply-adds (bit-identical to each other), and the baseline
// (SSE2, no FMA: not vectorised, a few ulp apart). The widest one the processor runs is picked
// once at run time.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define ARMKIN_RRP_X86_VARIANTS 1
#define ARMKIN_TARGET(isa) __attribute__((target(isa)))
#else
#define ARMKIN_RRP_X86_VARIANTS 0
#endif

#if defined(__clang__)
// clang does not vectorise the IK loop of the baseline variant (the only one it builds) and
// says so for an `omp simd` loop: expected, not a defect.
#pragma clang diagnostic ignored "-Wpass-failed"
#endif

namespace armkin {

namespace detail {

static_assert(static_cast<int>(IkStatus::solved) == 0, "ik_body writes solved as 0");

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// The slack by which the fast path keeps away from every decision boundary of RrpIk::solve:
/// its r and h differ from solve()'s std::hypot by < 3 ulp, its angles from std::atan2 by < 4e-15
/// rad (a few ulp of pi), so a point that passes with the slack passes solve()'s tests too and
/// gets the same status and branch. Points within the slack of a boundary go to solve() itself.
constexpr double kSlack = 1e-14;       ///< relative to the arm's length scale
constexpr double kAngleSlack = 1e-14;  ///< rad
/// Largest r of the fast path: the shared division multiplies two lengths.
constexpr double kMaxFastReach = 1e150;

template <bool kFma>
[[gnu::always_inline]] inline bool fk_body(const RrpParameters& p, const double* __restrict t1,
                                           const double* __restrict t2, const double* __restrict dd,
                                           double* __restrict x, double* __restrict y,
                                           double* __restrict z, std::size_t n) {
  const double L1 = p.L1, L2 = p.L2;
  std::uint64_t any_large = 0;
#pragma omp simd reduction(| : any_large)
  for (std::size_t i = 0; i < n; ++i) {
    const double a = t1[i], b = t2[i];
    any_large |= static_cast<std::uint64_t>(!(std::abs(a) <= kSincosRangeLimit)) |
                 static_cast<std::uint64_t>(!(std::abs(b) <= kSincosRangeLimit));
    double s1, c1, s2, c2;
    sincos_one<kFma>(a, s1, c1);
    sincos_one<kFma>(b, s2, c2);
    const double reach = L2 + dd[i];
    const double horizontal = reach * c2;
    x[i] = -horizontal * s1;
    y[i] = horizontal * c1;
    z[i] = madd<kFma>(reach, s2, L1);
  }
  return any_large != 0;
}

template <bool kFma>
[[gnu::always_inline]] inline std::size_t ik_body(const RrpIkFast& k, const double* __restrict px,
                                                  const double* __restrict py,
                                                  const double* __restrict pz,
                                                  double* __restrict q1, double* __restrict q2,
                                                  double* __restrict qd,
                                                  IkStatus* __restrict status, std::size_t n) {
  const RrpIkFast c = k;  // by value: no aliasing doubts
  std::size_t pending = 0;
#pragma omp simd reduction(+ : pending)
  for (std::size_t i = 0; i < n; ++i) {
    const double x = px[i], y = py[i], z = pz[i];
    // solve()'s quantities: h = hypot(x, y), dz, r = hypot(h, dz), the principal branch. No
    // overflow or underflow matters: a square that overflows makes r infinite (the point fails
    // both tests below), and one that underflows is negligible beside h > tol >= 1e-12.
    const double dz = z - c.L1;
    const double hh = madd<kFma>(x, x, y * y);
    const double r2 = madd<kFma>(dz, dz, hh);
    const double h = std::sqrt(hh);
    const double r = std::sqrt(r2);
    // theta1 = atan2(-x, y), theta2 = atan2(dz, h), with one division for both: wherever the
    // result is used, the denominators are >= h / 2 > 5e-13 (inside atan2_one's domain too) and
    // <= 2 r < 2e150, so their product neither underflows nor overflows.
    const Atan2Reduced a1 = atan2_reduce(-x, y);
    const Atan2Reduced a2 = atan2_reduce(dz, h);
    const double inv = 1.0 / (a1.den * a2.den);
    const double theta1 = atan2_finish<kFma>(a1, a1.num * (a2.den * inv));
    const double theta2 = atan2_finish<kFma>(a2, a2.num * (a1.den * inv));
    // Solved with the principal branch first: off the axis, strictly inside the reach and the d
    // limits, theta1 and theta2 within their limits in the representation solve() lists first.
    // (& rather than &&: no branches, so that the loop vectorises on every instruction set.)
    const bool solved = (h > c.h_min) & (r > c.r_lo) & (r < c.r_hi) & (theta1 >= c.t1_lo) &
                        (theta1 <= c.t1_hi) & (theta2 >= c.t2_lo) & (theta2 <= c.t2_hi);
    // Unreachable: a finite target farther than tol from [reach_lo, reach_hi].
    const bool unreachable = c.unreachable_fast & (r2 <= std::numeric_limits<double>::max()) &
                             ((r < c.u_lo) | (r > c.u_hi));
    q1[i] = select_bits(solved, theta1, 0.0);
    q2[i] = select_bits(solved, theta2, 0.0);
    qd[i] = select_bits(solved, r - c.L2, 0.0);
    const int solved_mask = -static_cast<int>(solved);
    const int unreachable_mask = -static_cast<int>(unreachable);
    status[i] = static_cast<IkStatus>(  // solved (0), else unreachable or pending, by masks
        ~solved_mask & ((unreachable_mask & static_cast<int>(IkStatus::unreachable)) |
                        (~unreachable_mask & static_cast<int>(kRrpIkPending))));
    pending += static_cast<std::size_t>(!solved & !unreachable);
  }
  return pending;
}

// One FK and one IK entry point per instruction set: ATTRIBUTES compile the bodies above for it
// (they are always inlined), FUSED picks the fused multiply-adds.
#define ARMKIN_RRP_VARIANT(NAME, FUSED, ATTRIBUTES)                                            \
  ATTRIBUTES bool fk_##NAME(const RrpParameters& p, const double* t1, const double* t2,        \
                            const double* d, double* x, double* y, double* z, std::size_t n) { \
    return fk_body<FUSED>(p, t1, t2, d, x, y, z, n);                                           \
  }                                                                                            \
  ATTRIBUTES std::size_t ik_##NAME(const RrpIkFast& k, const double* x, const double* y,       \
                                   const double* z, double* t1, double* t2, double* d,         \
                                   IkStatus* status, std::size_t n) {                          \
    return ik_body<FUSED>(k, x, y, z, t1, t2, d, status, n);                                   \
  }

ARMKIN_RRP_VARIANT(baseline, false, )
#if ARMKIN_RRP_X86_VARIANTS
ARMKIN_RRP_VARIANT(avx2, true, ARMKIN_TARGET("avx2,fma"))
ARMKIN_RRP_VARIANT(avx512, true, ARMKIN_TARGET("avx512f"))
#endif
#undef ARMKIN_RRP_VARIANT

RrpSimd detect_simd() {
#if ARMKIN_RRP_X86_VARIANTS
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return RrpSimd::avx512;
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return RrpSimd::avx2;
#endif
  return RrpSimd::baseline;
}

}  // namespace

std::string_view to_string(RrpSimd simd) {
  switch (simd) {
    case RrpSimd::avx512:
      return "avx512f";
    case RrpSimd::avx2:
      return "avx2";
    case RrpSimd::baseline:
      break;
  }
  return "baseline";
}

bool rrp_simd_supported(RrpSimd simd) {
  return static_cast<int>(simd) <= static_cast<int>(rrp_simd_selected());
}

RrpSimd rrp_simd_selected() {
  static const RrpSimd selected = detect_simd();
  return selected;
}

RrpIkFast rrp_ik_fast(const RrpParameters& p) {
  // solve()'s boundaries (rrp.cpp): tol, the reach [L2 + d_lower, L2 + d_upper], the d limits
  // widened by 1e-12, theta1 in (-pi, pi] within [theta1_lower, theta1_upper] with no lower
  // representation (theta1 - 2 pi < theta1_lower - 1e-12), the same for theta2.
  constexpr double lim_tol = 1e-12;
  const double reach_lo = p.L2 + p.d_lower;
  const double reach_hi = p.L2 + p.d_upper;
  const double tol = RrpIk::kTolerance * std::max(1.0, reach_hi);
  const double d_lo = p.d_lower - lim_tol;
  const double d_hi = p.d_upper + lim_tol;
  // The slack of r: a multiple of the rounding of every length above and of r itself (r < r_hi).
  const double scale = std::abs(p.L2) + std::abs(reach_lo) + std::abs(reach_hi) + std::abs(d_lo) +
                       std::abs(d_hi) + tol;
  const double dr = kSlack * scale;
  RrpIkFast k{};
  k.L1 = p.L1;
  k.L2 = p.L2;
  k.h_min = tol + kSlack * tol;
  k.r_lo = std::max(reach_lo, d_lo + p.L2) + dr;
  k.r_hi = std::min({reach_hi, d_hi + p.L2, kMaxFastReach}) - dr;
  k.t1_lo = std::max(p.theta1_lower, -kPi) + kAngleSlack;
  k.t1_hi = std::min(p.theta1_upper, (p.theta1_lower - lim_tol) + kTwoPi) - kAngleSlack;
  k.t2_lo = std::max(p.theta2_lower, -kPi) + kAngleSlack;
  k.t2_hi = std::min(p.theta2_upper, (p.theta2_lower - lim_tol) + kTwoPi) - kAngleSlack;
  k.u_lo = reach_lo - tol - dr;
  k.u_hi = reach_hi + tol + dr;
  k.unreachable_fast = reach_lo >= 0.0;
  return k;
}

bool rrp_fk_kernel(RrpSimd simd, const RrpParameters& p, const double* t1, const double* t2,
                   const double* d, double* x, double* y, double* z, std::size_t n) {
#if ARMKIN_RRP_X86_VARIANTS
  if (simd == RrpSimd::avx512) return fk_avx512(p, t1, t2, d, x, y, z, n);
  if (simd == RrpSimd::avx2) return fk_avx2(p, t1, t2, d, x, y, z, n);
#endif
  (void)simd;
  return fk_baseline(p, t1, t2, d, x, y, z, n);
}

std::size_t rrp_ik_kernel(RrpSimd simd, const RrpIkFast& k, const double* x, const double* y,
                          const double* z, double* t1, double* t2, double* d, IkStatus* status,
                          std::size_t n) {
#if ARMKIN_RRP_X86_VARIANTS
  if (simd == RrpSimd::avx512) return ik_avx512(k, x, y, z, t1, t2, d, status, n);
  if (simd == RrpSimd::avx2) return ik_avx2(k, x, y, z, t1, t2, d, status, n);
#endif
  (void)simd;
  return ik_baseline(k, x, y, z, t1, t2, d, status, n);
}

}  // namespace detail

}  // namespace armkin
