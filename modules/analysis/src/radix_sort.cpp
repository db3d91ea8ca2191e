#include "radix_sort.h"

#include <algorithm>
#include <utility>

namespace dingdent::analysis::detail {

// Fixed chunks (not one per thread): a thread that the OS parks on a busy machine holds up
// only its current chunk, others take the rest; and the chunking never depends on the
// thread count.
void radixSortBits(Buffer<std::uint64_t>& a, Buffer<std::uint64_t>& tmp, int lo, int hi,
                   const ParallelLoops& par) {
  const std::size_t n = a.size();
  const int bits = hi - lo;
  if (bits <= 0 || n < 2) return;
  tmp.resize(n);
  const int passes = (bits + 11) / 12;
  const int digit = (bits + passes - 1) / passes;
  const std::size_t buckets = std::size_t{1} << digit;
  const std::size_t chunks = std::clamp<std::size_t>(n / 65536, 1, 32);
  // hist[(pass * chunks + chunk) * buckets + bucket]
  std::vector<std::size_t> hist(static_cast<std::size_t>(passes) * chunks * buckets, 0);
  auto chunkBegin = [&](std::size_t c) { return n * c / chunks; };
  const std::uint64_t mask = (std::uint64_t{1} << digit) - 1;

  for (int p = 0; p < passes; ++p) {
    const int shift = lo + p * digit;
    std::size_t* hp = hist.data() + static_cast<std::size_t>(p) * chunks * buckets;
    // Per-chunk counts of this digit, on the array as the previous pass left it.
    par.forEach(chunks, 1, [&](std::size_t c) {
      std::size_t* h = hp + c * buckets;
      for (std::size_t i = chunkBegin(c), e = chunkBegin(c + 1); i < e; ++i) ++h[(a[i] >> shift) & mask];
    });
    // Offsets, bucket-major and chunk-minor, so that every chunk keeps its order (stable).
    bool skip = false;
    std::size_t sum = 0;
    for (std::size_t k = 0; k < buckets; ++k) {
      const std::size_t start = sum;
      for (std::size_t c = 0; c < chunks; ++c) {
        std::size_t& slot = hp[c * buckets + k];
        const std::size_t count = slot;
        slot = sum;
        sum += count;
      }
      if (sum - start == n) skip = true;  // every word has this digit: nothing to move
    }
    if (skip) continue;
    par.forEach(chunks, 1, [&](std::size_t c) {
      std::size_t* h = hp + c * buckets;
      for (std::size_t i = chunkBegin(c), e = chunkBegin(c + 1); i < e; ++i) tmp[h[(a[i] >> shift) & mask]++] = a[i];
    });
    std::swap(a, tmp);
  }
}

}  // namespace dingdent::analysis::detail
