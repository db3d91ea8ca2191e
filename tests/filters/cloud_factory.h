#pragma once
// Synthetic clouds for the filter tests.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <random>

#include "dingdent/geometry/cloud_fwd.h"

namespace dingdent::test {

// n x n points on z = 0 with spacing h, z perturbed by Gaussian noise of sigma.
inline CloudPtr makeNoisyPlane(int n, float h, float sigma, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, sigma);
  auto cloud = std::make_shared<Cloud>();
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      pcl::PointNormal p;
      p.x = i * h; p.y = j * h; p.z = sigma > 0 ? noise(rng) : 0.0f;
      p.normal_x = 0; p.normal_y = 0; p.normal_z = 1; p.curvature = 0;
      cloud->push_back(p);
    }
  return cloud;
}

// n points uniformly at random over an extent x extent square on z = 0, z with Gaussian
// noise of sigma: the irregular spacing of a real scan, unlike a perfect grid.
inline CloudPtr makeRandomPlane(int n, float extent, float sigma, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> pos(0.0f, extent);
  std::normal_distribution<float> noise(0.0f, sigma);
  auto cloud = std::make_shared<Cloud>();
  for (int i = 0; i < n; ++i) {
    pcl::PointNormal p;
    p.x = pos(rng); p.y = pos(rng); p.z = noise(rng);
    p.normal_x = 0; p.normal_y = 0; p.normal_z = 1; p.curvature = 0;
    cloud->push_back(p);
  }
  return cloud;
}

}  // namespace dingdent::test
