#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <tuple>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <random>

#include "cloud_factory.h"
#include "dingdent/filters/cloud_filters.h"
#include "dingdent/filters/point_spacing.h"

using namespace dingdent;

namespace {
// Appends `count` points 3-20 mm above or below the plane at random positions over it.
std::size_t addOutliers(Cloud& cloud, int count, float extent, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> pos(0.0f, extent), off(3.0f, 20.0f);
  std::bernoulli_distribution sign(0.5);
  for (int i = 0; i < count; ++i) {
    pcl::PointNormal p;
    p.x = pos(rng); p.y = pos(rng); p.z = sign(rng) ? off(rng) : -off(rng);
    cloud.push_back(p);
  }
  return static_cast<std::size_t>(count);
}
bool isOutlier(const pcl::PointNormal& p) { return std::abs(p.z) > 1.0f; }
filters::SparsePatchRescue sparseRescue(double ratio, double max_incidence_deg = 90.0) {
  filters::SparsePatchRescue rescue;
  rescue.ratio = ratio;
  rescue.max_incidence_deg = max_incidence_deg;
  return rescue;
}
}  // namespace

TEST(StatisticalOutlier, DropsInjectedOutliersAndKeepsInliers) {
  auto cloud = test::makeRandomPlane(10000, 50.0f, 0.05f);
  const std::size_t inliers = cloud->size();
  addOutliers(*cloud, 100, 50.0f, 7);
  auto out = filters::statisticalOutlierRemoval(*cloud, 16, 3.0);
  std::size_t kept_inliers = 0, kept_outliers = 0;
  for (const auto& p : *out) (isOutlier(p) ? kept_outliers : kept_inliers)++;
  EXPECT_GE(kept_inliers, static_cast<std::size_t>(0.99 * inliers));
  EXPECT_LE(kept_outliers, 5u) << "most injected outliers must go";
  EXPECT_EQ(cloud->size(), inliers + 100) << "the input is never modified";
}

// A 100 x 100 mm plane at 0.5 mm with a 15 mm disc where the scanner kept a third of the points
// (a dark or glossy spot), and 8 stray points 3-20 mm off it.
struct SparsePatchScan {
  CloudPtr cloud = std::make_shared<Cloud>();
  std::size_t patch_points = 0;
  static bool inPatch(const pcl::PointNormal& p) { return std::hypot(p.x - 50.0f, p.y - 50.0f) < 15.0f; }
  SparsePatchScan() {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> jitter(-0.1f, 0.1f), keep(0.0f, 1.0f);
    for (int j = 0; j < 200; ++j)
      for (int i = 0; i < 200; ++i) {
        pcl::PointNormal p;
        p.x = 0.5f * i + jitter(rng);
        p.y = 0.5f * j + jitter(rng);
        p.z = 0.0f;
        if (inPatch(p) && keep(rng) > 0.33f) continue;
        patch_points += inPatch(p) ? 1 : 0;
        cloud->push_back(p);
      }
    addOutliers(*cloud, 8, 100.0f, 5);
  }
  std::size_t keptInPatch(const Cloud& out) const {
    return static_cast<std::size_t>(std::count_if(out.begin(), out.end(), [](const auto& p) { return !isOutlier(p) && inPatch(p); }));
  }
  static std::size_t keptOutliers(const Cloud& out) {
    return static_cast<std::size_t>(std::count_if(out.begin(), out.end(), isOutlier));
  }
};

TEST(StatisticalOutlier, PclsGlobalTestDropsASparselySampledPatch) {
  const SparsePatchScan scan;
  const auto out = filters::statisticalOutlierRemoval(*scan.cloud, 16, 3.0);
  EXPECT_LT(scan.keptInPatch(*out), scan.patch_points / 2) << "the behaviour local_ratio mends";
}

TEST(StatisticalOutlier, ALocalRatioKeepsTheSparsePatchAndDropsTheStrays) {
  const SparsePatchScan scan;
  const auto out = filters::statisticalOutlierRemoval(*scan.cloud, 16, 3.0, {}, sparseRescue(1.5));
  EXPECT_GE(scan.keptInPatch(*out), scan.patch_points * 98 / 100);
  EXPECT_EQ(SparsePatchScan::keptOutliers(*out), 0u);
}

TEST(StatisticalOutlier, APointOffTheSurfaceAmongSparsePointsIsNoSparsePatchsPoint) {
  // Mixed pixels at a sparse data edge, or a few stray points close together: 1 mm above the
  // patch, about a patch spacing, as far from their neighbours as those are from theirs within
  // local_ratio, but not in their plane.
  SparsePatchScan scan;
  const std::size_t before = scan.cloud->size();
  for (float x : {45.0f, 50.0f, 55.0f}) {
    pcl::PointNormal p;
    p.x = x;
    p.y = 50.0f;
    p.z = 1.0f;
    scan.cloud->push_back(p);
  }
  const auto lifted = [&](const Cloud& out) {
    return std::count_if(out.begin(), out.end(), [](const auto& p) { return std::abs(p.z - 1.0f) < 1e-6f; });
  };
  ASSERT_EQ(lifted(*filters::statisticalOutlierRemoval(*scan.cloud, 16, 3.0)), 0) << "PCL's test drops them";
  const auto out = filters::statisticalOutlierRemoval(*scan.cloud, 16, 3.0, {}, sparseRescue(1.5));
  EXPECT_EQ(lifted(*out), 0);
  EXPECT_GE(scan.keptInPatch(*out), scan.patch_points * 98 / 100);
  EXPECT_EQ(scan.cloud->size(), before + 3);
}

TEST(StatisticalOutlier, ASparsePatchSeenNearGrazingIncidenceStaysDropped) {
  // The scan tilted 75 degrees about y and seen from far above: the patch is a steep wall now,
  // where a scanner samples sparsely because of the angle and is least sure of what it reads.
  const SparsePatchScan scan;
  Cloud tilted = *scan.cloud;
  const float c = std::cos(75.0f * static_cast<float>(M_PI) / 180.0f), s = std::sin(75.0f * static_cast<float>(M_PI) / 180.0f);
  for (auto& p : tilted) std::tie(p.x, p.z) = std::make_tuple(c * p.x + s * p.z, -s * p.x + c * p.z);
  const auto inTiltedPatch = [&](const Cloud& out) {
    return std::count_if(out.begin(), out.end(), [&](const auto& p) {
      const float x = c * p.x - s * p.z, z = s * p.x + c * p.z;  // back to the untilted frame
      return std::abs(z) < 1.0f && std::hypot(x - 50.0f, p.y - 50.0f) < 15.0f;
    });
  };
  filters::SparsePatchRescue head_on_only = sparseRescue(1.5, 60.0);
  head_on_only.viewpoint = Eigen::Vector3f(0.0f, 50.0f, 5000.0f);
  const auto steep = filters::statisticalOutlierRemoval(tilted, 16, 3.0, {}, head_on_only);
  EXPECT_LT(static_cast<std::size_t>(inTiltedPatch(*steep)), scan.patch_points / 2) << "75 degrees is beyond 60";
  filters::SparsePatchRescue any_angle = head_on_only;
  any_angle.max_incidence_deg = 90.0;
  const auto kept = filters::statisticalOutlierRemoval(tilted, 16, 3.0, {}, any_angle);
  EXPECT_GE(static_cast<std::size_t>(inTiltedPatch(*kept)), scan.patch_points * 98 / 100);
  // Without a viewpoint the cloud's own least principal axis is the line of sight: the tilted
  // plane is then seen head-on, and its patch is kept.
  head_on_only.viewpoint.reset();
  const auto unseen = filters::statisticalOutlierRemoval(tilted, 16, 3.0, {}, head_on_only);
  EXPECT_GE(static_cast<std::size_t>(inTiltedPatch(*unseen)), scan.patch_points * 98 / 100);
}

TEST(StatisticalOutlier, LeavesTinyCloudsAlone) {
  auto cloud = test::makeNoisyPlane(3, 1.0f, 0.0f);
  EXPECT_EQ(filters::statisticalOutlierRemoval(*cloud, 16, 1.0)->size(), cloud->size());
}

TEST(RadiusOutlier, DropsIsolatedPoints) {
  auto cloud = test::makeNoisyPlane(60, 0.5f, 0.02f);
  const std::size_t inliers = cloud->size();
  addOutliers(*cloud, 40, 30.0f, 3);
  auto out = filters::radiusOutlierRemoval(*cloud, 1.5, 4);
  std::size_t kept_outliers = 0;
  for (const auto& p : *out) kept_outliers += isOutlier(p) ? 1 : 0;
  EXPECT_EQ(kept_outliers, 0u);
  EXPECT_GE(out->size(), inliers - 4) << "corners of the grid have fewest neighbours but still enough";
}

TEST(VoxelGrid, OnePointPerLeafAndUnitNormals) {
  auto cloud = test::makeNoisyPlane(101, 0.1f, 0.0f);  // 10 x 10 mm at 0.1 mm
  auto out = filters::voxelGrid(*cloud, 1.0);
  // 10 x 10 leaves hold the grid (the last row/column at exactly 10.0 adds one more each).
  EXPECT_GE(out->size(), 100u);
  EXPECT_LE(out->size(), 121u);
  for (const auto& p : *out) EXPECT_NEAR(p.getNormalVector3fMap().norm(), 1.0f, 1e-4f);
  EXPECT_NEAR(filters::meanPointSpacing(*out), 1.0, 0.15);
}

TEST(VoxelGrid, FiltersABoxWithMoreLeavesThanPclCanIndex) {
  // 3 m x 3 m x 3 m at a 0.01 mm leaf: ~2.7e19 leaves, far beyond PCL's 32-bit index, which
  // would pass the cloud through unfiltered. Pairs of points 0.001 mm apart share a leaf.
  Cloud cloud;
  for (int i = 0; i < 200; ++i) {
    pcl::PointNormal p;
    p.x = static_cast<float>(i * 15.0); p.y = static_cast<float>((i * 37) % 3000); p.z = static_cast<float>((i * 91) % 3000);
    p.normal_x = 0; p.normal_y = 0; p.normal_z = 1;
    cloud.push_back(p);
    p.x += 0.001f;
    cloud.push_back(p);
  }
  auto out = filters::voxelGrid(cloud, 0.01);
  EXPECT_EQ(out->size(), 200u);
  // A dense patch far from the sparse points is thinned as usual: 11 x 11 points 0.002 mm
  // apart, in 3 x 3 leaves of 0.01 mm at most.
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j) {
      pcl::PointNormal p;
      p.x = 1500.0f + 0.002f * i; p.y = 1500.0f + 0.002f * j; p.z = 1500.0f;
      cloud.push_back(p);
    }
  out = filters::voxelGrid(cloud, 0.01);
  EXPECT_GE(out->size(), 201u);
  EXPECT_LE(out->size(), 209u);
}

// Strays a kilometre off a panel make the box too large for PCL's index: the result is the
// panel's own grid plus one leaf per stray, as if each had been filtered alone (the split that
// cuts the strays away first is checked for its result here; its speed is in the commit, measured).
TEST(VoxelGrid, StraysFarOffThePanelGiveThePanelsOwnGridAndALeafEach) {
  auto panel = test::makeNoisyPlane(150, 0.2f, 0.01f);
  Cloud with = *panel;
  for (float far : {1.0e6f, -7.0e5f}) {
    pcl::PointNormal p{};
    p.x = far; p.y = 3.0f; p.z = 0.3f * far;
    p.normal_z = 1.0f;
    with.push_back(p);
  }
  auto alone = filters::voxelGrid(*panel, 0.5);
  auto out = filters::voxelGrid(with, 0.5);
  ASSERT_EQ(out->size(), alone->size() + 2);
  auto key = [](const pcl::PointNormal& p) { return std::make_tuple(p.x, p.y, p.z); };
  std::vector<std::tuple<float, float, float>> a, b;
  for (const auto& p : *alone) a.push_back(key(p));
  for (const auto& p : *out)
    if (std::abs(p.x) < 1.0e4f) b.push_back(key(p));
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  EXPECT_EQ(a, b);
}

TEST(CropBox, KeepsInsideOrOutside) {
  auto cloud = test::makeNoisyPlane(10, 1.0f, 0.0f);  // x, y in 0..9
  auto inside = filters::cropBox(*cloud, {-0.5f, -0.5f, -1.0f}, {4.5f, 9.5f, 1.0f}, false);
  auto outside = filters::cropBox(*cloud, {-0.5f, -0.5f, -1.0f}, {4.5f, 9.5f, 1.0f}, true);
  EXPECT_EQ(inside->size(), 50u);
  EXPECT_EQ(outside->size(), 50u);
  for (const auto& p : *inside) EXPECT_LT(p.x, 4.5f);
}

TEST(PassThrough, KeepsRangeOfOneField) {
  auto cloud = test::makeNoisyPlane(10, 1.0f, 0.0f);
  auto out = filters::passThrough(*cloud, "y", 2.5f, 5.5f, false);
  EXPECT_EQ(out->size(), 30u);
  for (const auto& p : *out) {
    EXPECT_GT(p.y, 2.5f);
    EXPECT_LT(p.y, 5.5f);
  }
}

TEST(MovingLeastSquares, ReducesNoiseOnAPlane) {
  auto cloud = test::makeNoisyPlane(60, 0.5f, 0.1f, 11);
  auto out = filters::movingLeastSquares(*cloud, 2.0, 2, Eigen::Vector3f(0, 0, 100));
  ASSERT_GT(out->size(), cloud->size() * 9 / 10);
  auto rms = [](const Cloud& c) {
    double s = 0;
    for (const auto& p : c) s += p.z * p.z;
    return std::sqrt(s / c.size());
  };
  EXPECT_LT(rms(*out), 0.5 * rms(*cloud));
  for (const auto& p : *out)
    if (p.x > 3 && p.y > 3 && p.x < 26 && p.y < 26) {
      EXPECT_GT(p.normal_z, 0.95f) << "normals face the viewpoint above the plane";
    }
}

TEST(PointSpacing, MeasuresGridSpacing) {
  EXPECT_NEAR(filters::meanPointSpacing(*test::makeNoisyPlane(50, 0.8f, 0.0f)), 0.8, 1e-4);
  EXPECT_EQ(filters::meanPointSpacing(*test::makeNoisyPlane(1, 0.8f, 0.0f)), 0.0);
}

// A scanner's stray samples close above the surface: at 1.6 mm spacing, spikes 1.9-2.4 mm up are
// only 1.2-1.5 x as far from their neighbours as those are from theirs, and a rough strip along
// one edge (as a scan's border band) widens the spread PCL's global test compares with. The
// plane test finds every spike, and no sample of the smooth plane is taken for one.
TEST(OffNeighboursPlane, FindsSpikesCloseAboveTheSurfaceThatPclsTestKeeps) {
  std::mt19937 rng(4);
  std::normal_distribution<float> noise(0.0f, 0.03f), rough(0.0f, 1.0f);
  Cloud cloud;
  const float h = 1.6f;
  for (int j = 0; j < 50; ++j)
    for (int i = 0; i < 50; ++i) {
      pcl::PointNormal p;
      p.x = i * h;
      p.y = j * h;
      p.z = i < 5 ? rough(rng) : noise(rng);
      cloud.push_back(p);
    }
  std::vector<int> spikes;
  for (int k = 0; k < 6; ++k) {
    const int at = (10 + 6 * k) * 50 + 10 + 5 * k;
    cloud[static_cast<std::size_t>(at)].z += 1.9f + 0.1f * k;
    spikes.push_back(at);
  }
  std::vector<int> on_the_panel;  // off the rough strip, whose own samples may read as spikes
  for (int i : filters::offNeighboursPlane(cloud, 16))
    if (i % 50 >= 8) on_the_panel.push_back(i);
  EXPECT_EQ(on_the_panel, spikes);
  const std::vector<int> pcl_drops = filters::statisticalOutliers(cloud, 16, 3.0);
  int kept = 0;
  for (int s : spikes) kept += std::binary_search(pcl_drops.begin(), pcl_drops.end(), s) ? 0 : 1;
  EXPECT_GE(kept, 1) << "PCL's global test keeps some of them: that is why the plane test is there";
}
