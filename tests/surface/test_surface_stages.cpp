// The surface.* stage adapters, built from the registry with checked parameters and run on a context;
// and a YAML chain that uses them.
#include <gtest/gtest.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <map>
#include <string>

#include "dingdent/common/error.h"
#include "dingdent/geometry/mesh_topology.h"
#include "dingdent/pipeline/chain.h"
#include "dingdent/pipeline/stage_registry.h"
#include "dingdent/pipeline/run_context.h"
#include "stage_runner.h"
#include "surface_test_clouds.h"

namespace dingdent {
namespace {
using pipeline::RunContext;

using test::runStage;

RunContext gridContext(int n, double h) {
  RunContext context;
  context.data.cloud = test::makeGridCloud(n, h);
  context.data.has_normals = true;
  return context;
}

TEST(SurfaceStages, BallPivotingThenTaubin) {
  RunContext context = gridContext(30, 1.0);
  runStage("surface.ball_pivoting", context);
  ASSERT_TRUE(context.data.mesh);
  EXPECT_EQ(context.data.mesh->triangles.size(), 2u * 29u * 29u);
  ASSERT_TRUE(context.stageReport().contains("radii_mm"));
  EXPECT_NEAR(context.stageReport()["radii_mm"][0].get<double>(), 1.5, 1e-9);
  EXPECT_NEAR(context.stageReport()["radii_mm"][1].get<double>(), 3.0, 1e-9);
  const auto before = context.data.mesh;
  runStage("surface.laplacian", context, {{"iterations", "5"}});
  EXPECT_NE(context.data.mesh, before);  // a new object, the old one untouched
  EXPECT_EQ(context.data.mesh->triangles, before->triangles);
  EXPECT_EQ(context.stageReport()["method"], "taubin");
}

// On a mesh too coarse for the operator's smallest deformation the stage smooths less (here
// not at all), says so in the report, and leaves the vertices where they were.
TEST(SurfaceStages, LaplacianKeepsMinSizeDeformations) {
  RunContext context = gridContext(30, 4.0);
  runStage("surface.ball_pivoting", context);
  ASSERT_TRUE(context.data.mesh);
  auto bumped = std::make_shared<geometry::TriangleMesh>(*context.data.mesh);
  bumped->vertices[15 * 30 + 15].z() = 10.0f;  // a ding one sample wide
  context.data.mesh = bumped;
  context.min_size_mm = 10.0;
  runStage("surface.laplacian", context, {{"iterations", "5"}});
  EXPECT_EQ(context.stageReport()["iterations"], 0);
  EXPECT_EQ(context.stageReport()["iterations_asked"], 5);
  EXPECT_EQ(context.data.mesh->vertices, bumped->vertices);
  // With the floor off, the ding is smoothed away.
  context.data.mesh = bumped;
  runStage("surface.laplacian", context, {{"iterations", "5"}, {"min_size_gain", "0"}});
  EXPECT_EQ(context.stageReport()["iterations"], 5);
  EXPECT_LT(context.data.mesh->vertices[15 * 30 + 15].z(), 5.0f);
}

TEST(SurfaceStages, ExplicitRadiiAndTooSmallRadii) {
  RunContext context = gridContext(10, 1.0);
  runStage("surface.ball_pivoting", context, {{"radii", "0.8,2"}});
  EXPECT_EQ(context.data.mesh->triangles.size(), 2u * 9u * 9u);
  RunContext small = gridContext(10, 1.0);
  EXPECT_THROW(runStage("surface.ball_pivoting", small, {{"radii", "0.1"}}), InputError);
}

TEST(SurfaceStages, NeedNormalsAndMesh) {
  RunContext context = gridContext(10, 1.0);
  context.data.has_normals = false;
  EXPECT_THROW(runStage("surface.ball_pivoting", context), InputError);
  EXPECT_THROW(runStage("surface.laplacian", context), InputError);
  EXPECT_THROW(runStage("surface.laplacian", context, {{"mu", "0.3"}}), InputError);
}

TEST(SurfaceStages, ChainWithNormalsBallPivotingAndSmoothingLoads) {
  const pipeline::Chain chain = pipeline::loadChainText(
      "pipeline:\n  - type: filters.normals\n  - type: surface.ball_pivoting\n    radius_factors: [2, 4]\n"
      "  - type: surface.laplacian\n    method: laplacian\n    iterations: 3\n",
      "test");
  ASSERT_EQ(chain.stages.size(), 3u);
  EXPECT_EQ(chain.stages[1].params.getDoubleList("radius_factors"), (std::vector<double>{2.0, 4.0}));
  EXPECT_TRUE(chain.stages[1].params.isAuto("radii"));
  // Smoothing needs a mesh: a chain starting with it is refused for a point cloud input.
  const pipeline::Chain smooth_only = pipeline::loadChainText("pipeline:\n  - type: surface.laplacian\n", "test");
  EXPECT_THROW(pipeline::validateChain(smooth_only, pipeline::bits(pipeline::DataKind::Points)), InputError);
  EXPECT_NO_THROW(pipeline::validateChain(chain, pipeline::bits(pipeline::DataKind::Points)));
}

TEST(SurfaceStages, GreedyProjection) {
  RunContext context;
  context.data.cloud = test::makeCurvedPanelCloud(40.0, 30.0, 1.0, 1.0, 0.0, 300.0, 3);
  context.data.has_normals = true;
  runStage("surface.greedy_projection", context);
  ASSERT_TRUE(context.data.mesh);
  EXPECT_GT(geometry::totalArea(*context.data.mesh), 0.9 * 40.0 * 30.0);
  EXPECT_DOUBLE_EQ(geometry::orientationAgreement(*context.data.mesh), 1.0);
}

}  // namespace
}  // namespace dingdent
