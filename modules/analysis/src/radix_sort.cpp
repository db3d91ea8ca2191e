#include "radix_sort.h"

#include <algorithm>
#include <utility>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace dingdent::analysis::detail {

namespace {
int threadId() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}
int teamSize() {
#ifdef _OPENMP
  return omp_get_num_threads();
#else
  return 1;
#endif
}
}  // namespace

void radixSortBits(std::vector<std::uint64_t>& a, std::vector<std::uint64_t>& tmp, int lo, int hi,
                   int threads) {
  const std::size_t n = a.size();
  const int bits = hi - lo;
  if (bits <= 0 || n < 2) return;
  tmp.resize(n);
  const int passes = (bits + 10) / 11;
  const int digit = (bits + passes - 1) / passes;
  const std::size_t buckets = std::size_t{1} << digit;
  const int team = n < (1u << 16) ? 1 : std::max(1, threads);
  std::vector<std::size_t> hist(static_cast<std::size_t>(team) * buckets);

  for (int p = 0; p < passes; ++p) {
    const int shift = lo + p * digit;
    const int width = std::min(digit, hi - shift);
    const std::uint64_t mask = (std::uint64_t{1} << width) - 1;
    bool skip = false;
    std::fill(hist.begin(), hist.end(), 0);
#pragma omp parallel num_threads(team)
    {
      const int t = threadId(), nt = teamSize();
      const std::size_t b = n * t / nt, e = n * (t + 1) / nt;
      std::size_t* h = hist.data() + static_cast<std::size_t>(t) * buckets;
      for (std::size_t i = b; i < e; ++i) ++h[(a[i] >> shift) & mask];
#pragma omp barrier
#pragma omp single
      {
        // Offsets: bucket-major, thread-minor, so each thread's chunk keeps its order.
        std::size_t sum = 0;
        for (std::size_t k = 0; k < buckets; ++k) {
          std::size_t bucket_total = 0;
          for (int u = 0; u < nt; ++u) {
            std::size_t& c = hist[static_cast<std::size_t>(u) * buckets + k];
            bucket_total += c;
            const std::size_t count = c;
            c = sum;
            sum += count;
          }
          if (bucket_total == n) skip = true;  // every word has this digit
        }
      }
      if (!skip)
        for (std::size_t i = b; i < e; ++i) tmp[h[(a[i] >> shift) & mask]++] = a[i];
    }
    if (!skip) std::swap(a, tmp);
  }
}

}  // namespace dingdent::analysis::detail
