// classification.weighted's regions: one segment may hold several deformations, each measured
// against the surface around it; the bounds that tell a bowl from noise and from a design recess.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "dented_grid.h"
#include "dingdent/classification/deformation_bounds.h"
#include "dingdent/classification/deformation_classifier.h"
#include "dingdent/classification/reference_surface.h"
#include "dingdent/segmentation/segment_set.h"

using namespace dingdent;
using namespace dingdent::classification;

namespace {
using Shape = std::function<bool(float x, float y)>;

// A hand-made segment: the triangles whose centroid is `inside`, its ring those within
// `ring` mm of it (as the segmentation gives: the segment's own voxels and one more around).
segmentation::Segment handMadeSegment(const geometry::TriangleMesh& mesh, const Shape& inside, const Shape& ring) {
  segmentation::Segment seg;
  seg.id = 1;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3f c = mesh.centroid(t);
    const bool in = inside(c.x(), c.y());
    if (in) seg.triangles.push_back(static_cast<std::uint32_t>(t));
    for (int k = 0; k < 3; ++k) {
      if (in) seg.vertices.push_back(static_cast<std::uint32_t>(mesh.triangles[t][k]));
      else if (ring(c.x(), c.y())) seg.boundary_vertices.push_back(static_cast<std::uint32_t>(mesh.triangles[t][k]));
    }
  }
  for (auto* v : {&seg.vertices, &seg.boundary_vertices}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
  return seg;
}

std::vector<SegmentMeasurement> classify(std::shared_ptr<geometry::TriangleMesh> mesh, segmentation::Segment seg,
                                         double smoothing_mm = 0.5) {
  auto set = std::make_shared<segmentation::SegmentSet>();
  set->segments.push_back(std::move(seg));
  DeformationClassifier classifier;
  classifier.setInputMesh(mesh);
  classifier.setSegments(set);
  classifier.setSmoothing(smoothing_mm);
  std::vector<SegmentMeasurement> out;
  classifier.compute(out);
  return out;
}

Shape disk(float cx, float cy, float r) {
  return [=](float x, float y) { return std::hypot(x - cx, y - cy) < r; };
}
Shape annulus(float cx, float cy, float r0, float r1) {
  return [=](float x, float y) {
    const float d = std::hypot(x - cx, y - cy);
    return d >= r0 && d < r1;
  };
}

// The measurements without a problem, as (x, y, type).
std::vector<const SegmentMeasurement*> answers(const std::vector<SegmentMeasurement>& ms) {
  std::vector<const SegmentMeasurement*> out;
  for (const auto& m : ms)
    if (m.problem.empty()) out.push_back(&m);
  return out;
}
const SegmentMeasurement* near(const std::vector<SegmentMeasurement>& ms, double x, double y, double within) {
  for (const auto& m : ms)
    if (m.problem.empty() && std::hypot(m.centroid.x() - x, m.centroid.y() - y) < within) return &m;
  return nullptr;
}
}  // namespace

TEST(DeformationRegions, TwoOverlappingDentsInOneSegmentAreTwoAnswers) {
  // Centres 14 mm apart, 20 mm wide: the surface between them rises to ~0.37 mm, below half
  // of either depth (1.0, 0.8), so they are two deformations.
  auto mesh = std::make_shared<geometry::TriangleMesh>(
      test::makeDeformedGrid(161, 0.5f, {{33, 40, 20, -1.0f}, {47, 40, 20, -0.8f}}, 0.01f));
  const auto ms = classify(mesh, handMadeSegment(*mesh, disk(40, 40, 22), annulus(40, 40, 22, 28)));
  ASSERT_EQ(answers(ms).size(), 2u);
  const SegmentMeasurement* a = near(ms, 33, 40, 3);
  const SegmentMeasurement* b = near(ms, 47, 40, 3);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->weighted_type, report::DeformationType::Dent);
  EXPECT_EQ(b->weighted_type, report::DeformationType::Dent);
  EXPECT_NEAR(a->depth_mm, 1.0, 0.1);
  EXPECT_NEAR(b->depth_mm, 0.8, 0.1);
  EXPECT_NE(a->id, b->id);
  EXPECT_EQ(a->segment_id, b->segment_id);
}

TEST(DeformationRegions, OneDeepDentIsOneAnswerWhateverItsNoise) {
  // Noise makes many local minima on the floor; none is separated by a rise of half the depth.
  auto mesh = std::make_shared<geometry::TriangleMesh>(test::makeDeformedGrid(161, 0.5f, {{40, 40, 24, -1.5f}}, 0.05f));
  const auto ms = classify(mesh, handMadeSegment(*mesh, disk(40, 40, 18), annulus(40, 40, 18, 24)));
  ASSERT_EQ(answers(ms).size(), 1u);
  EXPECT_NEAR(answers(ms)[0]->depth_mm, 1.5, 0.15);
}

TEST(DeformationRegions, ADingBesideADentAreAnswersOfTheirOwnTypes) {
  auto mesh = std::make_shared<geometry::TriangleMesh>(
      test::makeDeformedGrid(161, 0.5f, {{30, 40, 22, -1.0f}, {50, 40, 16, 0.7f}}, 0.01f));
  const auto ms = classify(mesh, handMadeSegment(*mesh, disk(40, 40, 24), annulus(40, 40, 24, 30)));
  const SegmentMeasurement* dent = near(ms, 30, 40, 3);
  const SegmentMeasurement* ding = near(ms, 50, 40, 3);
  ASSERT_TRUE(dent && ding);
  EXPECT_EQ(dent->weighted_type, report::DeformationType::Dent);
  EXPECT_EQ(ding->weighted_type, report::DeformationType::Ding);
  EXPECT_GT(dent->weighted_certainty, 0.9);
  EXPECT_GT(ding->weighted_certainty, 0.9);
}

TEST(DeformationRegions, ADentInsideALargeFeatureSegmentIsMeasuredAgainstTheSurfaceAroundIt) {
  // A 2.5 mm ridge along y (a character line) and a 0.8 mm dent whose rim is 4 mm from the
  // ridge's foot, both in one long segment whose ring the ridge bends: measured against its
  // own annulus, the dent keeps its type and depth.
  auto mesh = std::make_shared<geometry::TriangleMesh>(test::makeDeformedGrid(201, 0.5f, {{62, 50, 20, -0.8f}}, 0.02f));
  for (auto& v : mesh->vertices) {
    const float d = std::abs(v.x() - 40.0f);
    if (d < 8.0f) v.z() += 2.5f * 0.5f * (1.0f + std::cos(static_cast<float>(M_PI) * d / 8.0f));
  }
  const auto ms = classify(mesh, handMadeSegment(*mesh, [](float x, float y) { return x > 28 && x < 76 && y > 10 && y < 90; },
                                                 [](float x, float y) { return x > 22 && x < 82 && y > 4 && y < 96; }));
  const SegmentMeasurement* dent = near(ms, 62, 50, 3);
  ASSERT_NE(dent, nullptr);
  EXPECT_EQ(dent->weighted_type, report::DeformationType::Dent);
  EXPECT_NEAR(dent->depth_mm, 0.8, 0.12);
  EXPECT_NEAR(dent->width_mm, 20.0, 4.0);
  EXPECT_EQ(DeformationBounds::fromSizeRange(8, 40).rejectionReason(*dent), "");
}

TEST(DeformationRegions, NoiseAloneGivesNoAcceptedAnswer) {
  for (unsigned seed : {1u, 2u, 3u}) {
    auto mesh = std::make_shared<geometry::TriangleMesh>(test::makeDeformedGrid(161, 0.5f, {}, 0.05f, seed));
    const auto ms = classify(mesh, handMadeSegment(*mesh, disk(40, 40, 20), annulus(40, 40, 20, 26)));
    const auto bounds = DeformationBounds::fromSizeRange(8, 40);
    for (const auto& m : ms) EXPECT_NE(bounds.rejectionReason(m), "") << "seed " << seed << " at " << m.centroid.transpose();
  }
}

TEST(DeformationRegions, ARecessWithWallsIsADesignFeatureNotADent) {
  // An emblem-like recess: 1.2 mm deep, flat floor, walls 1.5 mm wide; beside it a cosine dent
  // as deep and as wide. Only the dent passes; the recess fails on its walls.
  auto mesh = std::make_shared<geometry::TriangleMesh>(test::makeDeformedGrid(241, 0.5f, {{90, 60, 30, -1.2f}}, 0.01f));
  for (auto& v : mesh->vertices) {
    const float r = std::hypot(v.x() - 30.0f, v.y() - 60.0f);
    if (r < 15.0f) v.z() -= 1.2f * std::clamp((15.0f - r) / 1.5f, 0.0f, 1.0f);
  }
  const auto bounds = DeformationBounds::fromSizeRange(8, 50);
  const auto recess = classify(mesh, handMadeSegment(*mesh, disk(30, 60, 19), annulus(30, 60, 19, 25)));
  const SegmentMeasurement* r = near(recess, 30, 60, 4);
  ASSERT_NE(r, nullptr);
  EXPECT_GT(r->steepness, bounds.max_steepness);
  EXPECT_NE(bounds.rejectionReason(*r).find("recess"), std::string::npos) << bounds.rejectionReason(*r);
  const auto dent = classify(mesh, handMadeSegment(*mesh, disk(90, 60, 19), annulus(90, 60, 19, 25)));
  const SegmentMeasurement* d = near(dent, 90, 60, 3);
  ASSERT_NE(d, nullptr);
  EXPECT_LT(d->steepness, 1.6) << "a cosine bell reads about 1";
  EXPECT_EQ(bounds.rejectionReason(*d), "");
}

TEST(DeformationBounds, ARaggedFootprintAndAnEvenSplitAreRejected) {
  SegmentMeasurement m;
  m.weighted = true;
  m.depth_mm = 1.0;
  m.noise_mm = 0.01;
  m.width_mm = m.height_mm = 20;
  m.surround_coverage = 1.0;
  m.footprint_points = 40;
  m.footprint_fill = 0.9;
  m.weighted_certainty = 0.99;
  m.steepness = 1.0;
  const auto b = DeformationBounds::fromSizeRange(8, 40);
  EXPECT_EQ(b.rejectionReason(m), "");
  m.footprint_fill = 0.1;
  EXPECT_NE(b.rejectionReason(m).find("ragged"), std::string::npos);
  m.footprint_fill = 0.9;
  m.weighted_certainty = 0.6;
  EXPECT_NE(b.rejectionReason(m).find("certainty"), std::string::npos);
  m.weighted_certainty = 0.99;
  m.footprint_points = 1;
  EXPECT_NE(b.rejectionReason(m).find("too few samples"), std::string::npos);
}

// Each bound a measurement can break gives its own reason; a shallow one is within the noise.
TEST(DeformationBounds, EachBoundBrokenNamesItsReason) {
  SegmentMeasurement m;
  m.depth_mm = 0.05;
  m.noise_mm = 0.05;
  m.width_mm = 20;
  m.height_mm = 20;
  m.surround_coverage = 1.0;
  const auto b = DeformationBounds::fromSizeRange(10, 30);
  EXPECT_NE(b.rejectionReason(m).find("within the noise"), std::string::npos);
  m.depth_mm = 1.0;
  EXPECT_EQ(b.rejectionReason(m), "");
  m.height_mm = 2;
  EXPECT_NE(b.rejectionReason(m).find("elongated"), std::string::npos);
  m.height_mm = 20;
  m.width_mm = 3;
  m.height_mm = 3;
  EXPECT_NE(b.rejectionReason(m).find("below the smallest diameter"), std::string::npos);
  m.width_mm = m.height_mm = 60;
  EXPECT_NE(b.rejectionReason(m).find("above the largest diameter"), std::string::npos);
  m.width_mm = m.height_mm = 20;
  m.surround_coverage = 0.5;
  EXPECT_NE(b.rejectionReason(m).find("on the scan's border"), std::string::npos);
  m.surround_coverage = 1.0;
  m.problem = "too few points around the segment to fit a reference plane";
  EXPECT_EQ(b.rejectionReason(m), m.problem);
}

TEST(DeformationBounds, TheSameDeformationSeenTwiceIsFoundOnce) {
  report::DeformationList ranked(4);
  ranked[0].type = report::DeformationType::Dent, ranked[0].centroid = {0, 0, 0}, ranked[0].width_mm = 20;
  ranked[1].type = report::DeformationType::Dent, ranked[1].centroid = {3, 0, 0}, ranked[1].width_mm = 18;   // the same
  ranked[2].type = report::DeformationType::Ding, ranked[2].centroid = {3, 1, 0}, ranked[2].width_mm = 18;   // other type
  ranked[3].type = report::DeformationType::Dent, ranked[3].centroid = {14, 0, 0}, ranked[3].width_mm = 20;  // a neighbour
  const auto of = findDuplicates(ranked);
  EXPECT_EQ(of, (std::vector<long>{-1, 0, -1, -1}));
}

TEST(ReferenceSurface, TrimmingDropsTheRingPointsOnAFeature) {
  // A ring on a tilted plane, a fifth of it on a 3 mm ridge: the plain fit is pulled up, the
  // trimmed one is not.
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::vector<Eigen::Vector3d> ring;
  for (int i = 0; i < 400; ++i) {
    const double a = 2.0 * M_PI * i / 400.0;
    const double x = 20 * std::cos(a), y = 20 * std::sin(a);
    ring.push_back({x, y, 0.1 * x + (i < 80 ? 3.0 : 0.0) + noise(rng)});
  }
  const auto plain = fitReferenceSurface(ring, Eigen::Vector3d::UnitZ(), ReferenceKind::Plane);
  const auto trimmed = fitReferenceSurfaceTrimmed(ring, Eigen::Vector3d::UnitZ(), ReferenceKind::Plane);
  const Eigen::Vector3d truth = Eigen::Vector3d(-0.1, 0, 1).normalized();
  EXPECT_GT(trimmed.plane.normal.dot(truth), 0.99999);
  EXPECT_LT(plain.plane.normal.dot(truth), 0.9999);
  EXPECT_NEAR(trimmed.robust_sigma, 0.02, 0.006);
  EXPECT_NEAR(trimmed.height(Eigen::Vector3d(0, 0, 0)), 0.0, 0.01);
}

TEST(SegmentSet, AppendingASecondDetectorsSegmentsShiftsTheirIds) {
  segmentation::SegmentSet a, b;
  a.segments.resize(2);
  a.segments[0].id = 1, a.segments[1].id = 2;
  a.triangle_segment = {1, 0, 2, 0};
  b.segments.resize(1);
  b.segments[0].id = 1;
  b.triangle_segment = {1, 1, 0, 0};
  segmentation::appendSegments(a, b);
  ASSERT_EQ(a.segments.size(), 3u);
  EXPECT_EQ(a.segments[2].id, 3);
  EXPECT_EQ(a.triangle_segment, (std::vector<int>{1, 3, 2, 0})) << "a triangle already in a segment keeps it";
}

// A ding in the middle of a sparse patch (30% of a 4 mm scan's samples missing, so the mesh
// around it is full of small holes, as around the door's third ding) has surface all around it:
// it is not on the scan's border. With two samples asked per sector its coverage read 0.83.
TEST(DeformationRegions, ASparsePatchIsNotTheScansBorder) {
  auto mesh = std::make_shared<geometry::TriangleMesh>(test::makeDeformedGrid(41, 4.0f, {{80, 80, 12, 8.0f}}, 0.2f));
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
  std::vector<std::uint8_t> dropped(mesh->vertices.size(), 0);
  for (std::size_t v = 0; v < mesh->vertices.size(); ++v)
    if (std::hypot(mesh->vertices[v].x() - 80, mesh->vertices[v].y() - 80) > 9 && uniform(rng) > 0.7f) dropped[v] = 1;
  std::vector<Eigen::Vector3i> kept;
  for (const auto& t : mesh->triangles)
    if (!dropped[t[0]] && !dropped[t[1]] && !dropped[t[2]]) kept.push_back(t);
  mesh->triangles = kept;
  const auto ms = classify(mesh, handMadeSegment(*mesh, disk(80, 80, 10), annulus(80, 80, 10, 16)));
  const SegmentMeasurement* ding = near(ms, 80, 80, 4);
  ASSERT_NE(ding, nullptr);
  EXPECT_EQ(ding->weighted_type, report::DeformationType::Ding);
  EXPECT_GE(ding->surround_coverage, 0.9);
  EXPECT_EQ(DeformationBounds::fromSizeRange(5, 30).rejectionReason(*ding).find("border"), std::string::npos)
      << DeformationBounds::fromSizeRange(5, 30).rejectionReason(*ding);
}

// The point reported for the robot is on the panel: a ding 10 mm tall and five samples across
// is marked at its top, not at the mean of its upper samples, inside it (7.8 mm up here).
TEST(DeformationRegions, TheMarkedPointIsOnTheSurface) {
  auto mesh = std::make_shared<geometry::TriangleMesh>(test::makeDeformedGrid(51, 2.0f, {{50, 50, 10, 10.0f}}));
  const auto ms = classify(mesh, handMadeSegment(*mesh, disk(50, 50, 8), annulus(50, 50, 8, 14)));
  const SegmentMeasurement* ding = near(ms, 50, 50, 2);
  ASSERT_NE(ding, nullptr);
  const double r = std::hypot(ding->centroid.x() - 50, ding->centroid.y() - 50);
  const double surface = 10.0 * 0.5 * (1.0 + std::cos(2.0 * M_PI * r / 10.0));
  EXPECT_NEAR(ding->centroid.z(), surface, 0.5) << "at " << r << " mm from the apex";
  EXPECT_GT(ding->centroid.z(), 9.0);
}

TEST(DeformationRegions, TheReportedDepthUndoesTheSmoothingsAttenuation) {
  // A cosine dent of --min-size (10 mm, smoothing 10/12 mm): its smoothed heights read it
  // ~14% shallow, the depth the bounds and the certainty compare with the smoothed noise. The
  // depth reported (and so the robot's) is the true one within a few percent.
  auto mesh = std::make_shared<geometry::TriangleMesh>(test::makeDeformedGrid(121, 0.5f, {{30, 30, 10, -0.6f}}, 0.005f));
  const auto ms = classify(mesh, handMadeSegment(*mesh, disk(30, 30, 7), annulus(30, 30, 7, 12)), 10.0 / 12.0);
  ASSERT_EQ(answers(ms).size(), 1u);
  const SegmentMeasurement& m = *answers(ms)[0];
  EXPECT_LT(m.depth_mm, 0.9 * 0.6);
  EXPECT_NEAR(m.reportedDepth(), 0.6, 0.025);
  EXPECT_DOUBLE_EQ(m.toDeformation(CertaintyMethod::Weighted).depth_mm, m.reportedDepth());
}

TEST(DeformationRegions, AWideDentsReportedDepthIsItsSmoothedDepth) {
  // Four times wider than the smallest size: the smoothing takes almost nothing, nor does undoing it.
  auto mesh = std::make_shared<geometry::TriangleMesh>(test::makeDeformedGrid(161, 0.5f, {{40, 40, 40, -0.6f}}, 0.005f));
  const auto ms = classify(mesh, handMadeSegment(*mesh, disk(40, 40, 24), annulus(40, 40, 24, 30)), 10.0 / 12.0);
  ASSERT_EQ(answers(ms).size(), 1u);
  const SegmentMeasurement& m = *answers(ms)[0];
  EXPECT_NEAR(m.depth_mm, 0.6, 0.02);
  EXPECT_NEAR(m.reportedDepth(), m.depth_mm, 0.01);
}
