// filters::readRangeTails: a scan's stray ranges lie behind the surface as the scanner saw it;
// their side gives the outside, and symmetric scatter gives nothing.
#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <random>

#include "dingdent/filters/range_tails.h"

using namespace dingdent;

namespace {

// A flat 200 x 150 mm sheet at 1 mm in the plane z = 0, noise 0.02 mm; `stray` of its points
// pushed 0.3-3 mm off it: toward -z (behind, for a scanner on +z) with tilt -1, toward +z with
// +1, to either side at random with 0.
Cloud sheet(double stray, int tilt, unsigned seed = 5) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, 0.02f);
  std::bernoulli_distribution off(stray), coin(0.5);
  std::uniform_real_distribution<float> how_far(0.3f, 3.0f);
  Cloud cloud;
  for (float y = 0.0f; y <= 150.0f; y += 1.0f)
    for (float x = 0.0f; x <= 200.0f; x += 1.0f) {
      pcl::PointNormal p{};
      p.x = x;
      p.y = y;
      p.z = noise(rng);
      if (off(rng)) p.z += (tilt != 0 ? static_cast<float>(tilt) : (coin(rng) ? 1.0f : -1.0f)) * how_far(rng);
      cloud.push_back(p);
    }
  return cloud;
}

}  // namespace

TEST(RangeTails, StrayRangesBehindTheSurfaceSayTheOutsideIsTheOtherSide) {
  for (int behind : {-1, 1}) {
    SCOPED_TRACE(behind);
    const filters::RangeTails t = filters::readRangeTails(sheet(0.01, behind));
    ASSERT_TRUE(t.decided) << t.describe();
    EXPECT_GT(-behind * t.outside.z(), 0.99f) << "the outside is away from the stray points";
    EXPECT_GT(std::max(t.along, t.against), 100u);
  }
}

TEST(RangeTails, ScatterToBothSidesOrNoneDecidesNothing) {
  EXPECT_FALSE(filters::readRangeTails(sheet(0.01, 0)).decided);
  EXPECT_FALSE(filters::readRangeTails(sheet(0.0, 0)).decided);
  EXPECT_FALSE(filters::readRangeTails(Cloud()).decided);
}
