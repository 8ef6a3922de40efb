// Portable seeded randomness for every part (the generator's stages, the analyzer's sampled axis): xoshiro256**
// (Blackman & Vigna), whose output is defined bit for bit by its few lines below, seeded through SplitMix64; doubles
// are built here from 53 bits (the std distributions are implementation-defined). Not std::mt19937_64: the Monte Carlo
// compression draws four numbers per trial, and the Mersenne Twister's state refresh is costly at that rate
// (docs/shaking.md, "Cost").
#pragma once

#include <array>
#include <cstddef>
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
// A Random whose numbers are drawn ahead of their use, so a caller can peek at the next ones (the
// Monte Carlo compression reads the spheres of its coming trials to start loading their data). The
// numbers come out in the generator's order, and state() is the generator as if it had drawn only
// the numbers taken so far, so using one changes no result.
class RandomAhead {
 public:
  static constexpr std::size_t kChunk = 64;  // drawn at a time; peek() reaches below one chunk ahead

  explicit RandomAhead(const Random& random) : generator_(random) { refill(); }

  double uniform() {
    if (drawn_ - taken_ < kChunk) refill();
    return toUniform(ring_[taken_++ % kRing]);
  }
  // The number uniform() gives `ahead` calls from now (ahead < kChunk), without taking it.
  double peek(std::size_t ahead) {
    if (drawn_ - taken_ <= ahead) refill();
    return toUniform(ring_[(taken_ + ahead) % kRing]);
  }
  std::uint64_t taken() const { return taken_; }  // numbers taken since construction
  // The generator as if it had drawn only the taken numbers.
  Random state() const {
    const std::uint64_t chunk = taken_ / kChunk;
    Random r = chunk_start_[chunk % 2];
    for (std::uint64_t i = chunk * kChunk; i < taken_; ++i) r.bits();
    return r;
  }

 private:
  static constexpr std::size_t kRing = 2 * kChunk;
  static double toUniform(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }
  // Called only when fewer than a chunk are left, so the chunk overwritten was all taken, and the
  // two chunks kept (and their start states) cover every number not yet taken.
  void refill() {
    chunk_start_[(drawn_ / kChunk) % 2] = generator_;
    for (std::size_t i = 0; i < kChunk; ++i) ring_[(drawn_ + i) % kRing] = generator_.bits();
    drawn_ += kChunk;
  }

  Random generator_;
  std::array<Random, 2> chunk_start_{generator_, generator_};
  std::array<std::uint64_t, kRing> ring_{};
  std::uint64_t drawn_ = 0, taken_ = 0;
};

std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream);

}  // namespace arches
