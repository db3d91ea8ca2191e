// dingdent/common/parallel.h: the thread-count rule and loops that keep to it.
#include <gtest/gtest.h>

#include <sched.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <mutex>
#include <random>
#include <set>
#include <thread>
#include <vector>

#include "dingdent/common/parallel.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace {

// Restores the process-wide count and OMP_NUM_THREADS after each test.
class ThreadCountRule : public ::testing::Test {
protected:
  void SetUp() override {
    if (const char* v = std::getenv("OMP_NUM_THREADS")) saved_ = v, had_ = true;
    ::unsetenv("OMP_NUM_THREADS");
  }
  void TearDown() override {
    dingdent::setThreadCount(0);
    if (had_) ::setenv("OMP_NUM_THREADS", saved_.c_str(), 1);
    else ::unsetenv("OMP_NUM_THREADS");
  }
  std::string saved_;
  bool had_ = false;
};

int affinityCores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  EXPECT_EQ(sched_getaffinity(0, sizeof set, &set), 0);
  return CPU_COUNT(&set);
}

// The threads that ran a loop of `pieces` pieces, each slow enough (1 ms) for idle workers to
// take some; every index is checked to be visited once.
std::set<std::thread::id> threadsThatRan(const dingdent::ParallelLoops& loops, int pieces) {
  std::mutex m;
  std::set<std::thread::id> ids;
  std::vector<std::atomic<int>> visits(static_cast<std::size_t>(pieces) * 4);
  loops.forEach(visits.size(), 4, [&](std::size_t i) {
    visits[i].fetch_add(1);
    if (i % 4 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::lock_guard<std::mutex> lock(m);
    ids.insert(std::this_thread::get_id());
  });
  for (std::size_t i = 0; i < visits.size(); ++i) EXPECT_EQ(visits[i].load(), 1) << "index " << i;
  return ids;
}

}  // namespace

TEST_F(ThreadCountRule, RequestedThenProcessWideThenEnvironmentThenCores) {
  EXPECT_EQ(dingdent::threadCount(), affinityCores()) << "nothing set: the cores this process may use";
  ::setenv("OMP_NUM_THREADS", "3", 1);
  EXPECT_EQ(dingdent::threadCount(), 3);
  ::setenv("OMP_NUM_THREADS", "5,2", 1);
  EXPECT_EQ(dingdent::threadCount(), 5) << "OpenMP's outermost level: the first of the list";
  ::setenv("OMP_NUM_THREADS", "zero", 1);
  EXPECT_EQ(dingdent::threadCount(), affinityCores()) << "not a positive integer: ignored";
  ::setenv("OMP_NUM_THREADS", "3", 1);
  dingdent::setThreadCount(7);
  EXPECT_EQ(dingdent::threadCount(), 7) << "--threads wins over the environment";
  EXPECT_EQ(dingdent::threadCount(2), 2) << "a class's own count wins over both";
  EXPECT_EQ(dingdent::ParallelLoops().threads(), 7);
  EXPECT_EQ(dingdent::ParallelLoops(1).threads(), 1);
#ifdef _OPENMP
  EXPECT_EQ(omp_get_max_threads(), 7) << "plain OpenMP regions keep to --threads too";
#endif
}

TEST_F(ThreadCountRule, OneThreadRunsEverythingOnTheCaller) {
  dingdent::setThreadCount(1);
  const dingdent::ParallelLoops loops;
  const auto ids = threadsThatRan(loops, 64);
  ASSERT_EQ(ids.size(), 1u);
  EXPECT_EQ(*ids.begin(), std::this_thread::get_id());
}

TEST_F(ThreadCountRule, TwoThreadsUseTwoAndNoMore) {
  const dingdent::ParallelLoops loops(2);
  ASSERT_EQ(loops.threads(), 2);
  const auto ids = threadsThatRan(loops, 400);
  EXPECT_EQ(ids.size(), 2u) << "400 pieces of 1 ms: the second thread takes some, a third never exists";
}

TEST(ParallelLoops, RangesCoverEachIndexOnceWhateverTheGrain) {
  const dingdent::ParallelLoops loops(3);
  for (std::int64_t n : {0, 1, 5, 4096, 10007})
    for (std::int64_t grain : {0, 1, 7, 5000}) {
      std::vector<std::atomic<int>> visits(static_cast<std::size_t>(n));
      loops.forRange(n, grain, [&](std::int64_t b, std::int64_t e) {
        EXPECT_LT(b, e);
        for (std::int64_t i = b; i < e; ++i) visits[static_cast<std::size_t>(i)].fetch_add(1);
      });
      for (std::int64_t i = 0; i < n; ++i)
        ASSERT_EQ(visits[static_cast<std::size_t>(i)].load(), 1) << "n " << n << " grain " << grain << " index " << i;
    }
}

// A sort's comparisons, by thread: the sort keeps to the loops' count (a TBB parallel_sort in
// the default arena would use every core, whatever --threads said).
std::set<std::thread::id> threadsThatSorted(const dingdent::ParallelLoops& loops, std::vector<std::uint64_t>& v) {
  std::mutex m;
  std::set<std::thread::id> ids;
  std::atomic<std::size_t> calls{0};
  loops.sort(v.begin(), v.end(), [&](std::uint64_t a, std::uint64_t b) {
    if (++calls % 64 == 0) {  // often enough to see every thread, rarely enough to stay a sort
      std::lock_guard<std::mutex> lock(m);
      ids.insert(std::this_thread::get_id());
    }
    return a < b;
  });
  return ids;
}

TEST_F(ThreadCountRule, SortsKeepToTheThreadCount) {
  std::mt19937_64 rng(5);
  std::vector<std::uint64_t> data(300000);
  for (auto& x : data) x = rng() % 50000;  // with ties
  std::vector<std::uint64_t> expected = data;
  std::sort(expected.begin(), expected.end());

  dingdent::setThreadCount(1);
  std::vector<std::uint64_t> v = data;
  auto ids = threadsThatSorted(dingdent::ParallelLoops(), v);
  EXPECT_EQ(v, expected);
  ASSERT_EQ(ids.size(), 1u) << "--threads 1: the caller sorts alone";
  EXPECT_EQ(*ids.begin(), std::this_thread::get_id());

  for (int threads : {2, 3, 8}) {
    v = data;
    ids = threadsThatSorted(dingdent::ParallelLoops(threads), v);
    EXPECT_EQ(v, expected) << threads << " threads";
    EXPECT_LE(ids.size(), static_cast<std::size_t>(threads));
  }
  for (std::size_t n : {0u, 1u, 5u, 8191u, 8192u, 40001u}) {
    std::vector<std::uint64_t> small(data.begin(), data.begin() + n), sorted = small;
    std::sort(sorted.begin(), sorted.end());
    dingdent::ParallelLoops(3).sort(small.begin(), small.end());
    EXPECT_EQ(small, sorted) << n << " items";
  }
}
