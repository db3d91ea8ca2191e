// PCL's greedy projection behind dingdent's interface: covers a panel, oriented like BPA.
#include <gtest/gtest.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "dingdent/common/error.h"
#include "dingdent/geometry/mesh_topology.h"
#include "dingdent/filters/point_spacing.h"
#include "dingdent/surface/greedy_projection.h"
#include "surface_test_clouds.h"

namespace dingdent {
namespace {

TEST(GreedyProjection, CoversACurvedPanelWithOrientedTriangles) {
  const auto cloud = test::makeCurvedPanelCloud(60.0, 40.0, 1.0, 1.0, 0.0, 300.0, 2);
  surface::GreedyProjection gp3;
  gp3.setInputCloud(cloud);
  geometry::TriangleMesh mesh;
  gp3.reconstruct(mesh);
  const auto t = geometry::analyzeTopology(mesh);
  EXPECT_NEAR(gp3.usedSearchRadius(), 3.0 * filters::meanPointSpacing(*cloud, filters::kSurfaceSpacing), 1e-9);
  EXPECT_GT(t.area, 0.9 * 60.0 * 40.0);
  EXPECT_LT(t.area, 1.01 * 60.0 * 40.0);
  EXPECT_DOUBLE_EQ(geometry::orientationAgreement(mesh), 1.0);
  EXPECT_EQ(mesh.vertices.size(), cloud->size());
}

TEST(GreedyProjection, PointsWithoutNormalsAreAnInputError) {
  auto cloud = test::makeGridCloud(5, 1.0);
  (*cloud)[3].normal_x = (*cloud)[3].normal_y = (*cloud)[3].normal_z = 0.0f;
  surface::GreedyProjection gp3;
  gp3.setInputCloud(cloud);
  geometry::TriangleMesh mesh;
  EXPECT_THROW(gp3.reconstruct(mesh), InputError);
  surface::GreedyProjection none;
  EXPECT_THROW(none.reconstruct(mesh), InputError);
}

}  // namespace
}  // namespace dingdent
