// Deterministic random numbers for the genetic algorithm.
//
// Why not <random>: the standard engines are portable but the distributions
// (uniform_int_distribution, bernoulli_distribution, ...) are implementation-defined, so a run
// would give different results with libstdc++ and libc++. Every draw here is specified to the
// bit: xoshiro256** (Blackman & Vigna 2018) seeded through splitmix64, uniform integers by
// rejection, uniform doubles from the top 53 bits.
//
// Streams: a run never stores RNG state. Each generation draws from its own stream derived from
// (seed, generation), so a resumed run regenerates exactly the numbers it would have drawn.
//
// Must never: read the clock, the host or any global state.
#pragma once

#include <array>
#include <cstdint>

namespace longjump {

/// One step of splitmix64: used to expand a 64-bit seed into a full xoshiro state.
constexpr std::uint64_t splitmix64(std::uint64_t& state) {
  state += 0x9e3779b97f4a7c15ULL;
  std::uint64_t z = state;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

class Rng {
 public:
  /// A stream identified by (seed, stream). Distinct streams are statistically independent.
  Rng(std::uint64_t seed, std::uint64_t stream) {
    std::uint64_t sm = seed ^ (0xd1b54a32d192ed03ULL * (stream + 1));
    for (auto& word : s_) word = splitmix64(sm);
  }

  /// Next raw 64-bit output of xoshiro256**.
  std::uint64_t next_u64() {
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
  double uniform01() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

  /// Uniform integer in [0, bound), bound > 0, without modulo bias (rejection sampling).
  std::uint64_t below(std::uint64_t bound) {
    const std::uint64_t threshold = (0 - bound) % bound;  // 2^64 mod bound
    for (;;) {
      const std::uint64_t r = next_u64();
      if (r >= threshold) return r % bound;
    }
  }

  /// True with probability p (p <= 0 never, p >= 1 always).
  bool bernoulli(double p) { return uniform01() < p; }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::array<std::uint64_t, 4> s_{};
};

}  // namespace longjump
