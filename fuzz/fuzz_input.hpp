#pragma once
// Turns a fuzzer's bytes into the values a fuzz target needs: small integers, choices, doubles of
// every kind (NaN, infinities, denormals, huge, tiny, edge values the target names) and text.
// Shared by the libFuzzer programs and their regression replay (tests/test_fuzz_regressions.cpp).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <string_view>

namespace armkin::fuzz {

/// Reads values from the front of a byte string; once it is used up every read gives 0 (or the
/// first choice), so every input, even an empty one, is a valid input.
class FuzzInput {
 public:
  FuzzInput(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  /// True once every byte has been read.
  bool empty() const { return size_ == 0; }
  /// Bytes left.
  std::size_t remaining() const { return size_; }

  /// The next byte (0 when none is left).
  std::uint8_t byte() {
    if (size_ == 0) return 0;
    const std::uint8_t b = *data_;
    ++data_;
    --size_;
    return b;
  }

  /// The next 64 bits, little-endian (missing bytes read as 0).
  std::uint64_t bits64() {
    std::uint64_t value = 0;
    for (int i = 0; i < 8; ++i) value |= static_cast<std::uint64_t>(byte()) << (8 * i);
    return value;
  }

  /// An integer in [lo, hi] from one or two bytes.
  int integer(int lo, int hi) {
    const unsigned span = static_cast<unsigned>(hi - lo) + 1u;
    unsigned raw = byte();
    if (span > 256u) raw = raw | (static_cast<unsigned>(byte()) << 8);
    return lo + static_cast<int>(raw % span);
  }

  /// True or false from one byte.
  bool flag() { return (byte() & 1u) != 0; }

  /// A double from 64 raw bits: any value, NaN payloads and denormals included.
  double raw_double() {
    const std::uint64_t bits = bits64();
    double value = 0.0;
    std::memcpy(&value, &bits, sizeof value);
    return value;
  }

  /// A double in [lo, hi] (lo, hi finite, lo <= hi) from 32 bits.
  double uniform(double lo, double hi) {
    std::uint32_t bits = 0;
    for (int i = 0; i < 4; ++i) bits |= static_cast<std::uint32_t>(byte()) << (8 * i);
    const double t = static_cast<double>(bits) / 4294967295.0;
    return lo + (hi - lo) * t;
  }

  /// A double of any kind: one byte picks raw bits, a special value, `near` scaled by a power of
  /// ten and nudged by a few ulps, or a uniform value in [-scale, scale].
  double any_double(double near = 1.0, double scale = 1.0) {
    switch (byte() % 6) {
      case 0:
        return raw_double();
      case 1:
        return special();
      case 2: {  // near * 10^k, k in [-12, 12], then a few ulps either way
        double value = near;
        const int k = integer(-12, 12);
        for (int i = 0; i < (k < 0 ? -k : k); ++i) value = k < 0 ? value / 10.0 : value * 10.0;
        return nudge(value, integer(-4, 4));
      }
      case 3:
        return nudge(near, integer(-64, 64));
      case 4:
        return uniform(-scale, scale);
      default:
        return near * (1.0 + uniform(-1e-11, 1e-11));
    }
  }

  /// One of the values that break numerical code: zeros, NaN, infinities, extremes, denormals.
  double special() {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    constexpr double kValues[] = {0.0,
                                  -0.0,
                                  1.0,
                                  -1.0,
                                  std::numeric_limits<double>::quiet_NaN(),
                                  -std::numeric_limits<double>::quiet_NaN(),
                                  kInf,
                                  -kInf,
                                  std::numeric_limits<double>::max(),
                                  std::numeric_limits<double>::lowest(),
                                  std::numeric_limits<double>::min(),
                                  std::numeric_limits<double>::denorm_min(),
                                  -std::numeric_limits<double>::denorm_min(),
                                  std::numeric_limits<double>::epsilon(),
                                  1e-300,
                                  1e300,
                                  -1e300,
                                  1e-12,
                                  -1e-12,
                                  1e154,
                                  3.141592653589793,
                                  -3.141592653589793,
                                  6.283185307179586,
                                  1.5707963267948966,
                                  -1.5707963267948966};
    return kValues[byte() % (sizeof kValues / sizeof kValues[0])];
  }

  /// `value` moved by `ulps` units in the last place (toward +inf for ulps > 0).
  static double nudge(double value, int ulps) {
    for (int i = 0; i < (ulps < 0 ? -ulps : ulps); ++i) {
      value = ulps > 0 ? next_up(value) : -next_up(-value);
    }
    return value;
  }

  /// The bytes left, as text; afterwards the input is empty.
  std::string_view rest() {
    const std::string_view text(reinterpret_cast<const char*>(data_), size_);
    data_ += size_;
    size_ = 0;
    return text;
  }

 private:
  static double next_up(double value) {
    if (value != value || value == std::numeric_limits<double>::infinity()) return value;
    if (value == 0.0) return std::numeric_limits<double>::denorm_min();
    std::uint64_t bits = 0;
    std::memcpy(&bits, &value, sizeof bits);
    bits = value > 0.0 ? bits + 1 : bits - 1;
    std::memcpy(&value, &bits, sizeof bits);
    return value;
  }

  const std::uint8_t* data_;
  std::size_t size_;
};

}  // namespace armkin::fuzz
