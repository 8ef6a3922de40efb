// Portable seeded randomness for every part (the generator's stages, the analyzer's sampled axis): xoshiro256**
// (Blackman & Vigna), whose output is defined bit for bit by its few lines below, seeded through SplitMix64; doubles
// are built here from 53 bits (the std distributions are implementation-defined). Not std::mt19937_64: the Monte Carlo
// compression draws four numbers per trial, and the Mersenne Twister's state refresh is costly at that rate
// (docs/shaking.md, "Cost").
#pragma once

#include <array>
#include <cstdint>

namespace arches {

class Random {
 public:
  explicit Random(std::uint64_t seed);
  // Uniform in [0, 1), exactly 53 random bits.
  double uniform() { return static_cast<double>(bits() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  std::uint64_t bits() {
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

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::array<std::uint64_t, 4> s_;
};

// Independent seeds for the parts of one run (base, drops, nudges) from the run's seed.
std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream);

}  // namespace arches
