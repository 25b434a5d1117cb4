// The project's own PRNG (PCG32, O'Neill 2014) and the few distributions SIV needs, written here so that
// results are the same with every standard library (STYLE.md habit 10). Streams are derived from
// (seed, stage, label) with derive_stream so one layer never depends on the order others ran in.
#pragma once

#include <cmath>
#include <cstdint>

namespace siv {

class Pcg32 {
 public:
  explicit Pcg32(std::uint64_t seed = 0x853c49e6748fea9bULL, std::uint64_t stream = 0xda3e39cb94b95bdbULL) {
    state_ = 0;
    inc_ = (stream << 1u) | 1u;
    next_u32();
    state_ += seed;
    next_u32();
  }

  std::uint32_t next_u32() {
    const std::uint64_t old = state_;
    state_ = old * 6364136223846793005ULL + inc_;
    const auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
    const auto rot = static_cast<std::uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }

  // Uniform in [0, 1), 53 random bits.
  double uniform() {
    const std::uint64_t hi = next_u32() >> 5, lo = next_u32() >> 6;  // 27 + 26 bits
    return static_cast<double>((hi << 26) | lo) * (1.0 / 9007199254740992.0);
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  // Standard normal by the Box–Muller transform (one value per call; the partner is discarded so the
  // sequence does not depend on call parity).
  double normal() {
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586476925 * u2);
  }

 private:
  std::uint64_t state_;
  std::uint64_t inc_;
};

// SplitMix64 finaliser: mixes parts into a well-spread 64-bit value.
inline std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// A generator for (seed, stage, label): independent of every other triple.
inline Pcg32 derive_stream(std::uint64_t seed, std::uint64_t stage, std::uint64_t label = 0) {
  return Pcg32(mix64(seed ^ mix64(stage ^ mix64(label))), mix64(stage * 0x632be59bd9b4e019ULL + label));
}

}  // namespace siv
