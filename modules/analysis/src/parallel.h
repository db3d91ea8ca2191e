#pragma once
// Parallel loops for the analysis: oneTBB when the build found it, else OpenMP, else serial.
// TBB is preferred because its loops finish as soon as the work is done: on a machine shared
// with other jobs an OpenMP region also waits for every thread of its team to be scheduled
// once, which costs milliseconds per region. Every loop here writes disjoint outputs, so
// results never depend on how the range is split.
#include <algorithm>
#include <cstddef>
#include <memory>

#if defined(DINGDENT_HAVE_TBB)
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#elif defined(_OPENMP)
#include <omp.h>
#endif

namespace dingdent::analysis::detail {

class Parallel {
public:
  // threads <= 0: every core.
  explicit Parallel(int threads) {
#if defined(DINGDENT_HAVE_TBB)
    threads_ = threads > 0 ? threads : tbb::this_task_arena::max_concurrency();
    if (threads_ > 1) arena_ = std::make_unique<tbb::task_arena>(threads_);
#elif defined(_OPENMP)
    threads_ = threads > 0 ? threads : omp_get_max_threads();
#else
    threads_ = 1;
#endif
    threads_ = std::max(1, threads_);
  }
  int threads() const { return threads_; }

  // f(begin, end) over [0, n), in pieces of about `grain` items.
  template <class F>
  void forRange(std::size_t n, std::size_t grain, const F& f) const {
    if (n == 0) return;
    grain = std::max<std::size_t>(1, grain);
    if (threads_ <= 1 || n <= grain) {
      f(std::size_t{0}, n);
      return;
    }
#if defined(DINGDENT_HAVE_TBB)
    arena_->execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                        [&](const tbb::blocked_range<std::size_t>& r) { f(r.begin(), r.end()); });
    });
#elif defined(_OPENMP)
    const std::ptrdiff_t pieces = static_cast<std::ptrdiff_t>((n + grain - 1) / grain);
#pragma omp parallel for num_threads(threads_) schedule(dynamic, 1)
    for (std::ptrdiff_t c = 0; c < pieces; ++c)
      f(static_cast<std::size_t>(c) * grain, std::min(n, static_cast<std::size_t>(c + 1) * grain));
#else
    f(std::size_t{0}, n);
#endif
  }

  // f(i) for each i in [0, n).
  template <class F>
  void forEach(std::size_t n, std::size_t grain, const F& f) const {
    forRange(n, grain, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) f(i);
    });
  }

private:
  int threads_ = 1;
#if defined(DINGDENT_HAVE_TBB)
  std::unique_ptr<tbb::task_arena> arena_;
#endif
};

}  // namespace dingdent::analysis::detail
