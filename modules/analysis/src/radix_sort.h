#pragma once
// Stable parallel LSD radix sort of 64-bit words by a bit range, for Morton-keyed elements.
// Stability makes the result the same for every thread count.
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#if defined(__linux__)
#include <sys/mman.h>
#endif
#include <utility>
#include <vector>

#include "dingdent/common/parallel.h"

namespace dingdent::analysis::detail {

// An allocator whose resize() leaves new elements of trivial types uninitialised: the
// analysis's big buffers are written in full right after they are made.
template <class T>
struct NoInitAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = NoInitAllocator<U>;
  };
  using value_type = T;
  NoInitAllocator() = default;
  template <class U>
  NoInitAllocator(const NoInitAllocator<U>&) noexcept {}

  // Big buffers (>= 4 MiB) are 2 MiB-aligned and offered transparent huge pages: a first
  // touch then costs one page fault per 2 MiB instead of per 4 KiB.
  static constexpr std::size_t kHuge = std::size_t{2} << 20;
  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < 2 * kHuge) return std::allocator<T>::allocate(n);
    const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
    void* p = std::aligned_alloc(kHuge, rounded);
    if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, rounded, MADV_HUGEPAGE);
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < 2 * kHuge) {
      std::allocator<T>::deallocate(p, n);
    } else {
      std::free(p);
    }
  }
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};
template <class T>
using Buffer = std::vector<T, NoInitAllocator<T>>;

// Sorts `a` by bits [lo, hi) of each word, stably; `tmp` is scratch (resized to a.size()).
void radixSortBits(Buffer<std::uint64_t>& a, Buffer<std::uint64_t>& tmp, int lo, int hi,
                   const ParallelLoops& par);

}  // namespace dingdent::analysis::detail
