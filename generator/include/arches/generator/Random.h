// Portable seeded randomness: std::mt19937_64's output sequence is fixed by the standard, and
// doubles are built here from 53 bits (std distributions are implementation-defined).
#pragma once

#include <cstdint>
#include <random>

namespace arches::generator {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1), exactly 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  std::uint64_t bits() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

// Independent seeds for the parts of one run (base, drops, nudges) from the run's seed.
std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream);

}  // namespace arches::generator
