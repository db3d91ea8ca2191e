// Ball pivoting: invariants of the meshes it makes (closedness, manifoldness, orientation,
// coverage), thread-count independence, and the corner cases of its input.
#include <gtest/gtest.h>

#include <pcl/PolygonMesh.h>
#include <pcl/common/io.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/filters/filter.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <iostream>
#include <limits>

#include "dingdent/common/error.h"
#include "dingdent/filters/point_spacing.h"
#include "dingdent/geometry/mesh_topology.h"
#include "dingdent/surface/ball_pivoting.h"
#include "surface_test_clouds.h"
#include "test_support.h"

namespace dingdent {
namespace {
using geometry::analyzeTopology;
using geometry::MeshTopology;
using geometry::TriangleMesh;
using surface::BallPivoting;

TriangleMesh mesh(const CloudPtr& cloud, std::vector<double> radii = {}, unsigned threads = 0) {
  BallPivoting bpa;
  bpa.setInputCloud(cloud);
  if (!radii.empty()) bpa.setRadii(radii);
  bpa.setNumberOfThreads(threads);
  TriangleMesh out;
  bpa.reconstruct(out);
  return out;
}

TEST(BallPivoting, SphereIsClosedOrientedAndManifold) {
  const auto cloud = test::makeSphereCloud(6000, 50.0);
  const TriangleMesh m = mesh(cloud);
  const MeshTopology t = analyzeTopology(m);
  EXPECT_EQ(t.vertices, cloud->size());
  EXPECT_EQ(t.boundary_edges, 0u);
  EXPECT_EQ(t.non_manifold_edges, 0u);
  EXPECT_EQ(t.inconsistent_edges, 0u);
  EXPECT_EQ(t.degenerate_triangles, 0u);
  EXPECT_EQ(t.euler_characteristic(), 2);
  EXPECT_DOUBLE_EQ(geometry::orientationAgreement(m), 1.0);
  // Inscribed polyhedron: a little less than the sphere's area.
  const double area = 4.0 * M_PI * 50.0 * 50.0;
  EXPECT_GT(t.area, 0.99 * area);
  EXPECT_LT(t.area, area);
}

TEST(BallPivoting, RegularGridGivesTwoTrianglesPerSquare) {
  for (int n : {2, 3, 10, 41}) {
    const auto cloud = test::makeGridCloud(n, 2.0);
    const TriangleMesh m = mesh(cloud);
    const MeshTopology t = analyzeTopology(m);
    EXPECT_EQ(t.triangles, std::size_t(2 * (n - 1) * (n - 1))) << "n = " << n;
    EXPECT_EQ(t.boundary_edges, std::size_t(4 * (n - 1))) << "n = " << n;
    EXPECT_EQ(t.non_manifold_edges, 0u);
    EXPECT_EQ(t.inconsistent_edges, 0u);
    EXPECT_EQ(t.degenerate_triangles, 0u);
    EXPECT_NEAR(t.area, 4.0 * (n - 1) * (n - 1), 1e-3 * n * n);
    EXPECT_DOUBLE_EQ(geometry::orientationAgreement(m), 1.0);
  }
}

TEST(BallPivoting, NoisyUnevenPanelIsCovered) {
  const double w = 200.0, h = 150.0;
  const auto cloud = test::makeCurvedPanelCloud(w, h, 1.0, 3.0, 0.05, 400.0, 7);
  BallPivoting bpa;
  bpa.setInputCloud(cloud);
  TriangleMesh m;
  bpa.reconstruct(m);
  const MeshTopology t = analyzeTopology(m);
  std::cout << "[ panel    ] " << cloud->size() << " points, spacing " << bpa.stats().mean_spacing << " mm, "
            << t.triangles << " triangles, coverage " << t.area / (w * h) << ", boundary edges "
            << t.boundary_edges << ", unused points " << bpa.stats().unused_points << "\n";
  EXPECT_GE(t.area / (w * h), 0.99);
  EXPECT_LE(t.area / (w * h), 1.01);
  EXPECT_EQ(t.non_manifold_edges, 0u);
  EXPECT_EQ(t.inconsistent_edges, 0u);
  EXPECT_EQ(t.degenerate_triangles, 0u);
  EXPECT_DOUBLE_EQ(geometry::orientationAgreement(m), 1.0);
  ASSERT_EQ(bpa.stats().radii.size(), 2u);
  EXPECT_NEAR(bpa.stats().radii[1], 2.0 * bpa.stats().radii[0], 1e-9);
}

TEST(BallPivoting, ResultDoesNotDependOnThreadCount) {
  const auto cloud = test::makeCurvedPanelCloud(500.0, 300.0, 1.0, 1.5, 0.05, 600.0, 11);
  BallPivoting one, two;
  one.setInputCloud(cloud);
  two.setInputCloud(cloud);
  one.setNumberOfThreads(1);
  two.setNumberOfThreads(2);
  TriangleMesh m1, m2;
  one.reconstruct(m1);
  two.reconstruct(m2);
  EXPECT_GT(one.stats().slabs, 1u) << "the cloud should be big enough to be cut into slabs";
  ASSERT_EQ(m1.triangles.size(), m2.triangles.size());
  EXPECT_TRUE(m1.triangles == m2.triangles);
  BallPivoting three;  // more threads than cores: slabs finish in another order
  three.setInputCloud(cloud);
  three.setNumberOfThreads(3);
  TriangleMesh m3;
  three.reconstruct(m3);
  EXPECT_TRUE(m1.triangles == m3.triangles);
  const MeshTopology t = analyzeTopology(m1);
  EXPECT_EQ(t.non_manifold_edges, 0u);
  EXPECT_EQ(t.inconsistent_edges, 0u);
  EXPECT_GE(t.area, 0.99 * 500.0 * 300.0);
  // The slabs are stitched: the open edges are the panel's border (1600 mm of it at about
  // 1 mm spacing), not seams across it (each seam would add 2 x 300 mm).
  std::cout << "[ slabs    ] " << one.stats().slabs << " slabs, " << t.boundary_edges << " boundary edges\n";
  EXPECT_LT(t.boundary_edges, 2000u);
}

TEST(BallPivoting, LargerRadiusFillsWhatTheSmallerLeft) {
  // A grid with a band of doubled spacing: the small ball falls through the band.
  auto cloud = std::make_shared<Cloud>();
  const auto grid = test::makeGridCloud(40, 1.0);
  for (const auto& p : *grid)
    if (!(p.x > 15.5f && p.x < 22.5f) || std::fmod(p.x, 2.0f) == 0.0f) cloud->push_back(p);
  BallPivoting small;
  small.setInputCloud(cloud);
  small.setRadii({0.8});
  TriangleMesh ms;
  small.reconstruct(ms);
  BallPivoting both;
  both.setInputCloud(cloud);
  both.setRadii({1.6, 0.8});  // sorted internally
  TriangleMesh mb;
  both.reconstruct(mb);
  ASSERT_EQ(both.stats().radii.front(), 0.8);
  ASSERT_EQ(both.stats().triangles_per_radius.size(), 2u);
  EXPECT_GT(both.stats().triangles_per_radius[1], 0u);
  const MeshTopology ts = analyzeTopology(ms), tb = analyzeTopology(mb);
  EXPECT_GT(tb.triangles, ts.triangles);
  EXPECT_LT(tb.boundary_edges, ts.boundary_edges);
  EXPECT_NEAR(tb.area, 39.0 * 39.0, 1e-2);
  EXPECT_EQ(tb.non_manifold_edges, 0u);
  EXPECT_EQ(tb.inconsistent_edges, 0u);
}

TEST(BallPivoting, RadiusFactorsScaleTheMeasuredSpacing) {
  const auto cloud = test::makeGridCloud(30, 0.5);
  EXPECT_NEAR(filters::meanPointSpacing(*cloud, filters::kSurfaceSpacing), 0.5, 1e-6);
  BallPivoting bpa;
  bpa.setInputCloud(cloud);
  bpa.setRadiusFactors({2.0, 1.0});
  TriangleMesh m;
  bpa.reconstruct(m);
  ASSERT_EQ(bpa.stats().radii.size(), 2u);
  EXPECT_NEAR(bpa.stats().radii[0], 0.5, 1e-6);
  EXPECT_NEAR(bpa.stats().radii[1], 1.0, 1e-6);
  EXPECT_EQ(m.triangles.size(), 2u * 29u * 29u);
  EXPECT_EQ(bpa.stats().mean_spacing, filters::meanPointSpacing(*cloud, filters::kSurfaceSpacing))
      << "measured with the surface module's settings when none was given";
}

// A chain hands over the spacing its context measured: the factors multiply that, and
// nothing is measured again.
TEST(BallPivoting, RadiusFactorsScaleAGivenSpacing) {
  const auto cloud = test::makeGridCloud(30, 0.5);
  BallPivoting bpa;
  bpa.setInputCloud(cloud);
  bpa.setRadiusFactors({3.0, 6.0});
  bpa.setMeanSpacing(0.25);
  TriangleMesh m;
  bpa.reconstruct(m);
  ASSERT_EQ(bpa.stats().radii.size(), 2u);
  EXPECT_EQ(bpa.stats().mean_spacing, 0.25);
  EXPECT_EQ(bpa.stats().radii[0], 0.75);
  EXPECT_EQ(bpa.stats().radii[1], 1.5);
  EXPECT_EQ(m.triangles.size(), 2u * 29u * 29u);
  bpa.setRadii({0.4});
  bpa.reconstruct(m);
  EXPECT_EQ(bpa.stats().mean_spacing, 0.0) << "explicit radii: no spacing used";
  EXPECT_EQ(bpa.stats().radii, std::vector<double>{0.4});
}

TEST(BallPivoting, PolygonMeshOutputMatches) {
  const auto cloud = test::makeGridCloud(5, 1.0);
  BallPivoting bpa;
  bpa.setInputCloud(cloud);
  pcl::PolygonMesh pm;
  bpa.reconstruct(pm);
  EXPECT_EQ(pm.polygons.size(), 32u);
  EXPECT_EQ(pm.cloud.width * pm.cloud.height, 25u);
}

TEST(BallPivoting, EmptyAndTinyCloudsGiveEmptyMeshes) {
  EXPECT_TRUE(mesh(std::make_shared<Cloud>()).triangles.empty());
  auto two = test::makeGridCloud(2, 1.0);
  two->resize(2);
  const TriangleMesh m = mesh(two);
  EXPECT_TRUE(m.triangles.empty());
  EXPECT_EQ(m.vertices.size(), 2u);
}

TEST(BallPivoting, CollinearPointsGiveNoTriangles) {
  auto cloud = std::make_shared<Cloud>();
  for (int i = 0; i < 50; ++i) {
    pcl::PointNormal p;
    p.x = float(i); p.y = 0.0f; p.z = 0.0f;
    p.normal_x = 0.0f; p.normal_y = 0.0f; p.normal_z = 1.0f;
    cloud->push_back(p);
  }
  EXPECT_TRUE(mesh(cloud).triangles.empty());
  EXPECT_TRUE(mesh(cloud, {1.0, 5.0, 30.0}).triangles.empty());
}

TEST(BallPivoting, DuplicatePointsDoNotBreakTheMesh) {
  auto cloud = test::makeGridCloud(20, 1.0);
  const std::size_t n = cloud->size();
  for (std::size_t i = 0; i < n; i += 3) cloud->push_back((*cloud)[i]);
  const TriangleMesh m = mesh(cloud, {1.0, 2.0});
  const MeshTopology t = analyzeTopology(m);
  EXPECT_EQ(t.non_manifold_edges, 0u);
  EXPECT_EQ(t.degenerate_triangles, 0u);
  EXPECT_EQ(t.inconsistent_edges, 0u);
  EXPECT_NEAR(t.area, 19.0 * 19.0, 1e-3);
  EXPECT_EQ(t.triangles, 2u * 19u * 19u);
}

TEST(BallPivoting, NonFinitePointsAreSkipped) {
  auto cloud = test::makeGridCloud(10, 1.0);
  (*cloud)[5].x = std::numeric_limits<float>::quiet_NaN();
  (*cloud)[5].normal_x = std::numeric_limits<float>::quiet_NaN();
  BallPivoting bpa;
  bpa.setInputCloud(cloud);
  bpa.setRadii({1.0});
  TriangleMesh m;
  bpa.reconstruct(m);
  EXPECT_EQ(bpa.stats().skipped_points, 1u);
  EXPECT_EQ(m.vertices.size(), 100u);
  for (const auto& f : m.triangles)
    for (int k = 0; k < 3; ++k) EXPECT_NE(f[k], 5);
  EXPECT_GT(m.triangles.size(), 150u);
}

TEST(BallPivoting, BadInputIsAnInputError) {
  BallPivoting none;
  TriangleMesh m;
  EXPECT_THROW(none.reconstruct(m), InputError);

  auto cloud = test::makeGridCloud(5, 1.0);
  (*cloud)[7].normal_x = (*cloud)[7].normal_y = (*cloud)[7].normal_z = 0.0f;
  BallPivoting zero;
  zero.setInputCloud(cloud);
  try {
    zero.reconstruct(m);
    FAIL() << "a point without a normal must be an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("point 7"), std::string::npos) << e.what();
  }
  (*cloud)[7].normal_z = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(zero.reconstruct(m), InputError);

  BallPivoting bad_radius;
  bad_radius.setInputCloud(test::makeGridCloud(5, 1.0));
  bad_radius.setRadii({1.0, -2.0});
  EXPECT_THROW(bad_radius.reconstruct(m), InputError);
  BallPivoting bad_factor;
  bad_factor.setInputCloud(test::makeGridCloud(5, 1.0));
  bad_factor.setRadiusFactors({0.0});
  EXPECT_THROW(bad_factor.reconstruct(m), InputError);
}

TEST(BallPivoting, OppositeNormalsAreNotJoined) {
  // Two parallel sheets 0.6 mm apart with normals facing away from each other: the ball
  // (r = 1) reaches across, but no triangle may mix the sheets.
  auto cloud = std::make_shared<Cloud>();
  const auto grid = test::makeGridCloud(15, 1.0);
  for (const auto& p : *grid) {
    cloud->push_back(p);
    pcl::PointNormal q = p;
    q.z = -0.6f;
    q.normal_z = -1.0f;
    cloud->push_back(q);
  }
  const TriangleMesh m = mesh(cloud, {1.0});
  for (const auto& f : m.triangles) {
    const float z = m.vertices[f[0]].z();
    EXPECT_EQ(m.vertices[f[1]].z(), z);
    EXPECT_EQ(m.vertices[f[2]].z(), z);
  }
  EXPECT_EQ(m.triangles.size(), 2u * 2u * 14u * 14u);
  EXPECT_EQ(analyzeTopology(m).inconsistent_edges, 0u);
}

TEST(BallPivoting, RealStereoScanMeshes) {
  DINGDENT_REQUIRE_SHARED_DATA("table_scene_mug_stereo_textured.pcd");
  pcl::PointCloud<pcl::PointXYZ> raw;
  ASSERT_EQ(pcl::io::loadPCDFile((test::sharedDataDir() / "table_scene_mug_stereo_textured.pcd").string(), raw), 0);
  auto xyz = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  std::vector<int> kept;
  raw.is_dense = false;
  pcl::removeNaNFromPointCloud(raw, *xyz, kept);
  for (auto& p : *xyz) { p.x *= 1000.0f; p.y *= 1000.0f; p.z *= 1000.0f; }
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(xyz);
  ne.setKSearch(20);
  ne.setViewPoint(0.0f, 0.0f, 0.0f);
  pcl::PointCloud<pcl::Normal> normals;
  ne.compute(normals);
  auto cloud = std::make_shared<Cloud>();
  pcl::concatenateFields(*xyz, normals, *cloud);
  auto finite = std::make_shared<Cloud>();
  for (const auto& p : *cloud)
    if (std::isfinite(p.normal_x) && std::isfinite(p.normal_y) && std::isfinite(p.normal_z)) finite->push_back(p);
  BallPivoting bpa;
  bpa.setInputCloud(finite);
  TriangleMesh m;
  bpa.reconstruct(m);
  const MeshTopology t = analyzeTopology(m);
  const double used = 1.0 - double(bpa.stats().unused_points) / double(finite->size());
  std::cout << "[ stereo   ] " << finite->size() << " points, spacing " << bpa.stats().mean_spacing << " mm, "
            << t.triangles << " triangles, area " << t.area << " mm^2, points used " << used << ", boundary edges "
            << t.boundary_edges << ", non-manifold edges " << t.non_manifold_edges << "\n";
  EXPECT_EQ(t.non_manifold_edges, 0u);
  EXPECT_EQ(t.inconsistent_edges, 0u);
  EXPECT_GT(used, 0.9);
  EXPECT_DOUBLE_EQ(geometry::orientationAgreement(m), 1.0);
}

}  // namespace
}  // namespace dingdent
