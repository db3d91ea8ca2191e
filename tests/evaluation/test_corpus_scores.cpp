// CorpusScores on hand-made scenes: the pooled counts, the intervals around them, the
// per-condition rows, and the certainty figures, each checked against values worked out by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "dingdent/evaluation/corpus_scores.h"

using namespace dingdent::evaluation;

namespace {

TruthDeformation truthAt(double x, const std::string& type, double radius, double depth,
                         std::map<std::string, std::string> conditions = {}) {
  TruthDeformation t;
  t.type = type;
  t.center = {x, 0, 0};
  t.radius_mm = radius;
  t.depth_mm = depth;
  t.conditions = std::move(conditions);
  return t;
}

Detection detectionAt(double x, const std::string& type, double certainty, double depth = 0.0, double width = 0.0) {
  Detection d;
  d.type = type;
  d.centroid = {x, 0, 0};
  d.certainty = certainty;
  d.depth_mm = depth;
  d.width_mm = width;
  return d;
}

SceneScore scene(const std::string& name, GroundTruth truth, std::vector<Detection> detections,
                 std::map<std::string, std::string> conditions) {
  truth.min_size_mm = 5;
  truth.max_size_mm = 50;
  truth.noise_sigma_mm = 0.05;
  truth.conditions = std::move(conditions);
  for (std::size_t i = 0; i < detections.size(); ++i) detections[i].id = static_cast<long long>(i + 1);
  SceneScore s;
  s.scene = name;
  s.truth = truth;
  s.detections = detections;
  s.result = DetectionMatcher().match(truth, detections);
  s.ran = true;
  s.seconds = 2.0;
  return s;
}

// Scene a: two dents (one found, with the right type, 0.1 mm too deep and 2 mm too wide), a
// false ding. Scene b: one ding found as a dent, nothing false. Scene c (clean): one false.
CorpusScores threeScenes() {
  CorpusScores scores;
  GroundTruth a;
  a.deformations = {truthAt(0, "dent", 10, 1.0, {{"profile", "cosine"}}), truthAt(100, "dent", 10, 1.0, {{"profile", "flat"}})};
  scores.add(scene("a", a, {detectionAt(0.5, "dent", 0.9, 1.1, 22.0), detectionAt(300, "ding", 0.8)}, {{"noise", "low"}}));
  GroundTruth b;
  b.deformations = {truthAt(0, "ding", 8, 0.6, {{"profile", "cosine"}})};
  scores.add(scene("b", b, {detectionAt(1.0, "dent", 0.7, 0.5, 15.0)}, {{"noise", "high"}}));
  scores.add(scene("c", GroundTruth{}, {detectionAt(0, "dent", 0.95)}, {{"noise", "high"}}));
  return scores;
}

}  // namespace

TEST(CorpusScores, PooledCountsAndTheirIntervals) {
  const CorpusSummary s = threeScenes().summary();
  EXPECT_EQ(s.scenes, 3u);
  EXPECT_EQ(s.truths, 3u);
  EXPECT_EQ(s.recall.successes, 2u);
  EXPECT_EQ(s.recall.trials, 3u);
  EXPECT_EQ(s.precision.successes, 2u);
  EXPECT_EQ(s.precision.trials, 4u);
  EXPECT_EQ(s.type_accuracy.successes, 1u);
  EXPECT_NEAR(s.f1, 2.0 * 0.5 * (2.0 / 3.0) / (0.5 + 2.0 / 3.0), 1e-12);
  const Interval r = s.recall.interval();
  EXPECT_LT(r.low, 2.0 / 3.0);
  EXPECT_GT(r.high, 2.0 / 3.0);
  EXPECT_LE(s.f1_interval.low, s.f1);
  EXPECT_GE(s.f1_interval.high, s.f1);
  // Errors of the two matches: depth +0.1 and -0.1, width +2 and -1.
  EXPECT_EQ(s.depth_error.count, 2u);
  EXPECT_NEAR(s.depth_error.mean, 0.0, 1e-12);
  EXPECT_NEAR(s.width_error.mean, 0.5, 1e-12);
  EXPECT_NEAR(s.seconds.mean, 2.0, 1e-12);
  EXPECT_EQ(s.peak_mb.count, 0u) << "no memory measured in-process";
}

TEST(CorpusScores, CertaintyRanksTrueAgainstFalse) {
  // True: 0.9, 0.7; false: 0.8, 0.95. Pairs (true > false): 0.9 > 0.8 only: AUROC = 1/4.
  const CorpusSummary s = threeScenes().summary();
  EXPECT_NEAR(s.auroc, 0.25, 1e-12);
  std::vector<double> certainty;
  std::vector<bool> correct;
  threeScenes().certainties(certainty, correct);
  ASSERT_EQ(certainty.size(), 4u);
  EXPECT_EQ(std::count(correct.begin(), correct.end(), true), 2);
  EXPECT_TRUE(std::isfinite(s.calibration.expected_calibration_error));
  EXPECT_GT(s.calibration.expected_calibration_error, 0.3) << "certainties near 0.85, half of them true";
}

TEST(CorpusScores, ConditionRowsGroupScenesAndDeformations) {
  const auto rows = threeScenes().conditions();
  auto find = [&rows](const std::string& c, const std::string& l) -> const ConditionRow& {
    for (const auto& r : rows)
      if (r.condition == c && r.label == l) return r;
    throw std::runtime_error("no row " + c + "=" + l);
  };
  const ConditionRow& high = find("noise", "high");  // scenes b and c
  EXPECT_EQ(high.scenes, 2u);
  EXPECT_EQ(high.recall.successes, 1u);
  EXPECT_EQ(high.recall.trials, 1u);
  EXPECT_EQ(high.precision.successes, 1u);
  EXPECT_EQ(high.precision.trials, 2u);
  const ConditionRow& cosine = find("deformation profile", "cosine");  // a's first, b's
  EXPECT_TRUE(cosine.per_deformation);
  EXPECT_EQ(cosine.recall.trials, 2u);
  EXPECT_EQ(cosine.recall.successes, 2u);
  const ConditionRow& flat = find("deformation profile", "flat");
  EXPECT_EQ(flat.recall.successes, 0u);
  EXPECT_EQ(flat.all_truths, 1u);
}

TEST(CorpusScores, TablesShowEverySetSideBySide) {
  const auto scores = threeScenes();
  const std::string md = summaryMarkdown({"train", "test"}, {scores.summary(), scores.summary()});
  EXPECT_NE(md.find("| | train | test |"), std::string::npos) << md;
  EXPECT_NE(md.find("0.667 ["), std::string::npos) << md;
  const std::string csv = conditionsCsv({"train"}, {scores.conditions()});
  EXPECT_NE(csv.find("train,noise,high,2,1,1,1,"), std::string::npos) << csv;
  const std::string detections = detectionsCsv(scores);
  EXPECT_NE(detections.find("a,1,dent,0.9,1,1,1,0.1,2,"), std::string::npos) << detections;
  EXPECT_NE(detections.find("c,1,dent,0.95,0,,,,,"), std::string::npos) << detections;
}

TEST(CorpusScores, IssueFifteensMeasurementTargetsCountTheInScopeFound) {
  // Scene a (spacing 0.5 mm): 1.08 of 1.0 mm deep (within 10%), 0.34 of 0.30 (within 0.05 mm),
  // 1.2 of 1.0 (not); 0.5 mm and 1.5 mm from their centres. A 0.2 mm dent, below 5 x the
  // noise, is found but out of scope. Scene b (spacing 2 mm): depth counted, location not.
  CorpusScores scores;
  GroundTruth a;
  a.spacing_mm = 0.5;
  a.deformations = {truthAt(0, "dent", 10, 1.0), truthAt(100, "dent", 10, 0.3), truthAt(200, "dent", 10, 1.0),
                    truthAt(300, "dent", 10, 0.2)};
  scores.add(scene("a", a,
                   {detectionAt(0.5, "dent", 0.9, 1.08), detectionAt(101.5, "dent", 0.9, 0.34), detectionAt(200, "dent", 0.9, 1.2),
                    detectionAt(300, "dent", 0.9, 0.2)},
                   {}));
  GroundTruth b;
  b.spacing_mm = 2.0;
  b.deformations = {truthAt(0, "ding", 8, 0.6)};
  scores.add(scene("b", b, {detectionAt(3.0, "ding", 0.9, 0.6)}, {}));
  const CorpusSummary s = scores.summary();
  EXPECT_EQ(s.depth_within_tolerance.trials, 4u);
  EXPECT_EQ(s.depth_within_tolerance.successes, 3u);
  EXPECT_EQ(s.location_within_tolerance.trials, 3u);
  EXPECT_EQ(s.location_within_tolerance.successes, 2u);
  const std::string md = summaryMarkdown({"set"}, {s});
  EXPECT_NE(md.find("depth within max(10%, 0.05 mm) (in scope) | 0.750"), std::string::npos) << md;
  EXPECT_NE(md.find("location within 1 mm, spacing <= 1 mm (in scope) | 0.667"), std::string::npos) << md;
}
