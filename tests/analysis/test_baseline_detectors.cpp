// The two per-vertex detectors (analysis.curvature, analysis.residual): each finds a clear dent on
// a small grid and nothing on a flat noisy one, alone (their flagged vertices clustered as the
// stages do) and through the classification stages (the same harness as the octree).
#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <vector>

#include "dented_grid.h"
#include "dingdent/analysis/curvature_detector.h"
#include "dingdent/analysis/residual_detector.h"
#include "dingdent/analysis/robust_statistics.h"
#include "dingdent/geometry/mesh_topology.h"
#include "dingdent/geometry/vertex_adjacency.h"
#include "dingdent/pipeline/chain.h"
#include "dingdent/pipeline/chain_runner.h"
#include "dingdent/pipeline/run_context.h"
#include "dingdent/segmentation/segment_set.h"
#include "dingdent/segmentation/vertex_clusters.h"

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

// The stages' clustering with their defaults: 2 mean edges, 10 vertices, 3 ring steps.
segmentation::SegmentSet segmentsOf(const geometry::TriangleMesh& mesh, const std::vector<std::vector<std::uint32_t>>& sets,
                                    const geometry::VertexAdjacency* adjacency = nullptr) {
  const auto clusters = segmentation::clusterVertexSets(mesh, sets, 2.0 * geometry::meanEdgeLength(mesh), 10);
  return segmentation::segmentsFromClusters(mesh, clusters, 3, adjacency);
}
segmentation::SegmentSet curvatureSegments(analysis::CurvatureDetector& d, const geometry::TriangleMesh& mesh) {
  std::vector<std::uint32_t> flagged;
  d.compute(flagged);
  return segmentsOf(mesh, {flagged});
}
segmentation::SegmentSet residualSegments(analysis::ResidualDetector& d, const geometry::TriangleMesh& mesh,
                                          const geometry::VertexAdjacency* adjacency = nullptr) {
  std::vector<std::uint32_t> above, below;
  d.compute(above, below);
  return segmentsOf(mesh, {above, below}, adjacency);
}

bool segmentHolds(const segmentation::Segment& s, std::uint32_t v) { return std::binary_search(s.vertices.begin(), s.vertices.end(), v); }

// The chain a baseline runs in: the baseline, then the default classification and bounds.
report::DeformationList runThroughClassification(const std::string& baseline, const geometry::TriangleMesh::Ptr& mesh,
                                                 std::string* rejections = nullptr) {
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
  if (rejections && context.data.rejected)
    for (const auto& r : *context.data.rejected) *rejections += r.reason + "\n";
  return context.data.deformations ? *context.data.deformations : report::DeformationList{};
}
}  // namespace

TEST(RobustSpread, MedianAndScaledMad) {
  const auto s = analysis::robustSpread({1, 2, 3, 4, 100, std::nan("")});
  EXPECT_DOUBLE_EQ(s.median, 3.0);
  EXPECT_NEAR(s.sigma, 1.4826 * 1.0, 1e-12);
}

TEST(CurvatureDetector, FindsTheDentAndNothingOnAFlatNoisyGrid) {
  const auto dented = dentedGrid();
  analysis::CurvatureDetector d;
  d.setInputMesh(dented);
  d.setRadius(5.0);
  const segmentation::SegmentSet set = curvatureSegments(d, *dented);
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
  const segmentation::SegmentSet none = curvatureSegments(d, *flat);
  for (const auto& seg : none.segments) EXPECT_LT(seg.vertices.size(), 40u) << "a large segment on a flat panel";
}

TEST(ResidualDetector, FindsTheDentAndNothingOnAFlatNoisyGrid) {
  const auto dented = dentedGrid();
  analysis::ResidualDetector d;
  d.setInputMesh(dented);
  d.setFitRadius(40.0);
  const segmentation::SegmentSet set = residualSegments(d, *dented);
  ASSERT_EQ(set.segments.size(), 1u);
  EXPECT_TRUE(segmentHolds(set.segments[0], vertexNear(*dented, 60.0f, 60.0f)));
  EXPECT_NEAR(d.stats().noise_sigma_mm, 0.02, 0.01);
  // The residual at the centre is close to the dent's depth, below the reference.
  EXPECT_LT(d.residuals()[vertexNear(*dented, 60.0f, 60.0f)], -0.7);

  const auto flat = flatNoisyGrid();
  d.setInputMesh(flat);
  const segmentation::SegmentSet none = residualSegments(d, *flat);
  EXPECT_TRUE(none.segments.empty()) << none.segments.size() << " segments on a flat panel";
}

// A 0.12 mm dent on the quiet third of a panel whose rest is ten times as noisy (a rough
// background, a noisier part of the scan): the whole mesh's sigma hides it; the dent's own
// neighbourhood's finds it, and the rough part, whose own sigma is above the mesh's, keeps
// the mesh's threshold (about as many flagged as with one figure, not more).
namespace {
// The residual detector over 40 mm on `mesh`, one option set by `configure`: what it flags.
struct ResidualFlags {
  std::vector<std::uint32_t> above, below;
  analysis::ResidualStats stats;
};
ResidualFlags residualFlags(const geometry::TriangleMesh::Ptr& mesh,
                            const std::function<void(analysis::ResidualDetector&)>& configure) {
  analysis::ResidualDetector d;
  d.setInputMesh(mesh);
  d.setFitRadius(40.0);
  configure(d);
  ResidualFlags out;
  d.compute(out.above, out.below);
  out.stats = d.stats();
  return out;
}
}  // namespace

TEST(ResidualDetector, EachPartOfTheScanIsJudgedByItsOwnNoise) {
  auto mesh = std::make_shared<geometry::TriangleMesh>(makeDeformedGrid(241, kH, {Bump{40.0f, 120.0f, 24.0f, -0.12f}}, 0.01f));
  std::mt19937 rng(11);
  std::normal_distribution<float> rough(0.0f, 0.1f);
  for (auto& v : mesh->vertices)
    if (v.x() > 90.0f) v.z() += rough(rng);
  auto flaggedNearDent = [&](bool local) {
    const ResidualFlags f = residualFlags(mesh, [&](analysis::ResidualDetector& d) { d.setLocalNoise(local); });
    std::size_t near_dent = 0, on_rough = 0;
    for (std::uint32_t v : f.below) {
      near_dent += std::hypot(mesh->vertices[v].x() - 40.0f, mesh->vertices[v].y() - 120.0f) < 8.0f;
      on_rough += mesh->vertices[v].x() > 100.0f;
    }
    return std::make_pair(near_dent, on_rough);
  };
  const auto global = flaggedNearDent(false), local = flaggedNearDent(true);
  EXPECT_EQ(global.first, 0u) << "the whole mesh's sigma should hide a dent 12 x the quiet part's noise";
  EXPECT_GE(local.first, 20u) << "the dent's own neighbourhood's noise should find it";
  EXPECT_LE(static_cast<double>(local.second), 1.1 * static_cast<double>(global.second) + 5.0)
      << "the rough part should keep the whole mesh's threshold";
}

// A 0.07 mm dent (7 x the panel's noise) on a quiet square 30 mm wide amid a ribbed design
// area (ribs 6 mm apart, 0.03 mm high) that fills the rest of its 40 mm fit disc, which no
// quadric over the disc follows. The disc's scatter takes in the ribs' misfit and hides the
// dent; the scatter just around it (its cell and the 26 next to it, the quiet square) is the
// panel's own noise and finds it. On the ribs the two read alike: no more flagged there.
TEST(ResidualDetector, ADentAmidADesignAreaIsJudgedByTheNoiseJustAroundIt) {
  const Eigen::Vector2f dent(85.0f, 85.0f);  // the middle of the cells [70, 100) x [70, 100)
  auto mesh = std::make_shared<geometry::TriangleMesh>(makeDeformedGrid(171, kH, {Bump{dent.x(), dent.y(), 10.0f, -0.07f}}, 0.01f));
  const auto quiet = [&](const Eigen::Vector3f& v) { return std::abs(v.x() - dent.x()) < 15.0f && std::abs(v.y() - dent.y()) < 15.0f; };
  for (auto& v : mesh->vertices)
    if (!quiet(v)) v.z() += 0.03f * std::sin(2.0f * static_cast<float>(M_PI) * v.x() / 6.0f);
  auto flagged = [&](bool near) {
    const ResidualFlags f = residualFlags(mesh, [&](analysis::ResidualDetector& d) { d.setNearNoise(near); });
    std::size_t at_dent = 0, on_ribs = 0;
    for (std::uint32_t v : f.below) at_dent += (mesh->vertices[v].head<2>() - dent).norm() < 3.0f;
    for (const auto* list : {&f.above, &f.below})
      for (std::uint32_t v : *list) on_ribs += !quiet(mesh->vertices[v]);
    return std::make_pair(at_dent, on_ribs);
  };
  const auto disc = flagged(false), near = flagged(true);
  EXPECT_EQ(disc.first, 0u) << "the fit disc's scatter should hide the dent";
  EXPECT_GE(near.first, 8u) << "the noise just around the dent should find it (of ~28 vertices within 3 mm)";
  EXPECT_LE(static_cast<double>(near.second), 1.1 * static_cast<double>(disc.second) + 5.0);
}

TEST(ResidualDetector, ASharedAdjacencyGivesTheSameSegments) {
  const auto dented = dentedGrid();
  auto run = [&](bool shared) {
    analysis::ResidualDetector d;
    d.setInputMesh(dented);
    d.setFitRadius(40.0);
    const geometry::VertexAdjacency adjacency = geometry::buildVertexAdjacency(*dented);
    return residualSegments(d, *dented, shared ? &adjacency : nullptr);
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

// clusterVertices as it was: PCL's EuclideanClusterExtraction over a sorted k-d tree.
std::vector<std::vector<std::uint32_t>> pclClusters(const geometry::TriangleMesh& mesh, const std::vector<std::uint32_t>& flagged,
                                                    double tolerance, std::size_t min_points) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (std::uint32_t v : flagged) cloud->push_back(pcl::PointXYZ(mesh.vertices[v].x(), mesh.vertices[v].y(), mesh.vertices[v].z()));
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(cloud);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(tolerance);
  ec.setMinClusterSize(static_cast<pcl::uindex_t>(std::max<std::size_t>(1, min_points)));
  ec.setMaxClusterSize(static_cast<pcl::uindex_t>(flagged.size()));
  ec.setSearchMethod(tree);
  ec.setInputCloud(cloud);
  std::vector<pcl::PointIndices> clusters;
  ec.extract(clusters);
  std::vector<std::vector<std::uint32_t>> out;
  for (const auto& c : clusters) {
    std::vector<std::uint32_t> m;
    for (int i : c.indices) m.push_back(flagged[static_cast<std::size_t>(i)]);
    std::sort(m.begin(), m.end());
    out.push_back(std::move(m));
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.size() != b.size() ? a.size() > b.size() : a.front() < b.front();
  });
  return out;
}

TEST(ClusterVertices, TheGridGivesPclsEuclideanClusters) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::normal_distribution<float> noise(0.0f, 0.05f);
  geometry::TriangleMesh mesh;
  // Jittered sheet far from the origin, a perfect 0.5 mm grid (pairs at exactly a tolerance
  // apart), sparse scatter and tight blobs.
  for (int i = 0; i < 40000; ++i)
    mesh.vertices.emplace_back(900.0f + 100.0f * u(rng), -400.0f + 100.0f * u(rng), 20.0f + noise(rng));
  for (int i = 0; i < 2500; ++i) mesh.vertices.emplace_back(0.5f * float(i % 50), 0.5f * float(i / 50), 0.0f);
  for (int i = 0; i < 3000; ++i) mesh.vertices.emplace_back(300.0f * u(rng), 300.0f * u(rng), 50.0f * u(rng));
  for (int b = 0; b < 20; ++b)
    for (int i = 0; i < 50; ++i) mesh.vertices.emplace_back(float(b) * 10.0f + u(rng), -100.0f + u(rng), u(rng));
  std::vector<std::uint32_t> all(mesh.vertices.size()), some;
  for (std::uint32_t v = 0; v < all.size(); ++v) {
    all[v] = v;
    if (v % 3 != 1) some.push_back(v);
  }
  for (double tol : {0.3, 0.5, 1.0, 2.0})
    for (std::size_t min_points : {std::size_t(1), std::size_t(10)})
      for (const auto* flagged : {&all, &some})
        EXPECT_EQ(segmentation::clusterVertices(mesh, *flagged, tol, min_points), pclClusters(mesh, *flagged, tol, min_points))
            << "tolerance " << tol << ", min " << min_points << ", " << flagged->size() << " flagged";
  // Duplicates (two vertices at one place): PCL's own search order decides, as before.
  mesh.vertices.push_back(mesh.vertices[7]);
  mesh.vertices.push_back(mesh.vertices[40010]);
  all.push_back(static_cast<std::uint32_t>(mesh.vertices.size() - 2));
  all.push_back(static_cast<std::uint32_t>(mesh.vertices.size() - 1));
  EXPECT_EQ(segmentation::clusterVertices(mesh, all, 0.5, 3), pclClusters(mesh, all, 0.5, 3));
  EXPECT_TRUE(segmentation::clusterVertices(mesh, {}, 0.5, 3).empty());
}

TEST(BaselineStages, EndInTheSameClassificationAndBounds) {
  for (const std::string stage : {"analysis.curvature", "analysis.residual"}) {
    SCOPED_TRACE(stage);
    std::string rejections;
    const auto found = runThroughClassification(stage, dentedGrid(), &rejections);
    ASSERT_EQ(found.size(), 1u) << "rejected:\n" << rejections;
    EXPECT_EQ(found[0].type, report::DeformationType::Dent);
    EXPECT_NEAR(found[0].centroid.x(), 60.0, 2.0);
    EXPECT_NEAR(found[0].centroid.y(), 60.0, 2.0);
    EXPECT_NEAR(found[0].depth_mm, 1.0, 0.3);
    EXPECT_TRUE(runThroughClassification(stage, flatNoisyGrid()).empty());
  }
}

namespace {
// A step 3 mm high rising smoothly (a smoothstep) over `rise` mm from x = `start`.
void addStep(geometry::TriangleMesh& mesh, float start, float rise) {
  for (auto& v : mesh.vertices) {
    const float t = std::clamp((v.x() - start) / rise, 0.0f, 1.0f);
    v.z() += 3.0f * t * t * (3.0f - 2.0f * t);
  }
}
// The character line of the next two tests: the step from x = 45 mm over 20 mm, and a dent
// 14 mm wide, 0.4 mm deep, 10 mm beyond its top at (75, 60).
geometry::TriangleMesh::Ptr stepBesideDent() {
  auto mesh = std::make_shared<geometry::TriangleMesh>(makeDeformedGrid(241, kH, {Bump{75.0f, 60.0f, 14.0f, -0.4f}}, 0.01f));
  addStep(*mesh, 45.0f, 20.0f);
  return mesh;
}
// The largest extent of the flagged cluster (the stages' clustering) holding vertex v; -1 if none.
double extentOfClusterHolding(const geometry::TriangleMesh& mesh, const std::vector<std::uint32_t>& above,
                              const std::vector<std::uint32_t>& below, std::uint32_t v) {
  for (const auto& cluster : segmentation::clusterVertexSets(mesh, {above, below}, 2.0, 5))
    if (std::binary_search(cluster.begin(), cluster.end(), v)) {
      Eigen::AlignedBox3f box;
      for (std::uint32_t u : cluster) box.extend(mesh.vertices[u]);
      return static_cast<double>(box.sizes().maxCoeff());
    }
  return -1.0;
}
}  // namespace

// A character line (a step 3 mm high over 20 mm) with a shallow dent beside it: a quadric over
// 40 mm cannot follow the step, so the fits that reach it leave a band of misfit along it and
// the dent's flagged vertices join that band into one region far wider than any deformation
// (rejected as too wide: the dent is lost). The fine reference (20 mm) follows the step where
// the large one scatters twice as much: the dent stands alone, its own size.
TEST(ResidualDetector, BesideADesignLineTheFineReferenceKeepsTheDentApart) {
  const auto mesh = stepBesideDent();
  const std::uint32_t centre = vertexNear(*mesh, 75.0f, 60.0f);
  auto dentRegionExtent = [&](double fine_scale) {
    const ResidualFlags f = residualFlags(mesh, [&](analysis::ResidualDetector& d) { d.setFineScale(fine_scale); });
    return extentOfClusterHolding(*mesh, f.above, f.below, centre);
  };
  const double coarse = dentRegionExtent(0.0), fine = dentRegionExtent(0.5);
  EXPECT_GT(coarse, 60.0) << "with the large reference alone the dent should merge with the step's misfit";
  EXPECT_GT(fine, 8.0) << "the fine reference should still flag the dent";
  EXPECT_LT(fine, 20.0) << "with the fine reference the dent should stand alone";
}

// The same step and dent at one scale: with adaptive windows the cells beside the step are
// measured against a disc on their own side of it (the one that keeps nearly all its points),
// so the step's band of misfit narrows to the step itself and the dent stands alone.
TEST(ResidualDetector, AdaptiveWindowsKeepTheDentApartFromTheStep) {
  const auto mesh = stepBesideDent();
  const std::uint32_t centre = vertexNear(*mesh, 75.0f, 60.0f);
  auto dentRegion = [&](bool adaptive, std::size_t* flagged_far_from_step) {
    const ResidualFlags f = residualFlags(mesh, [&](analysis::ResidualDetector& d) { d.setAdaptiveWindows(adaptive); });
    if (adaptive) {
      EXPECT_GT(f.stats.cells_on_neighbour_disc, 0u) << "the cells beside the step should take a neighbour's disc";
    } else {
      EXPECT_EQ(f.stats.cells_on_neighbour_disc, 0u);
    }
    *flagged_far_from_step = 0;
    for (const auto* set : {&f.above, &f.below})
      for (std::uint32_t v : *set) {
        const float x = mesh->vertices[v].x(), y = mesh->vertices[v].y();
        if ((x < 35.0f || x > 75.0f) && std::hypot(x - 75.0f, y - 60.0f) > 16.0f) ++*flagged_far_from_step;
      }
    return extentOfClusterHolding(*mesh, f.above, f.below, centre);
  };
  std::size_t far_own = 0, far_adaptive = 0;
  const double own = dentRegion(false, &far_own), adaptive = dentRegion(true, &far_adaptive);
  EXPECT_GT(own, 60.0) << "with each cell's own disc the dent should merge with the step's misfit";
  EXPECT_GT(adaptive, 8.0) << "adaptive windows should still flag the dent";
  EXPECT_LT(adaptive, 20.0) << "with adaptive windows the dent should stand alone";
  EXPECT_LT(far_adaptive, far_own / 4 + 1) << "the step's band of misfit should narrow (" << far_own << " vertices flagged away from it with the own discs)";
}

// The stage's option reaches the detector: on a stepped panel, analysis.residual with
// adaptive_windows reports cells measured against a neighbour's disc; with its default, none.
TEST(ResidualStage, AdaptiveWindowsIsTheStagesOptionAndIsReported) {
  auto mesh = std::make_shared<geometry::TriangleMesh>(makeDeformedGrid(161, kH, {}, 0.01f));
  addStep(*mesh, 70.0f, 10.0f);
  auto neighbourCells = [&](const std::string& option) {
    const pipeline::Chain chain = pipeline::loadChainText("- type: analysis.residual\n" + option, "residual.yaml");
    pipeline::RunContext context;
    context.input_path = "stepped.ply";
    context.data.mesh = mesh;
    context.min_size_mm = 10.0;
    context.max_size_mm = 40.0;
    const auto records = pipeline::runChain(chain, context, true);
    return records.back().extra.at("cells_on_neighbour_disc").get<std::size_t>();
  };
  EXPECT_EQ(neighbourCells(""), 0u) << "off by default";
  EXPECT_GT(neighbourCells("  adaptive_windows: true\n"), 0u);
}
