#pragma once
// A small seeded random generator whose sequence is fixed by this file alone (xoshiro256**),
// so results that use it are the same bit for bit on every platform and standard library.
#include <cstdint>

namespace armkin {

/// xoshiro256** (Blackman and Vigna, 2018), its state filled by SplitMix64 from one 64-bit seed.
/// Unlike the distributions of <random>, every draw below is defined here, so a seed gives the
/// same numbers everywhere.
class Xoshiro256 {
 public:
  /// Seeds the generator; any value (0 included) gives a valid, distinct sequence.
  explicit Xoshiro256(std::uint64_t seed = 0) { reseed(seed); }

  /// Restarts the sequence from `seed`.
  void reseed(std::uint64_t seed) {
    for (auto& word : s_) {
      seed += 0x9e3779b97f4a7c15ULL;  // SplitMix64
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
      word = z ^ (z >> 31);
    }
  }

  /// The next 64 random bits.
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  /// Uniform double in [0, 1) with 53 random bits.
  double uniform01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  /// Uniform double in [lo, hi) (lo when lo == hi); lo and hi finite.
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4] = {};
};

}  // namespace armkin
