// SplitMix64 (Steele, Lea and Flood 2014), the one definition every part of Adam uses: the
// protocol's trial seeds (src/sim), the seeding of the GA's xoshiro256** (optim/include/adam/rng.hpp) and
// the random robots of tests and benchmarks (geometry). Small, fast and the same on every
// platform, unlike <random>'s distributions.
#pragma once

#include <cstdint>

namespace adam {

/// SplitMix64's increment, the golden ratio's 64-bit fraction.
inline constexpr std::uint64_t kSplitMixGamma = 0x9E3779B97F4A7C15ull;

/// One SplitMix64 output: x advanced by the increment, then mixed. A good 64-bit hash of x.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += kSplitMixGamma;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// The top 53 bits of `bits` as a double in [0, 1).
constexpr double unit_interval(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

/// The SplitMix64 generator: the sequence splitmix64(seed), splitmix64(seed + gamma), ...
struct SplitMix64 {
  std::uint64_t state;
  explicit constexpr SplitMix64(std::uint64_t seed) : state(seed) {}
  constexpr std::uint64_t next() {
    const std::uint64_t s = state;
    state += kSplitMixGamma;
    return splitmix64(s);
  }
  /// Uniform integer in [0, n), n > 0 (the modulo bias is irrelevant for Adam's small n).
  int below(int n) { return static_cast<int>(next() % static_cast<std::uint64_t>(n)); }
  /// Uniform real in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit_interval(next()); }
};

}  // namespace adam
