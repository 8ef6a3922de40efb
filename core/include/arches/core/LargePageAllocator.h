// An allocator for the big arrays that random accesses hop across (the compression's neighbour
// lists and positions): blocks of 2 MiB and more are aligned to 2 MiB and offered to the kernel
// for transparent huge pages, so one TLB entry covers 512 times the memory it does with 4 KiB
// pages. Smaller blocks come from operator new. Contents and behaviour are those of std::allocator.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <limits>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace arches {

inline constexpr std::size_t kLargePageBytes = std::size_t{2} << 20;
// Whether large blocks are offered for huge pages (a switch for benchmarks; on by default).
inline bool large_pages_advised = true;

template <class T>
struct LargePageAllocator {
  using value_type = T;

  LargePageAllocator() noexcept = default;
  template <class U>
  LargePageAllocator(const LargePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    // No block may exceed the largest object size, with room to round it up to whole pages.
    constexpr auto kMaxBytes = static_cast<std::size_t>(std::numeric_limits<std::ptrdiff_t>::max()) - kLargePageBytes;
    if (n > kMaxBytes / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kLargePageBytes) return static_cast<T*>(::operator new(bytes));
    const std::size_t rounded = (bytes + kLargePageBytes - 1) / kLargePageBytes * kLargePageBytes;
    void* p = std::aligned_alloc(kLargePageBytes, rounded);
    if (!p) throw std::bad_alloc();
#if defined(MADV_HUGEPAGE)
    // Advice only: where huge pages are off or unavailable the block stays in small pages.
    if (large_pages_advised) ::madvise(p, rounded, MADV_HUGEPAGE);
#endif
    return static_cast<T*>(p);
  }

  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kLargePageBytes)
      ::operator delete(p);
    else
      std::free(p);
  }

  template <class U>
  bool operator==(const LargePageAllocator<U>&) const noexcept {
    return true;
  }
};

// A vector whose storage, once 2 MiB or more, may sit in huge pages.
template <class T>
using LargePageVector = std::vector<T, LargePageAllocator<T>>;

}  // namespace arches
