// The mean point spacing is measured once per cloud and per measure (RunContext::pointSpacing):
// the filters' and the context's measure by default, the surface stages' with
// filters::kSurfaceSpacing; a new cloud is measured again.
#include <gtest/gtest.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <memory>

#include "dingdent/filters/point_spacing.h"
#include "dingdent/pipeline/run_context.h"

using namespace dingdent;

namespace {

// A 0.5 mm grid of n x n points, each point `copies` times.
CloudPtr grid(int n, int copies) {
  auto cloud = std::make_shared<Cloud>();
  for (int c = 0; c < copies; ++c)
    for (int i = 0; i < n * n; ++i) {
      pcl::PointNormal p{};
      p.x = 0.5f * float(i % n);
      p.y = 0.5f * float(i / n);
      cloud->push_back(p);
    }
  return cloud;
}

}  // namespace

TEST(SharedSpacing, MeasuredOncePerCloudAndMeasure) {
  pipeline::RunContext context;
  EXPECT_EQ(context.pointSpacing(), 0.0) << "no cloud";
  const auto doubled = grid(30, 2);
  context.data.cloud = doubled;
  EXPECT_EQ(context.pointSpacing(), 0.0) << "the k-d tree's second nearest of a doubled point is its twin";
  EXPECT_EQ(context.pointSpacing(filters::kSurfaceSpacing), 0.5) << "the nearest point elsewhere";
  // Asked again for the same cloud: what was measured, even after the points moved in place.
  for (auto& p : *doubled) p.x *= 2.0f;
  EXPECT_EQ(context.pointSpacing(), 0.0);
  EXPECT_EQ(context.pointSpacing(filters::kSurfaceSpacing), 0.5);
  // A new cloud is measured again, with each measure.
  const auto single = grid(30, 1);
  context.data.cloud = single;
  EXPECT_EQ(context.pointSpacing(filters::kSurfaceSpacing), filters::meanPointSpacing(*single, filters::kSurfaceSpacing));
  EXPECT_EQ(context.pointSpacing(), filters::meanPointSpacing(*single));
  EXPECT_EQ(context.pointSpacing(), 0.5);
}
