// The seeded stream every stored run is reproduced from: its values must never change between
// builds or platforms (a changed stream silently makes every published seed a new run).
#include <cstdint>
#include <set>

#include <gtest/gtest.h>

#include "arches/core/Random.h"

using namespace arches;

namespace {
// From an independent implementation of the published algorithms (SplitMix64 seeding of
// seed + γ(i + 1), γ = 0x9E3779B97F4A7C15, then xoshiro256**), evaluated outside this code base.
constexpr std::uint64_t kPinnedFirst = 0xb3f2af6d0fc710c5ull;
constexpr std::uint64_t kPinnedSecond = 0x853b559647364ceaull;
constexpr std::uint64_t kPinnedDerived = 0xa534a6a6b7fd0b63ull;  // deriveSeed(1, 16)
}  // namespace

TEST(Random, SameSeedSameStreamAndUniformInTheUnitInterval) {
  Random a(42), b(42), c(43);
  int differ = 0;
  for (int i = 0; i < 10000; ++i) {
    const double x = a.uniform();
    ASSERT_EQ(x, b.uniform());
    ASSERT_GE(x, 0.0);
    ASSERT_LT(x, 1.0);
    differ += x != c.uniform();
  }
  EXPECT_GT(differ, 9990);
}

TEST(Random, DerivedSeedsAreDistinctPerStream) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t seed : {0ull, 1ull, 2ull})
    for (std::uint64_t stream = 0; stream < 64; ++stream) seen.insert(deriveSeed(seed, stream));
  EXPECT_EQ(seen.size(), 3u * 64u);
}

TEST(Random, StreamIsPinnedBitForBit) {
  Random r(1);
  EXPECT_EQ(r.bits(), kPinnedFirst);
  EXPECT_EQ(r.bits(), kPinnedSecond);
  EXPECT_EQ(deriveSeed(1, 16), kPinnedDerived);
}
