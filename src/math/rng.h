#pragma once
// PCG32 (O'Neill 2014): small, fast, and the same stream on every machine.
#include <cstdint>

#include "math/vecmath.h"

namespace warpreel {

class Pcg32 {
 public:
  explicit Pcg32(std::uint64_t seed = 0x853c49e6748fea9bULL, std::uint64_t stream = 0xda3e39cb94b95bdbULL) {
    Seed(seed, stream);
  }
  void Seed(std::uint64_t seed, std::uint64_t stream) {
    state_ = 0;
    inc_ = (stream << 1u) | 1u;
    NextU32();
    state_ += seed;
    NextU32();
  }
  std::uint32_t NextU32() {
    std::uint64_t old = state_;
    state_ = old * 0x5851f42d4c957f2dULL + inc_;
    auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
    auto rot = static_cast<std::uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((~rot + 1u) & 31));
  }
  /// Uniform in [0, 1) with 53 random bits.
  double NextDouble() {
    std::uint64_t hi = NextU32(), lo = NextU32();
    return static_cast<double>(((hi << 32) | lo) >> 11) * 0x1p-53;
  }
  /// Uniform integer in [0, bound) without modulo bias.
  std::uint32_t NextBounded(std::uint32_t bound) {
    std::uint32_t threshold = (~bound + 1u) % bound;
    for (;;) {
      std::uint32_t r = NextU32();
      if (r >= threshold) return r % bound;
    }
  }

 private:
  std::uint64_t state_ = 0, inc_ = 0;
};

}  // namespace warpreel
