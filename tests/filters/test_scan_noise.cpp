// filters::scanWhiteNoise: the scanner's sigma read off the raw points, whatever the spacing,
// not the design's shape, and lost once points are averaged (why it is read before any stage).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cloud_factory.h"
#include "dingdent/filters/cloud_filters.h"
#include "dingdent/filters/scan_noise.h"

using namespace dingdent;

TEST(ScanWhiteNoise, ReadsTheSigmaOfAPlaneAtAnySpacing) {
  for (const float spacing : {0.1f, 0.5f, 3.0f}) {
    const auto cloud = test::makeNoisyPlane(200, spacing, 0.05f, 3);
    EXPECT_NEAR(filters::scanWhiteNoise(*cloud), 0.05, 0.008) << "spacing " << spacing << " mm";
  }
}

TEST(ScanWhiteNoise, ACurvedPanelIsNoNoiseAndAStepIsTooFewSamplesToCount) {
  // A noise-free cylinder of radius 1000 mm at 1 mm spacing with a 5 mm step across it: the
  // plane's sagitta over 10 neighbours is a few micrometres and the step touches 2% of them.
  auto cloud = test::makeNoisyPlane(200, 1.0f, 0.0f);
  for (auto& p : *cloud) p.z = static_cast<float>(1000.0 - std::sqrt(1000.0 * 1000.0 - p.x * p.x)) + (p.y > 100.0f ? 5.0f : 0.0f);
  EXPECT_LT(filters::scanWhiteNoise(*cloud), 0.005);
}

TEST(ScanWhiteNoise, AveragedPointsHideTheScannersNoise) {
  // 0.1 mm spacing in 0.5 mm leaves: 25 points a centroid, a fifth of the sigma. The plane
  // lies mid-leaf (a plane on a leaf boundary would be split in two layers of centroids).
  auto cloud = test::makeNoisyPlane(500, 0.1f, 0.05f, 4);
  for (auto& p : *cloud) p.z += 0.25f;
  const auto averaged = filters::voxelGrid(*cloud, 0.5);
  EXPECT_LT(filters::scanWhiteNoise(*averaged), 0.5 * filters::scanWhiteNoise(*cloud));
}

TEST(ScanWhiteNoise, NonFiniteAndTooFewPointsGiveZero) {
  auto cloud = test::makeNoisyPlane(3, 1.0f, 0.01f);
  EXPECT_EQ(filters::scanWhiteNoise(*cloud), 0.0) << "9 points cannot give 10 neighbours";
  auto plane = test::makeNoisyPlane(50, 1.0f, 0.05f, 5);
  for (std::size_t i = 0; i < plane->size(); i += 2) (*plane)[i].z = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NEAR(filters::scanWhiteNoise(*plane), 0.05, 0.012) << "the NaN points are neither sampled nor neighbours";
}
