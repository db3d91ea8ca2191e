#include "dingdent/common/parallel.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <thread>

#include <sched.h>

#if defined(DINGDENT_HAVE_TBB)
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif
#if defined(_OPENMP)
#include <omp.h>
#endif

namespace dingdent {
namespace {

std::atomic<int> g_threads{0};

// OMP_NUM_THREADS as OpenMP reads it for the outermost level: the first number of the list.
int threadsFromEnvironment() {
  const char* text = std::getenv("OMP_NUM_THREADS");
  if (!text) return 0;
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (end == text || (*end != '\0' && *end != ',') || v <= 0 || v > 4096) return 0;
  return static_cast<int>(v);
}

// The cores this process may run on: a Slurm job or `taskset` narrows the affinity mask, and
// hardware_concurrency() would not see it.
int availableCores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) {
    const int n = CPU_COUNT(&set);
    if (n > 0) return n;
  }
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace

void setThreadCount(int threads) {
  g_threads.store(std::max(0, threads));
  // The few plain OpenMP regions (vertex adjacency, the residual fits, the classifier) and
  // PCL's *OMP classes built without a count take OpenMP's default: the same count then.
#if defined(_OPENMP)
  if (threads > 0) omp_set_num_threads(threads);
#endif
}

int threadCount(int requested) {
  if (requested > 0) return requested;
  if (const int set = g_threads.load(); set > 0) return set;
  if (const int env = threadsFromEnvironment(); env > 0) return env;
  return availableCores();
}

struct ParallelLoops::Arena {
#if defined(DINGDENT_HAVE_TBB)
  // No more than TBB's own limit (the cores): beyond it TBB warns on stderr and ignores the
  // request anyway; loops that only compute gain nothing from more threads than cores.
  explicit Arena(int threads) : arena(std::min(threads, tbb::this_task_arena::max_concurrency())) {}
  tbb::task_arena arena;
#else
  explicit Arena(int) {}
#endif
};

ParallelLoops::ParallelLoops(int threads) : threads_(threadCount(threads)) {
#if defined(DINGDENT_HAVE_TBB) || defined(_OPENMP)
  if (threads_ > 1) arena_ = std::make_unique<Arena>(threads_);
#else
  threads_ = 1;
#endif
}

ParallelLoops::~ParallelLoops() = default;

void ParallelLoops::run(std::size_t n, std::size_t grain, RangeBody body) const {
#if defined(DINGDENT_HAVE_TBB)
  arena_->arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                      [&](const tbb::blocked_range<std::size_t>& r) { body.call(body.object, r.begin(), r.end()); });
  });
#elif defined(_OPENMP)
  const std::ptrdiff_t pieces = static_cast<std::ptrdiff_t>((n + grain - 1) / grain);
#pragma omp parallel for num_threads(threads_) schedule(dynamic, 1)
  for (std::ptrdiff_t c = 0; c < pieces; ++c) {
    const std::size_t b = static_cast<std::size_t>(c) * grain;
    body.call(body.object, b, std::min(n, b + grain));
  }
#else
  body.call(body.object, 0, n);
#endif
}

}  // namespace dingdent
