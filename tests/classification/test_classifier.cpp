#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "dented_grid.h"
#include "dingdent/analysis/octree_analysis.h"
#include "dingdent/classification/deformation_bounds.h"
#include "dingdent/classification/deformation_classifier.h"
#include "dingdent/segmentation/blob_segmentation.h"

using namespace dingdent;
using namespace dingdent::classification;

namespace {
// The whole detection on a grid: analysis with the auto threshold, blobs, measurements.
std::vector<SegmentMeasurement> measureAll(std::shared_ptr<geometry::TriangleMesh> mesh, double min_size, double max_size,
                                           int level_offset = 0) {
  auto result = std::make_shared<analysis::OctreeAnalysisResult>();
  analysis::OctreeAnalysis oa;
  oa.setInputMesh(mesh);
  oa.setSizeRange(min_size, max_size);
  oa.compute(*result);
  auto segments = std::make_shared<segmentation::SegmentSet>();
  segmentation::BlobSegmentation blobs;
  blobs.setInputMesh(mesh);
  blobs.setAnalysis(result);
  blobs.setLevelOffset(level_offset);
  blobs.compute(*segments);
  DeformationClassifier classifier;
  classifier.setInputMesh(mesh);
  classifier.setSegments(segments);
  std::vector<SegmentMeasurement> out;
  classifier.compute(out);
  return out;
}

// The measurement whose centroid is nearest (x, y).
const SegmentMeasurement* nearest(const std::vector<SegmentMeasurement>& ms, double x, double y) {
  const SegmentMeasurement* best = nullptr;
  double best_d = 1e9;
  for (const auto& m : ms) {
    const double d = std::hypot(m.centroid.x() - x, m.centroid.y() - y);
    if (d < best_d) best_d = d, best = &m;
  }
  return best;
}
}  // namespace

TEST(PlaneFit, RecoversATiltedPlaneAndItsNoise) {
  std::mt19937 rng(2);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::uniform_real_distribution<double> pos(-20, 20);
  const Eigen::Vector3d n = Eigen::Vector3d(0.2, -0.1, 1.0).normalized();
  const Eigen::Vector3d u = n.unitOrthogonal(), w = n.cross(u);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 4000; ++i) pts.push_back(Eigen::Vector3d(1, 2, 3) + pos(rng) * u + pos(rng) * w + noise(rng) * n);
  const PlaneFit fit = fitPlane(pts);
  ASSERT_TRUE(fit.valid);
  EXPECT_GT(std::abs(fit.normal.dot(n)), 0.9999);
  EXPECT_NEAR(fit.robust_sigma, 0.05, 0.005);
  EXPECT_NEAR(fit.rms, 0.05, 0.005);
  EXPECT_FALSE(fitPlane({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}}).valid) << "collinear";
  EXPECT_FALSE(fitPlane({{0, 0, 0}, {1, 0, 0}}).valid);
}

TEST(DeformationClassifier, DentAndDingOnANoisyPanelAreTypedMeasuredAndCertain) {
  auto mesh = std::make_shared<geometry::TriangleMesh>(
      test::makeDeformedGrid(161, 0.5f, {{25, 40, 20, -1.0f}, {55, 40, 16, 0.8f}}, 0.02f));
  const auto ms = measureAll(mesh, 10, 30);
  const SegmentMeasurement* dent = nearest(ms, 25, 40);
  const SegmentMeasurement* ding = nearest(ms, 55, 40);
  ASSERT_TRUE(dent && ding && dent != ding);
  EXPECT_EQ(dent->weighted_type, report::DeformationType::Dent);
  EXPECT_EQ(ding->weighted_type, report::DeformationType::Ding);
  EXPECT_NEAR(dent->depth_mm, 1.0, 0.1);
  EXPECT_NEAR(ding->depth_mm, 0.8, 0.1);
  EXPECT_NEAR(std::hypot(dent->centroid.x() - 25, dent->centroid.y() - 40), 0.0, 1.5) << "marks the deepest part";
  EXPECT_NEAR(dent->width_mm, 20.0, 3.0) << "twice the width at half depth: a cosine bell's diameter";
  EXPECT_NEAR(ding->width_mm, 16.0, 3.0);
  EXPECT_EQ(dent->surround_coverage, 1.0);
  // The box is the dent's (20 mm across), not its segment's.
  EXPECT_NEAR(dent->bbox_max.x() - dent->bbox_min.x(), 20.0, 4.0);
  EXPECT_NEAR(dent->bbox_max.y() - dent->bbox_min.y(), 20.0, 4.0);
  EXPECT_LT(dent->bbox_min.z(), -0.9);
  EXPECT_GT(dent->height_mm / dent->width_mm, 0.6) << "round";
  EXPECT_GT(dent->weighted_certainty, 0.9);
  EXPECT_GT(ding->weighted_certainty, 0.9);
  EXPECT_GT(dent->plane.normal.z(), 0.99) << "toward the outside";
  EXPECT_NEAR(dent->noise_mm, 0.02, 0.01);
  EXPECT_GT(dent->area_mm2, 50.0);
}

TEST(DeformationClassifier, UndamagedSurfaceInsideASegmentPullsOnlyThePointCountTowardAHalf) {
  // A hand-made segment: a small dent and much flat, noisy surface around it (as coarse
  // segmentation voxels give); the ring beyond it is the reference.
  auto mesh = std::make_shared<geometry::TriangleMesh>(test::makeDeformedGrid(161, 0.5f, {{40, 40, 10, -0.6f}}, 0.05f));
  auto set = std::make_shared<segmentation::SegmentSet>();
  segmentation::Segment seg;
  seg.id = 1;
  for (std::size_t t = 0; t < mesh->triangles.size(); ++t) {
    const Eigen::Vector3f c = mesh->centroid(t);
    const float r = std::hypot(c.x() - 40, c.y() - 40);
    if (r < 15) seg.triangles.push_back(static_cast<std::uint32_t>(t));
    for (int k = 0; k < 3 && r < 15; ++k) seg.vertices.push_back(static_cast<std::uint32_t>(mesh->triangles[t][k]));
    for (int k = 0; k < 3 && r >= 15 && r < 20; ++k) seg.boundary_vertices.push_back(static_cast<std::uint32_t>(mesh->triangles[t][k]));
  }
  for (auto* v : {&seg.vertices, &seg.boundary_vertices}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
  set->segments.push_back(seg);
  DeformationClassifier classifier;
  classifier.setInputMesh(mesh);
  classifier.setSegments(set);
  std::vector<SegmentMeasurement> ms;
  classifier.compute(ms);
  ASSERT_EQ(ms.size(), 1u);
  EXPECT_EQ(ms[0].weighted_type, report::DeformationType::Dent);
  EXPECT_LT(ms[0].point_count_certainty, 0.75) << ms[0].points_above << " above, " << ms[0].points_below << " below";
  EXPECT_GT(ms[0].weighted_certainty, 0.9);
  EXPECT_NEAR(ms[0].depth_mm, 0.6, 0.12);
  EXPECT_NEAR(ms[0].width_mm, 10.0, 2.0) << "the dent's diameter, not the segment's";
}

namespace {
// A hand-made segment: the triangles whose centroid lies within `inside` of (cx, cy), its ring
// the vertices of those between `inside` and `ring`.
std::shared_ptr<segmentation::SegmentSet> discSegment(const geometry::TriangleMesh& mesh, float cx, float cy, float inside,
                                                      float ring) {
  segmentation::Segment seg;
  seg.id = 1;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3f c = mesh.centroid(t);
    const float r = std::hypot(c.x() - cx, c.y() - cy);
    if (r < inside) seg.triangles.push_back(static_cast<std::uint32_t>(t));
    auto& to = r < inside ? seg.vertices : seg.boundary_vertices;
    for (int k = 0; k < 3 && r < ring; ++k) to.push_back(static_cast<std::uint32_t>(mesh.triangles[t][k]));
  }
  for (auto* v : {&seg.vertices, &seg.boundary_vertices}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
  auto set = std::make_shared<segmentation::SegmentSet>();
  set->segments.push_back(seg);
  return set;
}
}  // namespace

TEST(DeformationClassifier, ADesignLineContinuesOnBothSidesOfItsPieceAnIsolatedDentDoesNot) {
  // A V-groove 1 mm deep and 4 mm wide along x at y = 40 (a crease), and a dent as deep and 16
  // mm across elsewhere; a segment holding a piece of the groove is measured like any other.
  auto mesh = std::make_shared<geometry::TriangleMesh>(test::makeDeformedGrid(161, 0.5f, {{25, 15, 16, -1.0f}}, 0.02f));
  for (auto& v : mesh->vertices) v.z() -= std::max(0.0f, 1.0f - std::abs(v.y() - 40.0f) / 2.0f);
  DeformationClassifier classifier;
  classifier.setInputMesh(mesh);
  classifier.setMaxWidth(45.0);  // as classification.weighted sets it for --max-size 30
  classifier.setSegments(discSegment(*mesh, 50, 40, 8, 12));
  std::vector<SegmentMeasurement> line;
  classifier.compute(line);
  ASSERT_FALSE(line.empty());
  EXPECT_TRUE(line[0].problem.empty()) << line[0].problem;
  EXPECT_EQ(line[0].weighted_type, report::DeformationType::Dent);
  EXPECT_GT(line[0].continuation, 0.7) << "the groove goes on beyond both sides of the piece";

  classifier.setSegments(discSegment(*mesh, 25, 15, 10, 14));
  std::vector<SegmentMeasurement> dent;
  classifier.compute(dent);
  ASSERT_FALSE(dent.empty());
  EXPECT_TRUE(dent[0].problem.empty()) << dent[0].problem;
  EXPECT_NEAR(dent[0].depth_mm, 1.0, 0.15);
  EXPECT_LT(dent[0].continuation, 0.2) << "the noise's extremes over the depth";
}

TEST(DeformationClassifier, ASegmentOnTheScansBorderHasSurfaceOnOneSideOnly) {
  // A dent cut by the edge of the scan: half of it, and half of its surroundings, are missing.
  auto mesh = std::make_shared<geometry::TriangleMesh>(test::makeDeformedGrid(121, 0.5f, {{2, 30, 20, -1.0f}, {35, 30, 20, -1.0f}}, 0.01f));
  const auto ms = measureAll(mesh, 10, 30);
  const SegmentMeasurement* cut = nearest(ms, 2, 30);
  const SegmentMeasurement* whole = nearest(ms, 35, 30);
  ASSERT_TRUE(cut && whole && cut != whole);
  EXPECT_LT(cut->surround_coverage, 0.9);
  EXPECT_EQ(whole->surround_coverage, 1.0);
  const auto b = DeformationBounds::fromSizeRange(10, 30);
  EXPECT_NE(b.rejectionReason(*cut).find("border"), std::string::npos);
  EXPECT_EQ(b.rejectionReason(*whole), "");
}

TEST(DeformationClassifier, TheWidestKeptIsAHammerBlowOfTheLargestSizeAskedFor) {
  // A cosine dent 1.2 x --max-size across reads 1.2 x at half depth (a hammer blow of the
  // largest size reads 1.25 x): kept by its width; one 1.4 x across, as wide as the piece of a
  // design line beside a dent often reads, is rejected for it. With the bound at 1.5 x (before
  // session 12) both were kept.
  auto mesh = std::make_shared<geometry::TriangleMesh>(
      test::makeDeformedGrid(241, 0.5f, {{30, 60, 36, -1.0f}, {85, 60, 42, -1.2f}}, 0.01f));
  const auto ms = measureAll(mesh, 10, 30);
  const SegmentMeasurement* kept = nearest(ms, 30, 60);
  const SegmentMeasurement* wide = nearest(ms, 85, 60);
  ASSERT_TRUE(kept && wide && kept != wide);
  EXPECT_NEAR(kept->width_mm, 36.0, 2.0);
  EXPECT_NEAR(wide->width_mm, 42.0, 2.0);
  const auto b = DeformationBounds::fromSizeRange(10, 30);
  EXPECT_DOUBLE_EQ(b.max_diameter_mm, 39.0);
  EXPECT_EQ(b.rejectionReason(*kept).find("wide"), std::string::npos) << b.rejectionReason(*kept);
  EXPECT_NE(b.rejectionReason(*wide).find("above the largest diameter 39.0 mm"), std::string::npos)
      << b.rejectionReason(*wide);
}

// A grid n x n vertices h apart over z = 0, dented at (cx, cy) by depth x profile(r / radius).
template <class Profile>
geometry::TriangleMesh gridDentedBy(int n, float h, float cx, float cy, float radius, float depth, Profile profile) {
  geometry::TriangleMesh mesh = test::makeDeformedGrid(n, h, {}, 0.01f);
  for (auto& v : mesh.vertices) {
    const double r = std::hypot(v.x() - cx, v.y() - cy) / radius;
    if (r < 1.0) v.z() -= static_cast<float>(depth * profile(r));
  }
  return mesh;
}

TEST(DeformationClassifier, TheReportedWidthIsTheDiameterWhateverTheProfile) {
  // The corpus's flat-bottomed and Gaussian profiles (synth/deformation.cpp), 30 mm across:
  // twice the full width at half depth reads them 1.47 x and 0.78 x (the size bounds allow
  // for it); the width reported, from the footprint at 0.15 of the depth as a cosine bell's,
  // 1.20 x and 0.84 x: within 20%, and nearer the diameter.
  const auto flat = [](double r) { return (1.0 - r * r * r * r) * (1.0 - r * r * r * r); };
  const auto gaussian = [](double r) {
    const double tail = std::exp(-4.5);
    return (std::exp(-4.5 * r * r) - tail * (1.0 + 4.5 * (1.0 - r * r))) / (1.0 - 5.5 * tail);
  };
  for (const bool is_flat : {true, false}) {
    auto mesh = std::make_shared<geometry::TriangleMesh>(
        is_flat ? gridDentedBy(241, 0.5f, 60, 60, 15, 1.0f, flat) : gridDentedBy(241, 0.5f, 60, 60, 15, 1.0f, gaussian));
    const SegmentMeasurement* m = nearest(measureAll(mesh, 10, 40), 60, 60);
    ASSERT_NE(m, nullptr);
    EXPECT_NEAR(m->width_mm, is_flat ? 44.0 : 23.4, 3.0) << (is_flat ? "flat" : "gaussian") << ": at half depth";
    EXPECT_NEAR(m->reportedWidth(), 30.0, 6.5) << (is_flat ? "flat" : "gaussian");
    EXPECT_LT(std::abs(m->reportedWidth() - 30.0), std::abs(m->width_mm - 30.0)) << (is_flat ? "flat" : "gaussian");
    EXPECT_NEAR(m->toDeformation(CertaintyMethod::Weighted).width_mm, m->reportedWidth(), 1e-9);
  }
}

TEST(DeformationClassifier, TheOutsideDecidesDingVersusDent) {
  auto mesh = std::make_shared<geometry::TriangleMesh>(test::makeDeformedGrid(121, 0.5f, {{30, 30, 20, -1.0f}}, 0.01f));
  const auto up = measureAll(mesh, 10, 30);
  for (auto& f : mesh->triangles) std::swap(f[1], f[2]);  // now the outside is -z
  const auto down = measureAll(mesh, 10, 30);
  ASSERT_NE(nearest(up, 30, 30), nullptr);
  ASSERT_NE(nearest(down, 30, 30), nullptr);
  EXPECT_EQ(nearest(up, 30, 30)->weighted_type, report::DeformationType::Dent);
  EXPECT_EQ(nearest(down, 30, 30)->weighted_type, report::DeformationType::Ding);
  EXPECT_EQ(nearest(down, 30, 30)->point_count_type, report::DeformationType::Ding);
}

TEST(DeformationClassifier, AFlatPanelHasNoConfidentDeformation) {
  auto mesh = std::make_shared<geometry::TriangleMesh>(test::makeDeformedGrid(121, 0.5f, {}, 0.02f));
  const auto ms = measureAll(mesh, 10, 30);
  const auto b = DeformationBounds::fromSizeRange(10, 30);
  for (const auto& m : ms) EXPECT_NE(b.rejectionReason(m), "") << "noise segment at " << m.centroid.transpose();
}

TEST(DeformationClassifier, ASharedAdjacencyGivesTheSameMeasurementsAsItsOwn) {
  auto mesh = std::make_shared<geometry::TriangleMesh>(
      test::makeDeformedGrid(161, 0.5f, {{25, 40, 20, -1.0f}, {55, 40, 16, 0.8f}, {60, 60, 8, -0.5f}}, 0.02f));
  auto result = std::make_shared<analysis::OctreeAnalysisResult>();
  analysis::OctreeAnalysis oa;
  oa.setInputMesh(mesh);
  oa.setSizeRange(5, 30);
  oa.compute(*result);
  auto segments = std::make_shared<segmentation::SegmentSet>();
  segmentation::BlobSegmentation blobs;
  blobs.setInputMesh(mesh);
  blobs.setAnalysis(result);
  blobs.compute(*segments);
  ASSERT_GE(segments->segments.size(), 2u);
  auto measure = [&](bool shared) {
    DeformationClassifier classifier;
    classifier.setInputMesh(mesh);
    classifier.setSegments(segments);
    classifier.setSmoothing(0.4);
    if (shared) classifier.setAdjacency(std::make_shared<const geometry::VertexAdjacency>(geometry::buildVertexAdjacency(*mesh)));
    std::vector<SegmentMeasurement> out;
    classifier.compute(out);
    return out;
  };
  const auto own = measure(false), shared = measure(true);
  ASSERT_EQ(own.size(), shared.size());
  for (std::size_t i = 0; i < own.size(); ++i) {
    const auto &a = own[i], &b = shared[i];
    EXPECT_EQ(a.problem, b.problem) << i;
    EXPECT_EQ(a.weighted_type, b.weighted_type) << i;
    EXPECT_EQ(a.weighted_certainty, b.weighted_certainty) << i;
    EXPECT_EQ(a.depth_mm, b.depth_mm) << i;
    EXPECT_EQ(a.width_mm, b.width_mm) << i;
    EXPECT_EQ(a.height_mm, b.height_mm) << i;
    EXPECT_EQ(a.area_mm2, b.area_mm2) << i;
    EXPECT_EQ(a.noise_mm, b.noise_mm) << i;
    EXPECT_EQ(a.surface_noise_mm, b.surface_noise_mm) << i;
    EXPECT_EQ(a.steepness, b.steepness) << i;
    EXPECT_EQ(a.footprint_points, b.footprint_points) << i;
    EXPECT_EQ(a.centroid, b.centroid) << i;
    EXPECT_EQ(a.bbox_min, b.bbox_min) << i;
    EXPECT_EQ(a.bbox_max, b.bbox_max) << i;
  }
}
