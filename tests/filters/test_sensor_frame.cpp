// filters::raysFromOriginOnPixelGrid: a camera's loose cloud in its own frame is recognised by
// its points' rays, and nothing else is.
#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <random>

#include "dingdent/filters/sensor_frame.h"

using namespace dingdent;

namespace {

// What a pinhole camera at the origin (focal 300 px, 80 x 60 px) measures of the tilted plane
// z = 500 + 0.3 x + 0.1 y, with range noise, a fifth of the pixels lost (no match) and the rest
// written as a loose list in shuffled order.
Cloud cameraCloud() {
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.0f, 0.3f);
  std::bernoulli_distribution lost(0.2);
  Cloud cloud;
  for (int v = 0; v < 60; ++v)
    for (int u = 0; u < 80; ++u) {
      if (lost(rng)) continue;
      const Eigen::Vector3f ray((u - 40.0f) / 300.0f, (v - 30.0f) / 300.0f, 1.0f);
      const float t = 500.0f / (1.0f - 0.3f * ray.x() - 0.1f * ray.y()) + noise(rng);  // depth along z
      pcl::PointNormal p{};
      p.getVector3fMap() = ray * t;
      cloud.push_back(p);
    }
  std::shuffle(cloud.points.begin(), cloud.points.end(), rng);
  return cloud;
}

Cloud moved(const Cloud& cloud, const Eigen::Affine3f& pose) {
  Cloud out = cloud;
  for (auto& p : out) p.getVector3fMap() = pose * p.getVector3fMap();
  return out;
}

}  // namespace

TEST(SensorFrame, ACamerasLooseCloudIsOnAPixelGrid) {
  const Cloud cloud = cameraCloud();
  EXPECT_TRUE(filters::raysFromOriginOnPixelGrid(cloud));
  // In metres instead of millimetres: the same rays.
  EXPECT_TRUE(filters::raysFromOriginOnPixelGrid(moved(cloud, Eigen::Affine3f(Eigen::Scaling(0.001f)))));
}

TEST(SensorFrame, MovedIntoAnotherFrameItIsNot) {
  const Cloud cloud = cameraCloud();
  EXPECT_FALSE(filters::raysFromOriginOnPixelGrid(moved(cloud, Eigen::Affine3f(Eigen::Translation3f(20.0f, -10.0f, 5.0f)))));
  EXPECT_FALSE(filters::raysFromOriginOnPixelGrid(
      moved(cloud, Eigen::Affine3f(Eigen::AngleAxisf(0.2f, Eigen::Vector3f::UnitY())))));
}

TEST(SensorFrame, ScatteredPointsAndPointsAroundTheOriginAreNot) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> across(-100.0f, 100.0f), depth(400.0f, 600.0f);
  Cloud scattered;
  for (int k = 0; k < 5000; ++k) {
    pcl::PointNormal p{};
    p.x = across(rng);
    p.y = across(rng);
    p.z = depth(rng);
    scattered.push_back(p);
  }
  EXPECT_FALSE(filters::raysFromOriginOnPixelGrid(scattered));
  // A camera's grid, but half of it behind the origin (a cloud centred on it): no camera frame.
  Cloud both = cameraCloud();
  const Cloud mirrored = moved(both, Eigen::Affine3f(Eigen::Scaling(1.0f, 1.0f, -1.0f)));
  both.insert(both.end(), mirrored.begin(), mirrored.end());
  EXPECT_FALSE(filters::raysFromOriginOnPixelGrid(both));
  EXPECT_FALSE(filters::raysFromOriginOnPixelGrid(Cloud()));
}
