#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dingdent/synth/random.h"

using dingdent::synth::Random;

TEST(Random, SameSeedSameSequenceDifferentSeedDifferent) {
  Random a(42), b(42), c(43);
  bool any_difference = false;
  for (int i = 0; i < 1000; ++i) {
    const double x = a.normal(), y = b.normal(), z = c.normal();
    EXPECT_EQ(x, y);
    any_difference = any_difference || x != z;
  }
  EXPECT_TRUE(any_difference);
}

TEST(Random, KnownFirstValuesPinThePortableDistributions) {
  // The engine is std::mt19937_64 (fully specified by the standard), the distributions are
  // ours: the 10000th output of mt19937_64 default seeded is fixed by the standard.
  std::mt19937_64 engine;
  engine.discard(9999);
  EXPECT_EQ(engine(), 9981545732273789042ull);
  Random r(5489);
  std::mt19937_64 e(5489);
  EXPECT_EQ(r.uniform(), static_cast<double>(e() >> 11) / 9007199254740992.0);
}

TEST(Random, UniformAndNormalMoments) {
  Random r(7);
  const int n = 200000;
  double su = 0, sn = 0, sn2 = 0;
  int tail = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    const double g = r.normal();
    sn += g;
    sn2 += g * g;
    if (std::abs(g) > 1.96) ++tail;
  }
  EXPECT_NEAR(su / n, 0.5, 0.003);
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  EXPECT_NEAR(std::sqrt(sn2 / n), 1.0, 0.01);
  EXPECT_NEAR(static_cast<double>(tail) / n, 0.05, 0.003);
}

TEST(Random, IndexCoversTheRangeEvenly) {
  Random r(3);
  std::vector<int> counts(7, 0);
  for (int i = 0; i < 70000; ++i) {
    const auto k = r.index(7);
    ASSERT_LT(k, 7u);
    ++counts[k];
  }
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
}

TEST(Random, ForkedStreamsDifferFromTheParentAndEachOther) {
  Random parent(11);
  Random a = parent.fork(1), b = parent.fork(2);
  int a_b = 0, a_parent = 0, b_parent = 0;
  for (int i = 0; i < 100; ++i) {
    const double x = a.uniform(), y = b.uniform(), p = parent.uniform();
    a_b += x == y;
    a_parent += x == p;
    b_parent += y == p;
  }
  EXPECT_LT(a_b, 2);
  EXPECT_LT(a_parent, 2);
  EXPECT_LT(b_parent, 2);
}

// What fork is for: a part of a scene drawn from its own fork does not shift the next part,
// however many numbers it draws.
TEST(Random, AForkDoesNotShiftWhenTheOneBeforeItDrawsMore) {
  auto second_fork_after = [](int drawn_by_first) {
    Random parent(11);
    Random first = parent.fork(1);
    for (int i = 0; i < drawn_by_first; ++i) first.uniform();
    Random second = parent.fork(2);
    return std::vector<double>{second.uniform(), second.uniform(), second.uniform()};
  };
  EXPECT_EQ(second_fork_after(5), second_fork_after(500));
}
