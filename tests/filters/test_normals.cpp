#include <gtest/gtest.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>

#include "cloud_factory.h"
#include "dingdent/filters/normal_estimation.h"

using namespace dingdent;

namespace {
// The upper half of a sphere of radius r around the origin, sampled on a latitude grid.
CloudPtr hemisphere(float r, int rings) {
  auto cloud = std::make_shared<Cloud>();
  for (int i = 1; i <= rings; ++i) {
    const float theta = 0.5f * static_cast<float>(M_PI) * i / rings;  // from the pole
    const int around = std::max(6, static_cast<int>(std::round(4 * rings * std::sin(theta))));
    for (int j = 0; j < around; ++j) {
      const float phi = 2.0f * static_cast<float>(M_PI) * j / around;
      pcl::PointNormal p;
      p.x = r * std::sin(theta) * std::cos(phi); p.y = r * std::sin(theta) * std::sin(phi); p.z = r * std::cos(theta);
      cloud->push_back(p);
    }
  }
  pcl::PointNormal pole;
  pole.x = 0; pole.y = 0; pole.z = r;
  cloud->push_back(pole);
  return cloud;
}
}  // namespace

TEST(NormalEstimation, NormalsOnASphereCapPointOutward) {
  auto cloud = hemisphere(50.0f, 60);
  filters::NormalEstimationSettings settings;
  settings.radius = 4.0;
  auto out = filters::estimateNormals(*cloud, settings, Eigen::Vector3f(0, 0, 1000));
  ASSERT_GT(out->size(), cloud->size() * 95 / 100);
  int checked = 0;
  for (const auto& p : *out) {
    if (p.z < 15.0f) continue;  // grazing rim: seen edge-on from the viewpoint
    const Eigen::Vector3f radial = p.getVector3fMap().normalized();
    const float angle = std::acos(std::min(1.0f, radial.dot(p.getNormalVector3fMap()))) * 180.0f / static_cast<float>(M_PI);
    EXPECT_LT(angle, 3.0f) << "at " << p.x << "," << p.y << "," << p.z;
    ++checked;
  }
  EXPECT_GT(checked, 1000);
}

TEST(NormalEstimation, OrientsTowardTheViewpointOnBothSides) {
  auto cloud = test::makeNoisyPlane(30, 1.0f, 0.01f);
  filters::NormalEstimationSettings settings;
  settings.k = 12;
  for (float side : {1.0f, -1.0f}) {
    auto out = filters::estimateNormals(*cloud, settings, Eigen::Vector3f(15, 15, 500 * side));
    for (const auto& p : *out) ASSERT_GT(p.normal_z * side, 0.99f);
  }
}

TEST(NormalEstimation, OrientNormalsTowardFlipsOnlyThoseFacingAway) {
  auto cloud = test::makeNoisyPlane(4, 1.0f, 0.0f);
  (*cloud)[0].normal_z = -1.0f;
  auto out = filters::orientNormalsToward(*cloud, Eigen::Vector3f(0, 0, 10));
  for (const auto& p : *out) EXPECT_EQ(p.normal_z, 1.0f);
  EXPECT_EQ((*cloud)[0].normal_z, -1.0f) << "the input is never modified";
}

TEST(NormalEstimation, HeuristicViewpointIsOnThePlusZSideOfAFlatPanel) {
  auto cloud = test::makeNoisyPlane(20, 1.0f, 0.01f);
  const Eigen::Vector3f vp = filters::heuristicViewpoint(*cloud);
  EXPECT_GT(vp.z(), 20.0f);
  EXPECT_NEAR(vp.x(), 9.5f, 1.0f);
  EXPECT_NEAR(vp.y(), 9.5f, 1.0f);
}
