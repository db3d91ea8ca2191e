// A scan much denser than the analysis needs (spacing below half the voxel leaf) has its
// outliers judged on the leaf grid's centroids: the stage says so, the far strays still go,
// and filters.voxel_grid at the same leaf passes the centroids on unchanged. A scan at the
// leaf's spacing is judged point by point, as before.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <random>
#include <sstream>

#include "cli_fixture.h"
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "dingdent/io/scan_reader.h"

using namespace dingdent;
using namespace dingdent::test;
namespace fs = std::filesystem;

namespace {

// A noisy 25 x 25 mm plane at `spacing` mm, and 5 stray points 8 mm above it.
std::string planeWithStrays(float spacing) {
  std::mt19937 rng(11);
  std::normal_distribution<float> noise(0.0f, 0.01f);
  std::ostringstream os;
  const int n = static_cast<int>(25.0f / spacing);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) os << i * spacing << ' ' << j * spacing << ' ' << noise(rng) << '\n';
  for (int k = 0; k < 5; ++k) os << 4 + 4 * k << ' ' << 12 << ' ' << 8 << '\n';
  return os.str();
}

const char* kChain = R"(
name: outliers and voxels
pipeline:
  - type: filters.statistical_outlier
  - type: filters.voxel_grid
  - type: writers.ply
    filename: filtered.ply
)";

nlohmann::json runChain(const TempDir& dir, float spacing) {
  writeTextFile(dir / "scan.xyz", planeWithStrays(spacing));
  writeTextFile(dir / "chain.yaml", kChain);
  const auto r = runDingdent("-q run " + quote(dir / "scan.xyz") + " --config " + quote(dir / "chain.yaml") + " --output " +
                             quote(dir / "out") + " --min-size 5 --viewpoint 12,12,300 --no-html");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(readTextFile(dir / "out" / "report.json"));
}

TEST(DenseScan, OutliersAreJudgedOnTheLeafCentroids) {
  TempDir dir;
  const auto report = runChain(dir, 0.1f);  // 62 500 points, 25 per 0.5 mm leaf
  const auto& outliers = report["stages"][0];
  ASSERT_TRUE(outliers.contains("thinned_points")) << outliers.dump();
  EXPECT_DOUBLE_EQ(outliers["thinned_leaf_mm"].get<double>(), 0.5);  // --min-size / 10
  const auto thinned = outliers["thinned_points"].get<std::size_t>();
  EXPECT_GT(thinned, 2000u);
  EXPECT_LT(thinned, 62500u / 10) << "one point per leaf, not per scan point";
  EXPECT_GE(outliers["removed"].get<int>(), 5) << "each stray is a leaf of its own, far from the rest";
  const auto& voxels = report["stages"][1];
  EXPECT_EQ(voxels["in"], voxels["out"]) << "the voxel grid found one point per leaf";
  const io::Scan filtered = io::readScan((dir / "out" / "filtered.ply").string());
  for (const auto& p : *filtered.cloud) ASSERT_LT(p.z, 1.0f) << "a stray point survived";
}

TEST(DenseScan, AScanAtTheLeafsSpacingIsJudgedPointByPoint) {
  TempDir dir;
  const auto report = runChain(dir, 0.5f);
  const auto& outliers = report["stages"][0];
  EXPECT_FALSE(outliers.contains("thinned_points")) << outliers.dump();
  EXPECT_GE(outliers["removed"].get<int>(), 5);
  EXPECT_EQ(outliers["in"], "2505 points");
}

}  // namespace
