#include <gtest/gtest.h>

#include <cmath>

#include "dingdent/evaluation/detection_matcher.h"
#include "dingdent/evaluation/evaluation_json.h"

using namespace dingdent::evaluation;

namespace {

GroundTruth truths(std::initializer_list<std::pair<double, const char*>> xs, double radius = 5.0) {
  GroundTruth t;
  for (const auto& [x, type] : xs) {
    TruthDeformation d;
    d.type = type;
    d.center = {x, 0, 0};
    d.radius_mm = radius;
    d.depth_mm = 1;
    t.deformations.push_back(d);
  }
  return t;
}

std::vector<Detection> detections(std::initializer_list<std::pair<double, const char*>> xs) {
  std::vector<Detection> out;
  long long id = 1;
  for (const auto& [x, type] : xs) {
    Detection d;
    d.id = id++;
    d.type = type;
    d.centroid = {x, 0, 0};
    out.push_back(d);
  }
  return out;
}

}  // namespace

TEST(DetectionMatcher, NearestPairsFirstNotTruthOrder) {
  // Truth 0 at x=0, truth 1 at x=8 (radius 5: reach 7). The one detection at x=5 is within
  // reach of both; nearest first gives it to truth 1 (3 mm), not truth 0 (5 mm).
  const auto r = DetectionMatcher().match(truths({{0, "dent"}, {8, "dent"}}), detections({{5, "dent"}}));
  ASSERT_EQ(r.matches.size(), 1u);
  EXPECT_EQ(r.matches[0].truth, 1u);
  EXPECT_NEAR(r.matches[0].distance_mm, 3.0, 1e-12);
  ASSERT_EQ(r.missed_truths.size(), 1u);
  EXPECT_EQ(r.missed_truths[0], 0u);
  EXPECT_NEAR(r.metrics.meanLocalizationError(), 3.0, 1e-12);
}

TEST(DetectionMatcher, GreedyOrderAcrossSeveralPairs) {
  // d0 at 6: 6 from t0, 4 from t1. d1 at 10: 2 from t1, 10 from t0 (out of reach).
  // Nearest first: (d1, t1) at 2, then (d0, t1) is taken, so (d0, t0) at 6. Both match.
  const auto r = DetectionMatcher().match(truths({{0, "ding"}, {12, "ding"}}, 5.0), detections({{6, "ding"}, {10, "ding"}}));
  ASSERT_EQ(r.matches.size(), 2u);
  EXPECT_EQ(r.matches[0].truth, 1u);
  EXPECT_EQ(r.matches[0].detection, 1u);
  EXPECT_EQ(r.matches[1].truth, 0u);
  EXPECT_EQ(r.matches[1].detection, 0u);
  EXPECT_EQ(r.metrics.true_positives, 2u);
  EXPECT_NEAR(r.metrics.meanLocalizationError(), (2.0 + 6.0) / 2, 1e-12);
}

TEST(DetectionMatcher, OneToOne) {
  // Two detections on one truth: one match, one false positive.
  const auto r = DetectionMatcher().match(truths({{0, "dent"}}), detections({{1, "dent"}, {-0.5, "dent"}}));
  ASSERT_EQ(r.matches.size(), 1u);
  EXPECT_EQ(r.matches[0].detection, 1u);  // the nearer one
  EXPECT_EQ(r.metrics.true_positives, 1u);
  EXPECT_EQ(r.metrics.falsePositives(), 1u);
  EXPECT_EQ(r.false_detections, std::vector<std::size_t>{0});
  EXPECT_DOUBLE_EQ(r.metrics.recall(), 1.0);
  EXPECT_DOUBLE_EQ(r.metrics.precision(), 0.5);
  EXPECT_NEAR(r.metrics.f1(), 2 * 0.5 / 1.5, 1e-12);
}

TEST(DetectionMatcher, TiesGoToTheLowerTruthIndexThenTheLowerDetectionIndex) {
  const auto r1 = DetectionMatcher().match(truths({{-4, "dent"}, {4, "ding"}}), detections({{0, "ding"}}));
  ASSERT_EQ(r1.matches.size(), 1u);
  EXPECT_EQ(r1.matches[0].truth, 0u);
  EXPECT_FALSE(r1.matches[0].type_correct);
  const auto r2 = DetectionMatcher().match(truths({{4, "ding"}, {-4, "dent"}}), detections({{0, "ding"}}));
  EXPECT_EQ(r2.matches[0].truth, 0u);
  EXPECT_TRUE(r2.matches[0].type_correct);
  const auto r3 = DetectionMatcher().match(truths({{0, "dent"}}), detections({{3, "dent"}, {-3, "dent"}}));
  EXPECT_EQ(r3.matches[0].detection, 0u);
}

TEST(DetectionMatcher, ReachIsRadiusPlusTolerance) {
  const GroundTruth t = truths({{0, "dent"}}, 10.0);
  EXPECT_EQ(DetectionMatcher().match(t, detections({{11.99, "dent"}})).metrics.true_positives, 1u);
  EXPECT_EQ(DetectionMatcher().match(t, detections({{12.01, "dent"}})).metrics.true_positives, 0u);
  DetectionMatcher wide;
  wide.setTolerance(5.0);
  EXPECT_EQ(wide.match(t, detections({{14.5, "dent"}})).metrics.true_positives, 1u);
  // Distance is 3D.
  auto d = detections({{0, "dent"}});
  d[0].centroid = {0, 8, 8};  // 11.3 mm
  EXPECT_EQ(DetectionMatcher().match(t, d).metrics.true_positives, 1u);
  d[0].centroid = {0, 9, 9};  // 12.7 mm
  EXPECT_EQ(DetectionMatcher().match(t, d).metrics.true_positives, 0u);
}

TEST(DetectionMatcher, TypeAccuracyCountsOnlyMatches) {
  const auto r = DetectionMatcher().match(truths({{0, "dent"}, {50, "ding"}, {100, "dent"}}),
                                          detections({{0.5, "dent"}, {50, "dent"}, {300, "ding"}}));
  EXPECT_EQ(r.metrics.true_positives, 2u);
  EXPECT_EQ(r.metrics.type_correct, 1u);
  EXPECT_DOUBLE_EQ(r.metrics.typeAccuracy(), 0.5);
  EXPECT_NEAR(r.metrics.recall(), 2.0 / 3, 1e-12);
  EXPECT_NEAR(r.metrics.precision(), 2.0 / 3, 1e-12);
}

TEST(DetectionMatcher, EmptyListsHaveDefinedMetrics) {
  // No detections on a damaged panel: recall 0, F1 0, nothing to localise.
  const auto missed = DetectionMatcher().match(truths({{0, "dent"}}), {});
  EXPECT_EQ(missed.metrics.true_positives, 0u);
  EXPECT_DOUBLE_EQ(missed.metrics.recall(), 0.0);
  EXPECT_DOUBLE_EQ(missed.metrics.f1(), 0.0);
  EXPECT_TRUE(std::isnan(missed.metrics.meanLocalizationError()));
  EXPECT_TRUE(std::isnan(missed.metrics.typeAccuracy()));
  // A clean panel with nothing reported is perfect; with a false alarm it is not.
  const auto clean = DetectionMatcher().match(GroundTruth{}, {});
  EXPECT_DOUBLE_EQ(clean.metrics.f1(), 1.0);
  const auto alarm = DetectionMatcher().match(GroundTruth{}, detections({{0, "ding"}}));
  EXPECT_EQ(alarm.metrics.falsePositives(), 1u);
  EXPECT_DOUBLE_EQ(alarm.metrics.precision(), 0.0);
  EXPECT_DOUBLE_EQ(alarm.metrics.f1(), 0.0);
}

TEST(EvaluationMetrics, SumsAreMicroAverages) {
  EvaluationMetrics a, b;
  a.truths = 3; a.detections = 2; a.true_positives = 2; a.type_correct = 1; a.localization_error_sum = 4;
  b.truths = 1; b.detections = 4; b.true_positives = 1; b.type_correct = 1; b.localization_error_sum = 2;
  a += b;
  EXPECT_EQ(a.truths, 4u);
  EXPECT_DOUBLE_EQ(a.recall(), 0.75);
  EXPECT_DOUBLE_EQ(a.precision(), 0.5);
  EXPECT_NEAR(a.typeAccuracy(), 2.0 / 3, 1e-12);
  EXPECT_DOUBLE_EQ(a.meanLocalizationError(), 2.0);
}

TEST(EvaluationJson, ListsMatchesMissesAndFalseAlarms) {
  const GroundTruth t = truths({{0, "dent"}, {50, "ding"}});
  const auto d = detections({{1, "ding"}, {200, "dent"}});
  const auto j = evaluationToJson(DetectionMatcher().match(t, d), t, d);
  EXPECT_EQ(j["metrics"]["true_positives"], 1);
  EXPECT_TRUE(j["metrics"]["type_accuracy"] == 0.0);
  ASSERT_EQ(j["matches"].size(), 1u);
  EXPECT_EQ(j["matches"][0]["truth"], 1);
  EXPECT_EQ(j["matches"][0]["detection_id"], 1);
  EXPECT_EQ(j["matches"][0]["type_correct"], false);
  ASSERT_EQ(j["missed"].size(), 1u);
  EXPECT_EQ(j["missed"][0]["truth"], 2);
  ASSERT_EQ(j["false_alarms"].size(), 1u);
  EXPECT_EQ(j["false_alarms"][0]["detection_id"], 2);
  const auto none = evaluationToJson(DetectionMatcher().match(GroundTruth{}, {}), GroundTruth{}, {});
  EXPECT_TRUE(none["metrics"]["mean_localization_mm"].is_null());
}
