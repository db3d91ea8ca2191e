// filters.statistical_outlier and filters.normals (radius) search their neighbours on a grid
// instead of PCL's k-d tree, for speed. They must give exactly
// what the PCL classes they replaced give: the same points kept, the same normals bit for bit.
#include <gtest/gtest.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "cloud_factory.h"
#include "dingdent/filters/cloud_filters.h"
#include "dingdent/filters/normal_estimation.h"
#include "dingdent/filters/point_spacing.h"

namespace dingdent {
namespace {

// A curved, noisy sheet with stray points, an exact duplicate cluster, a sparse corner and
// coordinates far from the origin: what makes neighbour searches go wrong at cell borders.
CloudPtr awkwardScan(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::normal_distribution<float> noise(0.0f, 0.03f);
  auto cloud = std::make_shared<Cloud>();
  auto add = [&](float x, float y, float z) {
    pcl::PointNormal p{};
    p.x = 1500.0f + x; p.y = -800.0f + y; p.z = 300.0f + z;
    cloud->push_back(p);
  };
  for (int i = 0; i < 30000; ++i) {
    const float x = 80.0f * u(rng), y = 60.0f * u(rng);
    add(x, y, 0.004f * (x - 40.0f) * (x - 40.0f) + noise(rng));
  }
  for (int i = 0; i < 300; ++i) {  // sparse corner
    const float x = -20.0f * u(rng), y = -20.0f * u(rng);
    add(x, y, noise(rng));
  }
  for (int i = 0; i < 60; ++i) add(80.0f * u(rng), 60.0f * u(rng), 2.0f + 20.0f * u(rng));  // stray points
  for (int i = 0; i < 25; ++i) add(10.0f, 10.0f, 0.4f);                                        // duplicates
  for (int i = 0; i < 200; ++i) {                                                                // on a grid: ties
    add(40.0f + 0.5f * (i % 20), 30.0f + 0.5f * (i / 20), 6.4f);
  }
  return cloud;
}

bool samePoints(const Cloud& a, const Cloud& b) {
  return a.size() == b.size() && a.width == b.width && a.height == b.height && a.is_dense == b.is_dense &&
         std::memcmp(a.data(), b.data(), sizeof(pcl::PointNormal) * a.size()) == 0;
}

TEST(PclEquivalence, StatisticalOutlierRemovalKeepsTheSamePointsAsPcl) {
  for (unsigned seed : {1u, 2u}) {
    const auto cloud = awkwardScan(seed);
    for (int k : {1, 4, 16, 50})
      for (double mul : {0.2, 3.0}) {
        const auto ours = filters::statisticalOutlierRemoval(*cloud, k, mul);
        Cloud reference;
        pcl::StatisticalOutlierRemoval<pcl::PointNormal> sor;
        sor.setInputCloud(cloud);
        sor.setMeanK(k);
        sor.setStddevMulThresh(mul);
        sor.filter(reference);
        EXPECT_TRUE(samePoints(*ours, reference)) << "seed " << seed << " k " << k << " stddev " << mul << ": "
                                                  << ours->size() << " kept against PCL's " << reference.size();
      }
  }
}

// Scans that walked the grid's empty rings for minutes (review): stray reflections metres
// from the panel, and points with no width at all (a line). The same points kept as PCL.
TEST(PclEquivalence, StatisticalOutlierRemovalOnFarStraysAndALineAsPcl) {
  auto strays = awkwardScan(4);
  for (float far : {10000.0f, -250000.0f, 1.0e6f}) {
    pcl::PointNormal p{};
    p.x = 1500.0f + far; p.y = -800.0f; p.z = 300.0f + 0.5f * far;
    strays->push_back(p);
  }
  auto line = std::make_shared<Cloud>();
  for (int i = 0; i < 20000; ++i) {
    pcl::PointNormal p{};
    p.x = 0.5f * static_cast<float>(i);
    line->push_back(p);
  }
  for (const auto& cloud : {strays, line}) {
    const auto ours = filters::statisticalOutlierRemoval(*cloud, 16, 3.0);
    Cloud reference;
    pcl::StatisticalOutlierRemoval<pcl::PointNormal> sor;
    sor.setInputCloud(cloud);
    sor.setMeanK(16);
    sor.setStddevMulThresh(3.0);
    sor.filter(reference);
    EXPECT_TRUE(samePoints(*ours, reference)) << ours->size() << " kept against PCL's " << reference.size();
  }
}

TEST(PclEquivalence, StatisticalOutlierRemovalSkipsNonFinitePointsAsPclDoes) {
  auto cloud = awkwardScan(3);
  for (std::size_t i = 0; i < cloud->size(); i += 997) (*cloud)[i].y = std::numeric_limits<float>::quiet_NaN();
  cloud->is_dense = false;
  const auto ours = filters::statisticalOutlierRemoval(*cloud, 16, 1.0);
  Cloud reference;
  pcl::StatisticalOutlierRemoval<pcl::PointNormal> sor;
  sor.setInputCloud(cloud);
  sor.setMeanK(16);
  sor.setStddevMulThresh(1.0);
  sor.filter(reference);
  ASSERT_EQ(ours->size(), reference.size());
  EXPECT_EQ(std::memcmp(ours->data(), reference.data(), sizeof(pcl::PointNormal) * ours->size()), 0);
}

TEST(PclEquivalence, RadiusNormalsAreBitForBitPclNormalEstimationOmp) {
  const auto cloud = awkwardScan(4);
  const Eigen::Vector3f viewpoint(1540.0f, -770.0f, 900.0f);
  for (double radius : {0.3, 0.9, 2.5}) {
    filters::NormalEstimationSettings settings;
    settings.radius = radius;
    for (int threads : {1, 2}) {
      settings.threads = threads;
      std::size_t dropped = 0;
      const auto ours = filters::estimateNormals(*cloud, settings, viewpoint, &dropped);

      auto xyz = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
      for (const auto& p : *cloud) xyz->push_back(pcl::PointXYZ(p.x, p.y, p.z));
      pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> estimator(1);
      estimator.setInputCloud(xyz);
      estimator.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
      estimator.setRadiusSearch(radius);
      estimator.setViewPoint(viewpoint.x(), viewpoint.y(), viewpoint.z());
      pcl::PointCloud<pcl::Normal> normals;
      estimator.compute(normals);
      Cloud reference;
      for (std::size_t i = 0; i < cloud->size(); ++i) {
        const auto& n = normals[i];
        if (!std::isfinite(n.normal_x) || !std::isfinite(n.normal_y) || !std::isfinite(n.normal_z)) continue;
        pcl::PointNormal p = (*cloud)[i];
        p.normal_x = n.normal_x; p.normal_y = n.normal_y; p.normal_z = n.normal_z; p.curvature = n.curvature;
        reference.push_back(p);
      }
      const auto oriented = filters::orientNormalsToward(reference, viewpoint);
      EXPECT_EQ(dropped, cloud->size() - reference.size()) << "radius " << radius;
      ASSERT_EQ(ours->size(), oriented->size()) << "radius " << radius;
      std::size_t differing = 0;
      for (std::size_t i = 0; i < ours->size(); ++i)
        differing += std::memcmp(&(*ours)[i], &(*oriented)[i], sizeof(pcl::PointNormal)) != 0;
      EXPECT_EQ(differing, 0u) << "radius " << radius << ", threads " << threads;
    }
  }
}

// What meanPointSpacing gave before it had its own search: pcl::KdTreeFLANN over a copy of
// the cloud, the 2 nearest of every sampled point.
double kdTreeSpacing(const Cloud& cloud, std::size_t sample) {
  if (cloud.size() < 2) return 0.0;
  auto xyz = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  xyz->resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) xyz->points[i].getVector3fMap() = cloud[i].getVector3fMap();
  xyz->is_dense = false;  // the tree then leaves non-finite points out
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(xyz);
  const std::size_t stride = std::max<std::size_t>(1, cloud.size() / std::max<std::size_t>(1, sample));
  std::vector<int> idx(2);
  std::vector<float> d2(2);
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < cloud.size(); i += stride)
    if (pcl::isFinite(xyz->points[i]) && tree.nearestKSearch(xyz->points[i], 2, idx, d2) == 2) {
      sum += std::sqrt(static_cast<double>(d2[1]));
      ++n;
    }
  return n ? sum / static_cast<double>(n) : 0.0;
}

TEST(PclEquivalence, MeanPointSpacingEqualsTheKdTreesOnAwkwardClouds) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::normal_distribution<float> noise(0.0f, 0.05f);
  auto make = [](std::size_t n, auto&& at) {
    auto c = std::make_shared<Cloud>();
    for (std::size_t i = 0; i < n; ++i) {
      pcl::PointNormal p{};
      const Eigen::Vector3f v = at(i);
      p.x = v.x(); p.y = v.y(); p.z = v.z();
      c->push_back(p);
    }
    return c;
  };
  std::vector<std::pair<std::string, CloudPtr>> clouds;
  clouds.emplace_back("awkward scan", awkwardScan(7));
  clouds.emplace_back("two points", make(2, [](std::size_t i) { return Eigen::Vector3f(float(i), 0.0f, 0.0f); }));
  clouds.emplace_back("three duplicates", make(3, [](std::size_t) { return Eigen::Vector3f(1.0f, 2.0f, 3.0f); }));
  clouds.emplace_back("a line", make(5000, [&](std::size_t i) { return Eigen::Vector3f(0.3f * float(i), 5.0f, -2.0f); }));
  clouds.emplace_back("a vertical wall", make(40000, [&](std::size_t) {
                        return Eigen::Vector3f(100.0f * u(rng), 0.02f * u(rng), 100.0f * u(rng));
                      }));
  clouds.emplace_back("a tall thin column", make(20000, [&](std::size_t) {
                        return Eigen::Vector3f(2.0f * u(rng), 2.0f * u(rng), 1000.0f * u(rng));
                      }));
  clouds.emplace_back("a noisy cylinder far away", make(60000, [&](std::size_t) {
                        const float a = 0.4f * u(rng), y = 300.0f * u(rng);
                        return Eigen::Vector3f(2.0e4f + 1500.0f * std::sin(a), y - 9000.0f,
                                               -5000.0f + 1500.0f * std::cos(a) + noise(rng));
                      }));
  clouds.emplace_back("two far clusters", make(30000, [&](std::size_t i) {
                        const float off = i % 2 ? 5000.0f : 0.0f;
                        return Eigen::Vector3f(off + 10.0f * u(rng), 10.0f * u(rng), 0.01f * u(rng));
                      }));
  clouds.emplace_back("a panel with stray points metres and a kilometre away", make(40003, [&](std::size_t i) {
                        if (i == 40000) return Eigen::Vector3f(1.0e5f, 20.0f, 3.0f);
                        if (i == 40001) return Eigen::Vector3f(-3.0f, -1.0e6f, 0.0f);
                        if (i == 40002) return Eigen::Vector3f(50.0f, 50.0f, 4.0e5f);
                        return Eigen::Vector3f(100.0f * u(rng), 100.0f * u(rng), noise(rng));
                      }));
  clouds.emplace_back("a grid of ties", make(10000, [](std::size_t i) {
                        return Eigen::Vector3f(0.5f * float(i % 100), 0.5f * float(i / 100), 0.0f);
                      }));
  for (const auto& [name, cloud] : clouds)
    for (std::size_t sample : {std::size_t(1), std::size_t(100), std::size_t(20000), cloud->size()})
      EXPECT_EQ(filters::meanPointSpacing(*cloud, sample), kdTreeSpacing(*cloud, sample)) << name << ", sample " << sample;
  // Non-finite points are neither neighbours nor sampled (the k-d tree asserted on them).
  auto with_nan = awkwardScan(8);
  (*with_nan)[100].x = std::numeric_limits<float>::quiet_NaN();
  (*with_nan)[2000].z = std::numeric_limits<float>::infinity();
  for (std::size_t sample : {std::size_t(100), std::size_t(20000), with_nan->size()})
    EXPECT_EQ(filters::meanPointSpacing(*with_nan, sample), kdTreeSpacing(*with_nan, sample)) << "sample " << sample;
  with_nan->resize(3);
  (*with_nan)[1].y = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(filters::meanPointSpacing(*with_nan), kdTreeSpacing(*with_nan, 20000));
  (*with_nan)[0].y = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(filters::meanPointSpacing(*with_nan), 0.0) << "one finite point";
}

// NearestDistinct (the surface module's radii): the mean over the same strided sample of the
// distance to the nearest point at another position, in double, every point compared.
double bruteForceDistinctSpacing(const Cloud& cloud, std::size_t sample) {
  const std::size_t stride = std::max<std::size_t>(1, cloud.size() / std::max<std::size_t>(1, sample));
  auto finite = [](const pcl::PointNormal& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); };
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < cloud.size(); i += stride) {
    if (!finite(cloud[i])) continue;
    const Eigen::Vector3d p(cloud[i].x, cloud[i].y, cloud[i].z);
    double best = std::numeric_limits<double>::infinity();
    for (const auto& o : cloud) {
      if (!finite(o)) continue;
      const double d2 = (Eigen::Vector3d(o.x, o.y, o.z) - p).squaredNorm();
      if (d2 > 0.0 && d2 < best) best = d2;
    }
    if (best < std::numeric_limits<double>::infinity()) {
      sum += std::sqrt(best);
      ++n;
    }
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}

TEST(PclEquivalence, NearestDistinctSpacingIsTheBruteForceMean) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  auto doubled = test::makeNoisyPlane(60, 0.5f, 0.02f);  // every point twice
  const std::size_t half = doubled->size();
  for (std::size_t i = 0; i < half; ++i) doubled->push_back((*doubled)[i]);
  auto strays = awkwardScan(9);
  pcl::PointNormal far{};
  far.x = 1.0e5f;
  strays->push_back(far);  // nothing within 100 m: its own distance counts
  far.y = -1.0e6f;
  strays->push_back(far);
  (*strays)[300].x = std::numeric_limits<float>::quiet_NaN();
  auto duplicates = std::make_shared<Cloud>(3, 1);  // three points at one place: no spacing
  auto line = std::make_shared<Cloud>();
  for (int i = 0; i < 3000; ++i) {
    pcl::PointNormal p{};
    p.x = 0.3f * float(i) + 0.01f * u(rng);
    line->push_back(p);
  }
  const filters::PointSpacingSettings settings{0, filters::SpacingNeighbour::NearestDistinct};
  for (const auto& [name, cloud] : std::vector<std::pair<std::string, CloudPtr>>{
           {"a doubled plane", doubled}, {"strays and a NaN", strays}, {"three duplicates", duplicates}, {"a line", line}})
    for (std::size_t sample : {std::size_t(1), std::size_t(150), std::size_t(3000)}) {
      filters::PointSpacingSettings s = settings;
      s.sample = sample;
      EXPECT_EQ(filters::meanPointSpacing(*cloud, s), bruteForceDistinctSpacing(*cloud, sample)) << name << ", sample " << sample;
    }
  EXPECT_EQ(filters::meanPointSpacing(*duplicates, settings), 0.0);
  // The two measures differ on duplicates only: the k-d tree's second nearest of a doubled
  // point is its twin.
  EXPECT_EQ(filters::meanPointSpacing(*doubled, 3000), 0.0);
  EXPECT_GT(filters::meanPointSpacing(*doubled, {3000, filters::SpacingNeighbour::NearestDistinct}), 0.4);
}

TEST(PclEquivalence, MeanPointSpacingIsTheKdTreeNearestNeighbourMean) {
  const auto cloud = awkwardScan(5);
  auto xyz = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const auto& p : *cloud) xyz->push_back(pcl::PointXYZ(p.x, p.y, p.z));
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(xyz);
  for (std::size_t sample : {std::size_t(100), std::size_t(20000), cloud->size()}) {
    const std::size_t stride = std::max<std::size_t>(1, cloud->size() / sample);
    std::vector<int> idx(2);
    std::vector<float> d2(2);
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < cloud->size(); i += stride)
      if (tree.nearestKSearch(xyz->points[i], 2, idx, d2) == 2) {
        sum += std::sqrt(static_cast<double>(d2[1]));
        ++n;
      }
    EXPECT_EQ(filters::meanPointSpacing(*cloud, sample), sum / static_cast<double>(n)) << "sample " << sample;
  }
  EXPECT_EQ(filters::meanPointSpacing(*test::makeNoisyPlane(40, 0.5f, 0.0f)), 0.5f);  // a perfect grid
}

}  // namespace
}  // namespace dingdent
