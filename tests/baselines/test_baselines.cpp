// The two baseline detectors: each finds a clear dent on a small grid and nothing on a flat
// noisy one, alone and through the classification stages (the same harness as the octree).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "dented_grid.h"
#include "dingdent/baselines/curvature_detector.h"
#include "dingdent/baselines/residual_detector.h"
#include "dingdent/baselines/robust_statistics.h"
#include "dingdent/geometry/vertex_adjacency.h"
#include "dingdent/pipeline/chain.h"
#include "dingdent/pipeline/chain_runner.h"
#include "dingdent/pipeline/run_context.h"
#include "dingdent/segmentation/segment_set.h"

using namespace dingdent;
using dingdent::test::Bump;
using dingdent::test::makeDeformedGrid;

namespace {
constexpr int kN = 121;     // 120 x 120 mm at 1 mm
constexpr float kH = 1.0f;

geometry::TriangleMesh::Ptr dentedGrid() {
  return std::make_shared<geometry::TriangleMesh>(makeDeformedGrid(kN, kH, {Bump{60.0f, 60.0f, 24.0f, -1.0f}}, 0.02f));
}
geometry::TriangleMesh::Ptr flatNoisyGrid() { return std::make_shared<geometry::TriangleMesh>(makeDeformedGrid(kN, kH, {}, 0.05f)); }

std::uint32_t vertexNear(const geometry::TriangleMesh& mesh, float x, float y) {
  std::uint32_t best = 0;
  float d = 1e30f;
  for (std::uint32_t i = 0; i < mesh.vertices.size(); ++i) {
    const float e = std::hypot(mesh.vertices[i].x() - x, mesh.vertices[i].y() - y);
    if (e < d) d = e, best = i;
  }
  return best;
}

bool segmentHolds(const segmentation::Segment& s, std::uint32_t v) { return std::binary_search(s.vertices.begin(), s.vertices.end(), v); }

// The chain a baseline runs in: the baseline, then the default classification and bounds.
report::DeformationList runThroughClassification(const std::string& baseline, const geometry::TriangleMesh::Ptr& mesh) {
  const pipeline::Chain chain = pipeline::loadChainText(
      "- type: " + baseline + "\n- type: classification.weighted\n- type: classification.bounds\n", "baseline.yaml");
  pipeline::RunContext context;
  context.input_path = "grid.ply";
  context.data.mesh = mesh;
  context.min_size_mm = 10.0;
  context.max_size_mm = 40.0;
  context.viewpoint.position = Eigen::Vector3f(60.0f, 60.0f, 500.0f);
  context.viewpoint.source = "--viewpoint";
  pipeline::runChain(chain, context, true);
  return context.data.deformations ? *context.data.deformations : report::DeformationList{};
}
}  // namespace

TEST(RobustSpread, MedianAndScaledMad) {
  const auto s = baselines::robustSpread({1, 2, 3, 4, 100, std::nan("")});
  EXPECT_DOUBLE_EQ(s.median, 3.0);
  EXPECT_NEAR(s.sigma, 1.4826 * 1.0, 1e-12);
}

TEST(CurvatureDetector, FindsTheDentAndNothingOnAFlatNoisyGrid) {
  const auto dented = dentedGrid();
  baselines::CurvatureDetector d;
  d.setInputMesh(dented);
  d.setRadius(5.0);
  segmentation::SegmentSet set;
  d.compute(set);
  ASSERT_GE(set.segments.size(), 1u);
  EXPECT_EQ(set.triangle_segment.size(), dented->triangles.size());
  // The largest segment is the dent: it covers the dent's centre and lies inside its rim.
  const auto& s = set.segments.front();
  EXPECT_TRUE(segmentHolds(s, vertexNear(*dented, 60.0f, 60.0f)));
  for (std::uint32_t v : s.vertices) EXPECT_LT(std::hypot(dented->vertices[v].x() - 60.0f, dented->vertices[v].y() - 60.0f), 20.0f);
  EXPECT_FALSE(s.boundary_vertices.empty());
  for (std::uint32_t v : s.boundary_vertices) EXPECT_FALSE(segmentHolds(s, v));

  const auto flat = flatNoisyGrid();
  d.setInputMesh(flat);
  segmentation::SegmentSet none;
  d.compute(none);
  for (const auto& seg : none.segments) EXPECT_LT(seg.vertices.size(), 40u) << "a large segment on a flat panel";
}

TEST(ResidualDetector, FindsTheDentAndNothingOnAFlatNoisyGrid) {
  const auto dented = dentedGrid();
  baselines::ResidualDetector d;
  d.setInputMesh(dented);
  d.setFitRadius(40.0);
  segmentation::SegmentSet set;
  d.compute(set);
  ASSERT_EQ(set.segments.size(), 1u);
  EXPECT_TRUE(segmentHolds(set.segments[0], vertexNear(*dented, 60.0f, 60.0f)));
  EXPECT_NEAR(d.stats().noise_sigma_mm, 0.02, 0.01);
  // The residual at the centre is close to the dent's depth, below the reference.
  EXPECT_LT(d.residuals()[vertexNear(*dented, 60.0f, 60.0f)], -0.7);

  const auto flat = flatNoisyGrid();
  d.setInputMesh(flat);
  segmentation::SegmentSet none;
  d.compute(none);
  EXPECT_TRUE(none.segments.empty()) << none.segments.size() << " segments on a flat panel";
}

TEST(ResidualDetector, ASharedAdjacencyGivesTheSameSegments) {
  const auto dented = dentedGrid();
  auto run = [&](bool shared) {
    baselines::ResidualDetector d;
    d.setInputMesh(dented);
    d.setFitRadius(40.0);
    if (shared) d.setAdjacency(std::make_shared<const geometry::VertexAdjacency>(geometry::buildVertexAdjacency(*dented)));
    segmentation::SegmentSet set;
    d.compute(set);
    return set;
  };
  const auto own = run(false), shared = run(true);
  ASSERT_EQ(own.segments.size(), shared.segments.size());
  ASSERT_FALSE(own.segments.empty());
  EXPECT_EQ(own.triangle_segment, shared.triangle_segment);
  for (std::size_t i = 0; i < own.segments.size(); ++i) {
    EXPECT_EQ(own.segments[i].triangles, shared.segments[i].triangles);
    EXPECT_EQ(own.segments[i].vertices, shared.segments[i].vertices);
    EXPECT_EQ(own.segments[i].boundary_vertices, shared.segments[i].boundary_vertices);
    EXPECT_EQ(own.segments[i].touches_mesh_border, shared.segments[i].touches_mesh_border);
  }
}

TEST(BaselineStages, EndInTheSameClassificationAndBounds) {
  for (const std::string stage : {"analysis.curvature", "analysis.residual"}) {
    SCOPED_TRACE(stage);
    const auto found = runThroughClassification(stage, dentedGrid());
    ASSERT_EQ(found.size(), 1u);
    EXPECT_EQ(found[0].type, report::DeformationType::Dent);
    EXPECT_NEAR(found[0].centroid.x(), 60.0, 2.0);
    EXPECT_NEAR(found[0].centroid.y(), 60.0, 2.0);
    EXPECT_NEAR(found[0].depth_mm, 1.0, 0.3);
    EXPECT_TRUE(runThroughClassification(stage, flatNoisyGrid()).empty());
  }
}
