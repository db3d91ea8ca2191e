#pragma once
// Parallel loops for the surface module: oneTBB when available (work stealing: on a busy
// machine a descheduled thread does not hold the others at a barrier, which OpenMP regions
// do), OpenMP otherwise. Loop bodies are independent, so results never depend on the thread
// count. Internal to the module.
#include <cstdint>
#include <memory>

#ifdef DINGDENT_HAVE_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif
#ifdef _OPENMP
#include <omp.h>
#endif

namespace dingdent::surface::detail {

class Parallel {
public:
  // threads 0: all cores.
  explicit Parallel(unsigned threads) {
#ifdef _OPENMP
    threads_ = threads == 0 ? omp_get_max_threads() : static_cast<int>(threads);
#else
    threads_ = threads == 0 ? 1 : static_cast<int>(threads);
#endif
#ifdef DINGDENT_HAVE_TBB
    if (threads_ > 1) arena_ = std::make_unique<tbb::task_arena>(threads_);
#endif
  }
  int threads() const { return threads_; }

  // f(i) for i in [0, n), in chunks of `grain`; serial when n < 2 grain or one thread.
  template <class F>
  void forEach(std::int64_t n, std::int64_t grain, F&& f) const {
    if (grain < 1) grain = 1;
    if (threads_ <= 1 || n < 2 * grain) {
      for (std::int64_t i = 0; i < n; ++i) f(i);
      return;
    }
#ifdef DINGDENT_HAVE_TBB
    arena_->execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, n, static_cast<std::size_t>(grain)),
                        [&](const tbb::blocked_range<std::int64_t>& r) {
                          for (std::int64_t i = r.begin(); i != r.end(); ++i) f(i);
                        });
    });
#else
#pragma omp parallel for num_threads(threads_) schedule(dynamic, grain)
    for (std::int64_t i = 0; i < n; ++i) f(i);
#endif
  }

private:
  int threads_ = 1;
#ifdef DINGDENT_HAVE_TBB
  std::unique_ptr<tbb::task_arena> arena_;
#endif
};

}  // namespace dingdent::surface::detail
