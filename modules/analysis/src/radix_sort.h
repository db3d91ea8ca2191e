#pragma once
// Stable parallel LSD radix sort of 64-bit words by a bit range, for Morton-keyed elements.
// Stability makes the result the same for every thread count.
#include <cstdint>
#include <vector>

namespace dingdent::analysis::detail {

// Sorts `a` by bits [lo, hi) of each word, stably; `tmp` is scratch (resized to a.size()).
void radixSortBits(std::vector<std::uint64_t>& a, std::vector<std::uint64_t>& tmp, int lo, int hi,
                   int threads);

}  // namespace dingdent::analysis::detail
