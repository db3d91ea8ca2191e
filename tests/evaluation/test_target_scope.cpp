#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "dingdent/common/error.h"

#include "dingdent/evaluation/detection_matcher.h"
#include "dingdent/evaluation/evaluation_json.h"
#include "dingdent/evaluation/ground_truth.h"
#include "dingdent/evaluation/suite_table.h"

using namespace dingdent::evaluation;

namespace {

TruthDeformation deformation(double x, double diameter, double depth, const char* type = "dent") {
  TruthDeformation d;
  d.type = type;
  d.center = {x, 0, 0};
  d.radius_mm = diameter / 2;
  d.depth_mm = depth;
  return d;
}

GroundTruth truthWithRange(double min_size, double max_size, double noise) {
  GroundTruth t;
  t.min_size_mm = min_size;
  t.max_size_mm = max_size;
  t.noise_sigma_mm = noise;
  return t;
}

Detection detection(long long id, double x, const char* type = "dent") {
  Detection d;
  d.id = id;
  d.type = type;
  d.centroid = {x, 0, 0};
  return d;
}

}  // namespace

TEST(TargetScope, TheFactorIsFive) { EXPECT_EQ(kTargetDepthToNoise, 5.0); }

TEST(TargetScope, DiameterBoundsAreInclusive) {
  const GroundTruth t = truthWithRange(8, 50, 0.0);
  EXPECT_TRUE(inTargetScope(deformation(0, 8, 1), t));      // diameter == min
  EXPECT_TRUE(inTargetScope(deformation(0, 50, 1), t));     // diameter == max
  EXPECT_TRUE(inTargetScope(deformation(0, 25, 1), t));
  EXPECT_FALSE(inTargetScope(deformation(0, 7.99, 1), t));  // just below min
  EXPECT_FALSE(inTargetScope(deformation(0, 50.01, 1), t)); // just above max
  // The diameter is twice the (major) radius, not the radius.
  EXPECT_FALSE(inTargetScope(deformation(0, 6, 1), t));     // radius 3
  EXPECT_FALSE(inTargetScope(deformation(0, 60, 1), t));    // radius 30, within [8, 50] only as a radius
}

TEST(TargetScope, DepthAtLeastFiveSigma) {
  const GroundTruth t = truthWithRange(8, 50, 0.1);
  EXPECT_TRUE(inTargetScope(deformation(0, 25, 0.5), t));     // exactly 5 sigma
  EXPECT_TRUE(inTargetScope(deformation(0, 25, 0.8), t));
  EXPECT_FALSE(inTargetScope(deformation(0, 25, 0.499), t));  // just below
  EXPECT_FALSE(inTargetScope(deformation(0, 25, 0.2), t));    // 2 sigma
  // Exactly 5 sigma in decimal, though 5 * 0.07 is 0.35000000000000003 in binary.
  ASSERT_GT(5 * 0.07, 0.35);
  EXPECT_TRUE(inTargetScope(deformation(0, 25, 0.35), truthWithRange(8, 50, 0.07)));
  EXPECT_FALSE(inTargetScope(deformation(0, 25, 0.3499), truthWithRange(8, 50, 0.07)));
  // Deep enough but outside the range: out.
  EXPECT_FALSE(inTargetScope(deformation(0, 60, 5.0), t));
}

TEST(TargetScope, DepthAtLeastOneAndAHalfRippleAmplitudes) {
  GroundTruth t = truthWithRange(8, 50, 0.05);
  t.ripple_amplitude_mm = 0.4;
  EXPECT_TRUE(inTargetScope(deformation(0, 25, 0.6), t));    // exactly 1.5 x the ripple
  EXPECT_FALSE(inTargetScope(deformation(0, 25, 0.59), t));  // 11.8 sigma, but within the ripple's hills
  EXPECT_NE(describeTargetScope(t).find(">= 1.5 x ripple 0.4 mm"), std::string::npos) << describeTargetScope(t);
}

TEST(TargetScope, TheRippleComesFromTheTruthOrFromTheCorpusDraw) {
  const auto dir = std::filesystem::temp_directory_path() / "dingdent-ripple-truth";
  std::filesystem::create_directories(dir);
  const auto write = [&](const char* name, const std::string& text) {
    std::ofstream((dir / name).string()) << text;
    return readGroundTruth((dir / name).string());
  };
  const std::string head = R"({"deformations": [], "noise_sigma_mm": 0.05, )";
  EXPECT_DOUBLE_EQ(write("a.json", head + R"("ripple_amplitude_mm": 0.3})").ripple_amplitude_mm, 0.3);
  EXPECT_DOUBLE_EQ(write("b.json", head + R"("drawn": {"scanner": {"ripple": {"amplitude_mm": 1.2}}}})").ripple_amplitude_mm, 1.2);
  EXPECT_DOUBLE_EQ(write("c.json", head + R"("drawn": {"scanner": {"ripple": null}}})").ripple_amplitude_mm, 0.0);
  EXPECT_THROW(write("d.json", head + R"("ripple_amplitude_mm": -1})"), dingdent::InputError);
  // The spacing (the location target's condition) is read the same way.
  EXPECT_DOUBLE_EQ(write("e.json", head + R"("drawn": {"scanner": {"spacing_mm": 0.8}}})").spacing_mm, 0.8);
  EXPECT_DOUBLE_EQ(write("f.json", head + R"("spacing_mm": 1.5})").spacing_mm, 1.5);
  EXPECT_DOUBLE_EQ(write("g.json", head + R"("ripple_amplitude_mm": 0.3})").spacing_mm, 0.0);
  EXPECT_THROW(write("h.json", head + R"("spacing_mm": "fine"})"), dingdent::InputError);
  std::filesystem::remove_all(dir);
}

TEST(TargetScope, UnknownNoiseOrRangeCannotExclude) {
  // Noise unknown (0): any depth, the range still applies.
  const GroundTruth no_noise = truthWithRange(8, 50, 0.0);
  EXPECT_TRUE(inTargetScope(deformation(0, 25, 0.001), no_noise));
  EXPECT_FALSE(inTargetScope(deformation(0, 5, 0.001), no_noise));
  // No operator range in the file: any diameter, the depth still applies.
  const GroundTruth no_range = truthWithRange(0, 0, 0.1);
  EXPECT_TRUE(inTargetScope(deformation(0, 500, 1), no_range));
  EXPECT_FALSE(inTargetScope(deformation(0, 500, 0.4), no_range));
  EXPECT_TRUE(inTargetScope(deformation(0, 1, 0.001), GroundTruth{}));
}

TEST(TargetScope, DescribesTheRule) {
  EXPECT_EQ(describeTargetScope(truthWithRange(8, 50, 0.05)), "diameter 8-50 mm, depth >= 5 x noise 0.05 mm");
  EXPECT_NE(describeTargetScope(GroundTruth{}).find("noise unknown"), std::string::npos);
}

TEST(TargetScopeMetrics, DetectionOnAnOutOfScopeTruthIsNeitherTruePositiveNorFalsePositive) {
  // Truth 0 in scope (25 x 1 mm at sigma 0.1); truth 1 too shallow (0.3 mm < 0.5 mm);
  // truth 2 too small (diameter 4 < 8). One detection on each of 0 and 1, one on nothing.
  GroundTruth t = truthWithRange(8, 50, 0.1);
  t.deformations = {deformation(0, 25, 1.0), deformation(100, 25, 0.3), deformation(200, 4, 1.0)};
  const std::vector<Detection> d = {detection(1, 1), detection(2, 101), detection(3, 400)};
  const EvaluationResult r = DetectionMatcher().match(t, d);

  // Over all truths, as before: 2 of 3 found, 1 false alarm.
  EXPECT_EQ(r.metrics.truths, 3u);
  EXPECT_EQ(r.metrics.true_positives, 2u);
  EXPECT_EQ(r.metrics.falsePositives(), 1u);
  EXPECT_EQ(r.metrics.falseNegatives(), 1u);

  ASSERT_EQ(r.truth_in_target_scope.size(), 3u);
  EXPECT_TRUE(r.truth_in_target_scope[0]);
  EXPECT_FALSE(r.truth_in_target_scope[1]);
  EXPECT_FALSE(r.truth_in_target_scope[2]);

  const EvaluationMetrics& m = r.target.metrics;
  EXPECT_EQ(m.truths, 1u);
  EXPECT_EQ(m.true_positives, 1u);
  EXPECT_EQ(m.detections, 2u);           // the detection on truth 1 is a don't-care
  EXPECT_EQ(m.falsePositives(), 1u);     // only the unmatched one
  EXPECT_EQ(m.falseNegatives(), 0u);     // truth 2, unfound, is out of scope: not a miss
  EXPECT_DOUBLE_EQ(m.recall(), 1.0);
  EXPECT_DOUBLE_EQ(m.precision(), 0.5);
  EXPECT_EQ(r.target.out_of_scope_truths, 2u);
  EXPECT_EQ(r.target.out_of_scope_matches, 1u);
}

TEST(TargetScopeMetrics, MatchingIsDoneOnceOverAllTruths) {
  // An out-of-scope truth (diameter 60) nearer to the detection takes it, one to one: the
  // in-scope truth beside it is then missed, exactly as over all truths. (Matching only the
  // in-scope truths would have found it.)
  GroundTruth t = truthWithRange(8, 50, 0.0);
  t.deformations = {deformation(0, 20, 1), deformation(14, 60, 1)};
  const EvaluationResult r = DetectionMatcher().match(t, {detection(1, 9)});
  ASSERT_EQ(r.matches.size(), 1u);
  EXPECT_EQ(r.matches[0].truth, 1u);
  EXPECT_EQ(r.target.metrics.true_positives, 0u);
  EXPECT_EQ(r.target.metrics.falseNegatives(), 1u);
  EXPECT_EQ(r.target.metrics.falsePositives(), 0u);
  EXPECT_EQ(r.target.out_of_scope_matches, 1u);
}

TEST(TargetScopeMetrics, TypeAccuracyAndLocalizationOverInScopeMatchesOnly) {
  GroundTruth t = truthWithRange(8, 50, 0.0);
  t.deformations = {deformation(0, 20, 1, "dent"), deformation(100, 60, 1, "ding")};
  // Right type on the in-scope truth (2 mm off), wrong type on the out-of-scope one.
  const EvaluationResult r = DetectionMatcher().match(t, {detection(1, 2, "dent"), detection(2, 100, "dent")});
  EXPECT_DOUBLE_EQ(r.metrics.typeAccuracy(), 0.5);
  EXPECT_DOUBLE_EQ(r.target.metrics.typeAccuracy(), 1.0);
  EXPECT_DOUBLE_EQ(r.target.metrics.meanLocalizationError(), 2.0);
}

TEST(TargetScopeMetrics, CleanPanelAndSums) {
  const EvaluationResult clean = DetectionMatcher().match(GroundTruth{}, {detection(1, 0)});
  EXPECT_EQ(clean.target.metrics.truths, 0u);
  EXPECT_EQ(clean.target.metrics.falsePositives(), 1u);
  TargetScopeMetrics a = clean.target, b;
  b.metrics.truths = 2;
  b.metrics.true_positives = 1;
  b.metrics.detections = 1;
  b.out_of_scope_truths = 3;
  b.out_of_scope_matches = 2;
  a += b;
  EXPECT_EQ(a.metrics.truths, 2u);
  EXPECT_EQ(a.metrics.detections, 2u);
  EXPECT_EQ(a.out_of_scope_truths, 3u);
  EXPECT_EQ(a.out_of_scope_matches, 2u);
}

TEST(TargetScopeJson, AddsTargetMetricsAndKeepsTheOldKeys) {
  GroundTruth t = truthWithRange(8, 50, 0.1);
  t.deformations = {deformation(0, 25, 1.0), deformation(100, 25, 0.3), deformation(200, 25, 0.2)};
  const std::vector<Detection> d = {detection(1, 1), detection(2, 101), detection(3, 400)};
  const auto j = evaluationToJson(DetectionMatcher().match(t, d), t, d);
  // Unchanged.
  EXPECT_EQ(j["metrics"]["truths"], 3);
  EXPECT_EQ(j["metrics"]["true_positives"], 2);
  EXPECT_EQ(j["metrics"]["false_positives"], 1);
  // Added.
  EXPECT_EQ(j["target_metrics"]["truths"], 1);
  EXPECT_EQ(j["target_metrics"]["true_positives"], 1);
  EXPECT_EQ(j["target_metrics"]["false_positives"], 1);
  EXPECT_EQ(j["target_metrics"]["false_negatives"], 0);
  EXPECT_EQ(j["target_metrics"]["out_of_scope_truths"], 2);
  EXPECT_EQ(j["target_metrics"]["out_of_scope_matches"], 1);
  EXPECT_EQ(j["target_scope"]["depth_to_noise"], 5.0);
  EXPECT_EQ(j["target_scope"]["noise_sigma_mm"], 0.1);
  ASSERT_EQ(j["matches"].size(), 2u);
  EXPECT_EQ(j["matches"][0]["in_target_scope"], true);
  EXPECT_EQ(j["matches"][1]["in_target_scope"], false);
  ASSERT_EQ(j["missed"].size(), 1u);
  EXPECT_EQ(j["missed"][0]["in_target_scope"], false);
}

TEST(TargetScopeSuiteTable, CsvAppendsTheTargetColumnsAndMarkdownHasATable) {
  GroundTruth t = truthWithRange(8, 50, 0.1);
  t.deformations = {deformation(0, 25, 1.0), deformation(100, 25, 0.3), deformation(200, 4, 1.0)};
  const EvaluationResult r = DetectionMatcher().match(t, {detection(1, 1), detection(2, 101), detection(3, 400)});
  SuiteTable table;
  SuiteRow row;
  row.scan = "a";
  row.ran = true;
  row.metrics = r.metrics;
  row.target = r.target;
  table.add(row);
  SuiteRow failed;
  failed.scan = "b";
  failed.error = "chain failed";
  failed.metrics.truths = 3;
  failed.target = DetectionMatcher().match(t, {}).target;  // 1 in scope, 2 out
  table.add(failed);

  const std::string csv = table.csv();
  // The old header is a prefix of the new one: columns are only appended.
  EXPECT_EQ(csv.rfind("scan,status,truths,detections,true_positives,false_positives,false_negatives,recall,precision,f1,"
                      "type_accuracy,mean_localization_mm,seconds,target_truths,target_true_positives,"
                      "target_false_positives,target_false_negatives,target_recall,target_precision,"
                      "target_type_accuracy,out_of_scope_truths,out_of_scope_matches\n",
                      0),
            0u)
      << csv;
  EXPECT_NE(csv.find("\na,ok,3,3,2,1,1,0.667,0.667,0.667,1.000,1.000,0.0,1,1,1,0,1.000,0.500,1.000,2,1\n"), std::string::npos)
      << csv;
  EXPECT_NE(csv.find("\nb,failed: chain failed,3,,,,,,,,,,0.0,1,,,,,,,2,\n"), std::string::npos) << csv;
  // Total: the failed scan's in-scope truth is a miss, its out-of-scope truths are not.
  EXPECT_NE(csv.find("\ntotal,ok,6,3,2,1,4,0.333,0.667,0.444,1.000,1.000,0.0,2,1,1,1,0.500,0.500,1.000,4,1\n"),
            std::string::npos)
      << csv;
  // Every line has the same number of cells.
  std::size_t start = 0, lines = 0;
  while (start < csv.size()) {
    const std::size_t end = csv.find('\n', start);
    const std::string line = csv.substr(start, end - start);
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 21) << line;
    start = end + 1;
    ++lines;
  }
  EXPECT_EQ(lines, 4u);

  const std::string md = table.targetMarkdown();
  EXPECT_NE(md.find("| scan | truths in scope | TP | FP | FN | recall | precision | type acc. |"), std::string::npos) << md;
  EXPECT_NE(md.find("| a | 1 | 1 | 1 | 0 | 1.000 | 0.500 | 1.000 | 2 | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| b | 1 | failed |"), std::string::npos) << md;
  EXPECT_NE(md.find("| **total** (1 scans, 1 failed) | 2 | 1 | 1 | 1 | 0.500 | 0.500 | 1.000 | 4 | 1 |"), std::string::npos)
      << md;
  // The table over all truths is unchanged by the target scope.
  EXPECT_EQ(table.markdown().find("in scope"), std::string::npos);
}
