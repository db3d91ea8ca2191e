#pragma once
// Stable parallel LSD radix sort of 64-bit words by a bit range, for Morton-keyed elements.
// Stability makes the result the same for every thread count.
#include <cstdint>
#include <memory>
#include <new>
#include <utility>
#include <vector>

#include "parallel.h"

namespace dingdent::analysis::detail {

// An allocator whose resize() leaves new elements of trivial types uninitialised: the
// analysis's big buffers are written in full right after they are made.
template <class T>
struct NoInitAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = NoInitAllocator<U>;
  };
  NoInitAllocator() = default;
  template <class U>
  NoInitAllocator(const NoInitAllocator<U>&) noexcept {}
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
                   const Parallel& par);

}  // namespace dingdent::analysis::detail
