// The seeded stream every stored run is reproduced from: its values must never change between
// builds or platforms (a changed stream silently makes every published seed a new run).
#include <cstdint>
#include <set>
#include <vector>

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

TEST(RandomAhead, GivesTheGeneratorsNumbersInOrderAndPeeksTheComingOnes) {
  Random plain(7), shuffle(8);
  RandomAhead ahead(Random(7));
  std::vector<double> expected;
  for (int i = 0; i < 2000; ++i) expected.push_back(plain.uniform());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    // A peek at a random depth below one chunk sees the number a later call takes.
    const auto depth = static_cast<std::size_t>(shuffle.uniform() * (RandomAhead::kChunk - 1));
    if (i + depth < expected.size()) {
      ASSERT_EQ(ahead.peek(depth), expected[i + depth]) << "peek " << depth << " at " << i;
    }
    ASSERT_EQ(ahead.uniform(), expected[i]) << "number " << i;
    ASSERT_EQ(ahead.taken(), i + 1);
  }
}

TEST(RandomAhead, StateIsTheGeneratorAfterTheNumbersTaken) {
  // Across chunk boundaries, where the drawn-ahead numbers must be wound back.
  for (std::size_t taken : {0, 1, 2, 63, 64, 65, 127, 128, 129, 1000}) {
    Random plain(11);
    RandomAhead ahead(plain);
    for (std::size_t i = 0; i < taken; ++i) {
      ahead.peek(RandomAhead::kChunk - 1);  // draws as far ahead as a caller can
      ahead.uniform();
      plain.uniform();
    }
    Random wound = ahead.state();
    for (int k = 0; k < 5; ++k) ASSERT_EQ(wound.bits(), plain.bits()) << "after " << taken << " numbers";
  }
}
