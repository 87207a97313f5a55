#pragma once
// Four doubles as one value, for column arithmetic on 4 x 4 transforms that compiles to one AVX
// register in an AVX clone and to two SSE2 registers otherwise. Internal to armkin.

namespace armkin::detail {

/// GCC/Clang vector extension; aligned(8) and may_alias make loads from any double* legal.
typedef double Lane4 __attribute__((vector_size(32), aligned(8), may_alias));
/// Eight doubles: one AVX-512 register, two AVX ones.
typedef double Lane8 __attribute__((vector_size(64), aligned(8), may_alias));
/// The same vectors as values (naturally aligned, no may_alias: template arguments drop those
/// attributes). Memory goes through load4/load8/store4 or memcpy.
typedef double Lane4v __attribute__((vector_size(32)));
typedef double Lane8v __attribute__((vector_size(64)));

// Always inlined, so that each clone uses its own registers and no out-of-line copy with the
// baseline's calling convention for 32-byte vectors exists: -Wpsabi, which warns about that
// convention, is off for the files that include this header.
#pragma GCC diagnostic ignored "-Wpsabi"
[[gnu::always_inline]] inline Lane4 load4(const double* p) {
  return *reinterpret_cast<const Lane4*>(p);
}
[[gnu::always_inline]] inline void store4(double* p, Lane4 v) {
  *reinterpret_cast<Lane4*>(p) = v;
}
[[gnu::always_inline]] inline Lane8 load8(const double* p) {
  return *reinterpret_cast<const Lane8*>(p);
}

/// ARMKIN_CLONES: compiles a hot function for x86-64-v3 (AVX2 with FMA) and the baseline, the
/// clone picked when the program loads (GCC on x86-64). No AVX-512 clone: forward kinematics is
/// bound by latency, and on a Sapphire Rapids core its AVX-512 clone ran 1.4x slower than the
/// AVX2 one (Panda 107 vs 75 ns; the batch kernels, bound by throughput, do gain from AVX-512).
/// The v3 clone contracts a * b + c into fused multiply-adds, so its results can differ from the
/// baseline's in the last bit (tests compare kinematics with tolerances of 1e-12 and more). What
/// the function calls runs in the clone only when inlined.
/// -DARMKIN_CLONES=OFF (CMake) leaves the baseline build only.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(ARMKIN_NO_CLONES)
#define ARMKIN_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define ARMKIN_CLONES
#endif

}  // namespace armkin::detail
