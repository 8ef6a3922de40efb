// The huge-page allocator must behave as std::allocator does (contents, copies, growth) and hand
// out large blocks on 2 MiB boundaries, the alignment transparent huge pages need.
#include <cstdint>
#include <numeric>

#include <gtest/gtest.h>

#include "arches/core/LargePageAllocator.h"

namespace {

using arches::kLargePageBytes;
using arches::LargePageVector;

std::uintptr_t address(const void* p) { return reinterpret_cast<std::uintptr_t>(p); }

TEST(LargePageAllocator, LargeBlocksStartOnAHugePageBoundary) {
  LargePageVector<double> big(kLargePageBytes / sizeof(double) + 3);
  EXPECT_EQ(address(big.data()) % kLargePageBytes, 0u);
  LargePageVector<double> small(100);
  EXPECT_EQ(address(small.data()) % alignof(double), 0u);
}

TEST(LargePageAllocator, HoldsWhatItIsGivenThroughGrowthAndCopies) {
  LargePageVector<std::uint64_t> v;
  // Growth crosses the 2 MiB threshold, so blocks move from operator new to aligned blocks and
  // each is given back with the call that matches how it was made (a sanitizer build checks it).
  for (std::uint64_t k = 0; k < 600000; ++k) v.push_back(k * k);
  ASSERT_EQ(v.size(), 600000u);
  const LargePageVector<std::uint64_t> copy = v;
  EXPECT_EQ(copy, v);
  EXPECT_EQ(copy[599999], 599999ull * 599999ull);
  v.resize(10);
  v.shrink_to_fit();
  EXPECT_EQ(std::accumulate(v.begin(), v.end(), std::uint64_t{0}), 285u);
}

TEST(LargePageAllocator, WithoutTheAdviceBlocksAreStillAlignedAndUsable) {
  arches::large_pages_advised = false;
  LargePageVector<float> v(kLargePageBytes, 1.5f);
  arches::large_pages_advised = true;
  EXPECT_EQ(address(v.data()) % kLargePageBytes, 0u);
  EXPECT_EQ(v.back(), 1.5f);
}

}  // namespace
