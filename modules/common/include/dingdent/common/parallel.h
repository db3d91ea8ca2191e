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
#include <cstddef>
#include <memory>
#include <type_traits>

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
