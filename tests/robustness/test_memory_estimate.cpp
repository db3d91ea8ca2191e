#include <gtest/gtest.h>

#include "dingdent/common/error.h"
#include "dingdent/pipeline/memory_estimate.h"

using namespace dingdent;
using namespace dingdent::pipeline;

TEST(MemoryEstimate, GrowsWithPointsAndStages) {
  const std::vector<std::string> chain = {"filters.statistical_outlier", "filters.voxel_grid", "filters.normals",
                                          "surface.ball_pivoting", "analysis.octree"};
  const auto small = estimateRunBytes(1'000'000, false, chain);
  const auto large = estimateRunBytes(20'000'000, false, chain);
  EXPECT_GT(large, small);
  // Linear in the points above the fixed part: 20x the points, a bit under 20x the bytes.
  EXPECT_LT(large, 20 * small);
  EXPECT_GT(large, 10 * small);
  const std::vector<std::string> shorter(chain.begin(), chain.begin() + 2);
  EXPECT_LT(estimateRunBytes(1'000'000, false, shorter), small);
  // Exactly the sum of its parts.
  double per_point = inputBytesPerPoint(false);
  for (const auto& t : chain) per_point += stageBytesPerPoint(t);
  EXPECT_NEAR(static_cast<double>(large - small), per_point * 19'000'000.0, 1.0);
}

TEST(MemoryEstimate, UnknownStagesArePricedConservatively) {
  EXPECT_GE(stageBytesPerPoint("custom.unknown"), stageBytesPerPoint("surface.ball_pivoting"));
  EXPECT_GT(stageBytesPerPoint("filters.normals"), 0.0);
}

TEST(MemoryEstimate, ATwentyMillionPointScanFitsTheDefaultOfA24GBMachineOrIsRefused) {
  const std::vector<std::string> chain = {"filters.statistical_outlier", "filters.voxel_grid", "filters.normals",
                                          "surface.ball_pivoting", "surface.laplacian", "analysis.octree",
                                          "segmentation.blobs", "classification.weighted", "classification.bounds",
                                          "writers.ply"};
  const auto needed = estimateRunBytes(20'000'000, false, chain);
  EXPECT_GT(needed, 5'000'000'000ull);  // not a toy number: gigabytes
  EXPECT_GT(estimateRunBytes(200'000'000, false, chain), 24'000'000'000ull);  // far too big is refused
}

TEST(MemoryEstimate, MemTotalFromProcMeminfo) {
  EXPECT_EQ(memTotalBytes("MemTotal:       24683612 kB\nMemFree:  1 kB\n"), 24683612ull * 1024);
  EXPECT_EQ(memTotalBytes("MemFree:  1 kB\nMemTotal: 2048 kB\n"), 2048ull * 1024);
  EXPECT_EQ(memTotalBytes(""), 0u);
  EXPECT_EQ(memTotalBytes("MemTotal: lots\n"), 0u);
  EXPECT_GT(defaultMaxMemoryBytes(), 0u);  // Linux: /proc/meminfo is there
}

TEST(MemoryEstimate, ParsesSizes) {
  EXPECT_EQ(parseMemorySize("16G"), 16'000'000'000ull);
  EXPECT_EQ(parseMemorySize("16GB"), 16'000'000'000ull);
  EXPECT_EQ(parseMemorySize("800m"), 800'000'000ull);
  EXPECT_EQ(parseMemorySize("0.5T"), 500'000'000'000ull);
  EXPECT_EQ(parseMemorySize("12345"), 12345ull);
  EXPECT_EQ(parseMemorySize("0"), 0ull);
  EXPECT_THROW(parseMemorySize("lots"), InputError);
  EXPECT_THROW(parseMemorySize("-1G"), InputError);
  EXPECT_THROW(parseMemorySize("5Q"), InputError);
  EXPECT_THROW(parseMemorySize(""), InputError);
  EXPECT_EQ(formatBytes(3'400'000'000ull), "3.4 GB");
}
