// The one random engine of an evolution run: xoshiro256** with Adam's own mappings.
//
// <random> distributions (uniform_real_distribution, ...) are implementation-defined, so
// the same seed gives different runs with different standard libraries. Rng maps the raw
// 64-bit output itself, which makes a seed name the same run everywhere, and its whole
// state is four 64-bit words that a checkpoint stores and restores exactly.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "adam/splitmix.hpp"

namespace adam {

/// xoshiro256** (Blackman & Vigna 2018), seeded through SplitMix64.
class Rng {
 public:
  using State = std::array<std::uint64_t, 4>;

  /// Seeds the state by running SplitMix64 from `seed` (any value, 0 included).
  explicit Rng(std::uint64_t seed = 0) { reseed(seed); }

  void reseed(std::uint64_t seed) {
    SplitMix64 gen(seed);
    for (auto& w : m_s) w = gen.next();
  }

  /// Next raw 64-bit output.
  std::uint64_t next() {
    const std::uint64_t result = rotl(m_s[1] * 5, 7) * 9;
    const std::uint64_t t = m_s[1] << 17;
    m_s[2] ^= m_s[0];
    m_s[3] ^= m_s[1];
    m_s[1] ^= m_s[2];
    m_s[0] ^= m_s[3];
    m_s[2] ^= t;
    m_s[3] = rotl(m_s[3], 45);
    return result;
  }

  /// Uniform double in [0, 1) with 53 random bits.
  double uniform01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Uniform double in [lo, hi) (lo when lo == hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  /// Uniform integer in [0, n), unbiased (rejection). Throws std::invalid_argument for n <= 0.
  int below(int n) {
    if (n <= 0) throw std::invalid_argument("Rng::below: expected n > 0, got " + std::to_string(n));
    const std::uint64_t un = static_cast<std::uint64_t>(n);
    const std::uint64_t threshold = (0 - un) % un;  // 2^64 mod n
    for (;;) {
      const std::uint64_t x = next();
      if (x >= threshold) return static_cast<int>(x % un);
    }
  }
  /// Uniform integer in [0, n) for 64-bit n > 0, unbiased (rejection).
  std::uint64_t below_u64(std::uint64_t n) {
    if (n == 0) throw std::invalid_argument("Rng::below_u64: expected n > 0, got 0");
    const std::uint64_t threshold = (0 - n) % n;
    for (;;) {
      const std::uint64_t x = next();
      if (x >= threshold) return x % n;
    }
  }
  /// True with probability p (p <= 0: never, p >= 1: always).
  bool bernoulli(double p) { return uniform01() < p; }

  const State& state() const { return m_s; }
  /// Restores a state saved with state(). Throws std::invalid_argument for the all-zero state.
  void set_state(const State& s) {
    if ((s[0] | s[1] | s[2] | s[3]) == 0) throw std::invalid_argument("Rng::set_state: the all-zero state is invalid");
    m_s = s;
  }

  friend bool operator==(const Rng& a, const Rng& b) { return a.m_s == b.m_s; }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  State m_s{};
};

}  // namespace adam
