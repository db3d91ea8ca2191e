#pragma once
// Parallel loops, and the one rule for how many threads they use. Light: no TBB or OpenMP
// header here; the loops run on oneTBB when the build found it (work stealing: on a machine
// shared with other jobs a descheduled thread does not hold the others at a barrier, which an
// OpenMP region does), else on OpenMP, else serially (src/parallel.cpp).
//
// The thread count, threadCount(requested), first match wins:
//   1. requested > 0 (a module class's setNumberOfThreads);
//   2. the process-wide count set by setThreadCount (the command line's --threads N);
//   3. OMP_NUM_THREADS, when it is a positive integer (Slurm, a batch's caller);
//   4. the cores this process may run on (its CPU affinity mask).
// With oneTBB a loop runs on at most as many threads as there are cores, whatever the count.
// Every loop run through here must write disjoint outputs, so that results never depend on
// the thread count or on how a range is split.
#include <algorithm>
#include <cstddef>
#include <functional>
#include <memory>
#include <type_traits>
#include <vector>

namespace dingdent {

// The process-wide count (rule 2); 0 clears it. Call before starting work, from one thread.
// A positive count is also OpenMP's default from then on (omp_set_num_threads), so plain
// OpenMP regions keep to the rule as well.
void setThreadCount(int threads);
// The count a loop asked for `requested` threads (<= 0: the default) runs on; at least 1.
int threadCount(int requested = 0);

class ParallelLoops {
public:
  // threads <= 0: threadCount()'s default.
  explicit ParallelLoops(int threads = 0);
  ~ParallelLoops();
  ParallelLoops(const ParallelLoops&) = delete;
  ParallelLoops& operator=(const ParallelLoops&) = delete;

  int threads() const { return threads_; }

  // f(begin, end) over [0, n), in pieces of about `grain` items; one call f(0, n) on the
  // calling thread when there is one thread or no more than one piece.
  template <class I, class G, class F>
  void forRange(I n, G grain, const F& f) const {
    static_assert(std::is_integral_v<I> && std::is_integral_v<G>, "counts are integers");
    if (n <= 0) return;
    const std::size_t count = static_cast<std::size_t>(n);
    const std::size_t piece = grain > 0 ? static_cast<std::size_t>(grain) : 1;
    auto body = [&f](std::size_t b, std::size_t e) { f(static_cast<I>(b), static_cast<I>(e)); };
    if (threads_ <= 1 || count <= piece) {
      body(0, count);
      return;
    }
    run(count, piece, RangeBody{&body, [](const void* o, std::size_t b, std::size_t e) {
                                  (*static_cast<const decltype(body)*>(o))(b, e);
                                }});
  }

  // f(i) for each i in [0, n).
  template <class I, class G, class F>
  void forEach(I n, G grain, const F& f) const {
    forRange(n, grain, [&f](I b, I e) {
      for (I i = b; i < e; ++i) f(i);
    });
  }

  // std::sort(first, last, less) on at most threads() threads (equal elements end in no
  // particular order, as with std::sort): the range is cut into one piece per thread, the
  // pieces are sorted at once and merged pairwise. Below 2 x kSortPiece items, or on one
  // thread, one std::sort on the calling thread.
  template <class It, class Less = std::less<>>
  void sort(It first, It last, Less less = Less()) const {
    const std::size_t n = static_cast<std::size_t>(last - first);
    const std::size_t pieces = std::min(static_cast<std::size_t>(threads_), n / kSortPiece);
    if (pieces <= 1) {
      std::sort(first, last, less);
      return;
    }
    std::vector<std::ptrdiff_t> at(pieces + 1);
    for (std::size_t k = 0; k <= pieces; ++k) at[k] = static_cast<std::ptrdiff_t>(n * k / pieces);
    forEach(pieces, 1, [&](std::size_t k) { std::sort(first + at[k], first + at[k + 1], less); });
    for (std::size_t width = 1; width < pieces; width *= 2)
      forEach((pieces + 2 * width - 1) / (2 * width), 1, [&](std::size_t m) {
        const std::size_t lo = 2 * m * width, mid = std::min(pieces, lo + width), hi = std::min(pieces, lo + 2 * width);
        if (mid < hi) std::inplace_merge(first + at[lo], first + at[mid], first + at[hi], less);
      });
  }
  static constexpr std::size_t kSortPiece = 4096;

private:
  // A non-owning reference to a range body: one indirect call per piece, no allocation.
  struct RangeBody {
    const void* object;
    void (*call)(const void*, std::size_t, std::size_t);
  };
  void run(std::size_t n, std::size_t grain, RangeBody body) const;

  int threads_ = 1;
  struct Arena;
  std::unique_ptr<Arena> arena_;  // the TBB arena of threads_ threads, when built with TBB
};

}  // namespace dingdent
