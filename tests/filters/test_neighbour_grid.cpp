// The filters' internal grid (modules/filters/src/neighbour_grid.h) against pcl::KdTreeFLANN:
// the k nearest distances of every point, and the radius neighbours in order, bit for bit,
// where the k search selects from a guess (the previous point's k-th distance in the cell)
// and where the guess fails (a dense knot inside sparse points, a density jump inside a cell).
#include <gtest/gtest.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <atomic>
#include <cstring>
#include <random>
#include <vector>

#include "dingdent/geometry/cloud_fwd.h"
#include "neighbour_grid.h"

namespace dingdent {
namespace {

CloudPtr knottedSheet(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::normal_distribution<float> noise(0.0f, 0.02f), knot(0.0f, 0.05f);
  auto cloud = std::make_shared<Cloud>();
  auto add = [&](float x, float y, float z) {
    pcl::PointNormal p{};
    p.x = 700.0f + x; p.y = -300.0f + y; p.z = 90.0f + z;
    cloud->push_back(p);
  };
  for (int i = 0; i < 15000; ++i) {
    const float x = 60.0f * u(rng), y = 40.0f * u(rng);
    add(x, y, 0.003f * x * x + noise(rng));
  }
  for (int i = 0; i < 3000; ++i) add(20.0f + knot(rng), 20.0f + knot(rng), 1.2f + knot(rng));  // a dense knot
  for (int i = 0; i < 3000; ++i) add(45.0f + 3.0f * u(rng), 10.0f + 3.0f * u(rng), 6.075f + 0.01f * u(rng));  // dense patch
  for (int i = 0; i < 40; ++i) add(60.0f * u(rng), 40.0f * u(rng), 3.0f + 10.0f * u(rng));  // stray
  for (int i = 0; i < 30; ++i) add(5.0f, 5.0f, 0.075f);                                       // duplicates
  for (int i = 0; i < 400; ++i) add(30.0f + 0.25f * (i % 20), 30.0f + 0.25f * (i / 20), 2.7f);  // ties
  return cloud;
}

TEST(NeighbourGrid, KNearestDistancesAreTheKdTreesBitForBit) {
  for (unsigned seed : {1u, 2u}) {
    const auto cloud = knottedSheet(seed);
    pcl::KdTreeFLANN<pcl::PointNormal> tree;
    tree.setInputCloud(cloud);
    for (int k : {2, 9, 17, 40}) {
      const filters::detail::NeighbourGrid grid(*cloud, filters::detail::NeighbourGrid::cellForK(*cloud, k));
      std::vector<std::vector<float>> ours(cloud->size());
      grid.nearestKDistancesForAll(k, 2, [&](int i, const std::vector<float>& d2) { ours[static_cast<std::size_t>(i)] = d2; });
      std::size_t differ = 0;
      pcl::Indices idx;
      std::vector<float> d2;
      for (std::size_t i = 0; i < cloud->size(); ++i) {
        tree.nearestKSearch((*cloud)[i], k, idx, d2);
        if (ours[i].size() != d2.size() || std::memcmp(ours[i].data(), d2.data(), sizeof(float) * d2.size()) != 0) ++differ;
      }
      EXPECT_EQ(differ, 0u) << "seed " << seed << ", k " << k;
    }
  }
}

TEST(NeighbourGrid, RadiusNeighboursAreTheKdTreesInOrder) {
  const auto cloud = knottedSheet(3);
  pcl::KdTreeFLANN<pcl::PointNormal> tree(true);
  tree.setInputCloud(cloud);
  for (double radius : {0.3, 1.5}) {
    const filters::detail::NeighbourGrid grid(*cloud, filters::detail::NeighbourGrid::cellForRadius(radius));
    const auto r2 = static_cast<float>(radius * radius);
    std::vector<std::vector<std::pair<float, int>>> ours(cloud->size());
    grid.radiusForAll(r2, 2, [&](int i, const std::vector<std::pair<float, int>>& nn) { ours[static_cast<std::size_t>(i)] = nn; });
    std::size_t differ = 0;
    pcl::Indices idx;
    std::vector<float> d2;
    for (std::size_t i = 0; i < cloud->size(); i += 3) {
      tree.radiusSearch((*cloud)[i], radius, idx, d2);
      bool same = idx.size() == ours[i].size();
      for (std::size_t j = 0; same && j < idx.size(); ++j) same = idx[j] == ours[i][j].second && d2[j] == ours[i][j].first;
      differ += same ? 0 : 1;
    }
    EXPECT_EQ(differ, 0u) << "radius " << radius;
  }
}

}  // namespace
}  // namespace dingdent
