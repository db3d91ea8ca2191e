#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "dingdent/evaluation/detection_matcher.h"
#include "dingdent/evaluation/score_statistics.h"

namespace dingdent::evaluation {
namespace {

double microF1(const std::vector<SceneCounts>& scenes) {
  EvaluationMetrics total;
  for (const SceneCounts& s : scenes) {
    total.true_positives += s.true_positives;
    total.detections += s.true_positives + s.false_positives;
    total.truths += s.true_positives + s.false_negatives;
  }
  return total.f1();
}

TEST(WilsonInterval, KnownValues) {
  const Interval eight = wilsonInterval(8, 10);
  EXPECT_NEAR(eight.low, 0.4902, 5e-5);
  EXPECT_NEAR(eight.high, 0.9433, 5e-5);
  const Interval none = wilsonInterval(0, 10);
  EXPECT_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, 0.2775, 5e-5);
  const Interval all = wilsonInterval(10, 10);
  EXPECT_NEAR(all.low, 0.7225, 5e-5);
  EXPECT_EQ(all.high, 1.0);
  // 50 of 100 with z = 1: centre 0.5, half-width 0.5 / 1.01 * sqrt(0.0025 + 0.000025).
  const Interval half = wilsonInterval(50, 100, 1.0);
  EXPECT_NEAR(half.high - 0.5, 0.5 - half.low, 1e-12);
  EXPECT_NEAR(half.high - 0.5, std::sqrt(0.0025 + 0.000025) / 1.01, 1e-12);
}

TEST(WilsonInterval, NoTrialsIsTheWholeRange) {
  const Interval i = wilsonInterval(0, 0);
  EXPECT_EQ(i.low, 0.0);
  EXPECT_EQ(i.high, 1.0);
}

TEST(WilsonInterval, RejectsImpossibleCountsAndZ) {
  EXPECT_THROW(wilsonInterval(11, 10), std::invalid_argument);
  EXPECT_THROW(wilsonInterval(1, 10, 0.0), std::invalid_argument);
  EXPECT_THROW(wilsonInterval(1, 10, std::nan("")), std::invalid_argument);
}

TEST(Auroc, PerfectReversedAndTied) {
  EXPECT_DOUBLE_EQ(auroc({0.9, 0.8, 0.7}, {0.1, 0.2}), 1.0);
  EXPECT_DOUBLE_EQ(auroc({0.1, 0.2}, {0.9, 0.8, 0.7}), 0.0);
  EXPECT_DOUBLE_EQ(auroc({0.5, 0.5, 0.5}, {0.5, 0.5}), 0.5);
}

TEST(Auroc, SmallCaseWithTiesByHand) {
  // Pairs (positive vs negative): 0.9 beats 0.5 and 0.1 (2); each 0.5 ties 0.5 (1/2) and beats
  // 0.1 (1): 2 + 1.5 + 1.5 = 5 of 6.
  EXPECT_NEAR(auroc({0.9, 0.5, 0.5}, {0.5, 0.1}), 5.0 / 6.0, 1e-15);
  // Order of the inputs does not matter.
  EXPECT_NEAR(auroc({0.5, 0.9, 0.5}, {0.1, 0.5}), 5.0 / 6.0, 1e-15);
}

TEST(Auroc, MatchesPairCountingOnALargerCase) {
  std::vector<double> pos, neg;
  for (int i = 0; i < 60; ++i) pos.push_back(std::round(std::sin(i * 1.7) * 4.0) / 4.0 + 0.3);
  for (int i = 0; i < 45; ++i) neg.push_back(std::round(std::cos(i * 2.3) * 4.0) / 4.0);
  double wins = 0.0;
  for (double p : pos)
    for (double n : neg) wins += p > n ? 1.0 : p == n ? 0.5 : 0.0;
  EXPECT_NEAR(auroc(pos, neg), wins / (pos.size() * neg.size()), 1e-12);
}

TEST(Auroc, EmptySetIsNaNAndNaNValueIsRejected) {
  EXPECT_TRUE(std::isnan(auroc({}, {0.5})));
  EXPECT_TRUE(std::isnan(auroc({0.5}, {})));
  EXPECT_THROW(auroc({std::nan("")}, {0.5}), std::invalid_argument);
}

TEST(Calibration, PerfectlyCalibratedBinsHaveZeroError) {
  // Four at 0.25 with one correct, four at 0.75 with three correct.
  const Calibration c = calibration({0.25, 0.25, 0.25, 0.25, 0.75, 0.75, 0.75, 0.75},
                                    {true, false, false, false, true, true, true, false});
  ASSERT_EQ(c.bins.size(), 10u);
  EXPECT_NEAR(c.expected_calibration_error, 0.0, 1e-15);
  EXPECT_EQ(c.bins[2].count, 4u);
  EXPECT_DOUBLE_EQ(c.bins[2].observed_rate, 0.25);
  EXPECT_EQ(c.bins[7].count, 4u);
  EXPECT_DOUBLE_EQ(c.bins[7].mean_certainty, 0.75);
  EXPECT_EQ(c.bins[0].count, 0u);
  EXPECT_TRUE(std::isnan(c.bins[0].mean_certainty));
  EXPECT_TRUE(std::isnan(c.bins[0].observed_rate));
  EXPECT_DOUBLE_EQ(c.bins[3].low, 0.3);
  EXPECT_DOUBLE_EQ(c.bins[3].high, 0.4);
}

TEST(Calibration, HandComputedError) {
  // Bin 1: 0.12 (true), 0.18 (false): mean 0.15, rate 0.5, gap 0.35, weight 2/5 -> 0.14.
  // Bin 9: 0.9 (true), 1.0 (true, the last bin holds 1), 0.95 (false): mean 0.95, rate 2/3,
  // gap 0.95 - 2/3, weight 3/5 -> 0.17. ECE 0.31.
  const Calibration c = calibration({0.12, 0.18, 0.9, 1.0, 0.95}, {true, false, true, true, false});
  EXPECT_NEAR(c.expected_calibration_error, 0.31, 1e-12);
  EXPECT_EQ(c.bins[1].count, 2u);
  EXPECT_EQ(c.bins[9].count, 3u);
  EXPECT_NEAR(c.bins[9].mean_certainty, 0.95, 1e-12);
  EXPECT_NEAR(c.bins[9].observed_rate, 2.0 / 3.0, 1e-12);
  std::size_t total = 0;
  for (const ReliabilityBin& b : c.bins) total += b.count;
  EXPECT_EQ(total, 5u);
}

TEST(Calibration, OtherBinCountsAndEmptyInput) {
  const Calibration four = calibration({0.0, 0.49, 0.5, 1.0}, {false, false, true, true}, 4);
  ASSERT_EQ(four.bins.size(), 4u);
  EXPECT_EQ(four.bins[0].count, 1u);
  EXPECT_EQ(four.bins[1].count, 1u);
  EXPECT_EQ(four.bins[2].count, 1u);
  EXPECT_EQ(four.bins[3].count, 1u);
  const Calibration empty = calibration({}, {});
  EXPECT_EQ(empty.bins.size(), 10u);
  EXPECT_TRUE(std::isnan(empty.expected_calibration_error));
}

TEST(Calibration, RejectsBadInput) {
  EXPECT_THROW(calibration({0.5, 0.5}, {true}), std::invalid_argument);
  EXPECT_THROW(calibration({1.5}, {true}), std::invalid_argument);
  EXPECT_THROW(calibration({-0.1}, {true}), std::invalid_argument);
  EXPECT_THROW(calibration({std::nan("")}, {true}), std::invalid_argument);
  EXPECT_THROW(calibration({0.5}, {true}, 0), std::invalid_argument);
  try {
    calibration({0.5, 0.5}, {true});
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("2 certainties but 1"), std::string::npos) << e.what();
  }
}

std::vector<SceneCounts> typicalScenes() {
  std::vector<SceneCounts> scenes;
  for (std::size_t i = 0; i < 30; ++i) scenes.push_back({5 + i % 4, i % 3, (i * 7) % 5 == 0 ? 2u : i % 2});
  return scenes;
}

TEST(BootstrapF1, DeterministicForASeed) {
  const auto scenes = typicalScenes();
  const Interval a = bootstrapF1(scenes, 500, 7);
  const Interval b = bootstrapF1(scenes, 500, 7);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
  const Interval c = bootstrapF1(scenes, 500, 8);
  EXPECT_TRUE(a.low != c.low || a.high != c.high);
}

// The generator (std::mt19937_64, fixed by the standard) and the index drawing are our own,
// so these values must not change with the standard library; a change here changes every
// interval a report has published.
TEST(BootstrapF1, PinnedValuesForASeed) {
  const Interval i = bootstrapF1(typicalScenes(), 200, 42);
  EXPECT_DOUBLE_EQ(i.low, 0.85065639989901543);
  EXPECT_DOUBLE_EQ(i.high, 0.90426097032444475);
}

TEST(BootstrapF1, ContainsThePointEstimate) {
  const auto scenes = typicalScenes();
  const double f1 = microF1(scenes);
  const Interval i = bootstrapF1(scenes);
  EXPECT_LT(i.low, f1);
  EXPECT_GT(i.high, f1);
  EXPECT_GT(i.low, 0.5);
  EXPECT_LT(i.high, 1.0);
  // A wider level gives a wider interval from the same resamples.
  const Interval wide = bootstrapF1(scenes, 2000, 1, 0.99);
  EXPECT_LE(wide.low, i.low);
  EXPECT_GE(wide.high, i.high);
}

TEST(BootstrapF1, IdenticalScenesGiveAZeroWidthInterval) {
  const std::vector<SceneCounts> scenes(12, SceneCounts{3, 1, 2});
  const Interval i = bootstrapF1(scenes, 300, 3);
  EXPECT_DOUBLE_EQ(i.low, microF1(scenes));
  EXPECT_DOUBLE_EQ(i.high, microF1(scenes));
  // Scenes with nothing to find and nothing reported: F1 of recall 1 and precision 1.
  const Interval empty_scenes = bootstrapF1(std::vector<SceneCounts>(4, SceneCounts{0, 0, 0}), 100);
  EXPECT_EQ(empty_scenes.low, 1.0);
  EXPECT_EQ(empty_scenes.high, 1.0);
  // Only misses: recall 0, precision 1 -> F1 0.
  const Interval misses = bootstrapF1(std::vector<SceneCounts>(4, SceneCounts{0, 0, 3}), 100);
  EXPECT_EQ(misses.low, 0.0);
  EXPECT_EQ(misses.high, 0.0);
}

TEST(BootstrapF1, EmptyInputIsNaNAndBadLevelIsRejected) {
  const Interval i = bootstrapF1({});
  EXPECT_TRUE(std::isnan(i.low));
  EXPECT_TRUE(std::isnan(i.high));
  EXPECT_TRUE(std::isnan(bootstrapF1(typicalScenes(), 0).low));
  EXPECT_THROW(bootstrapF1(typicalScenes(), 10, 1, 1.0), std::invalid_argument);
  EXPECT_THROW(bootstrapF1(typicalScenes(), 10, 1, 0.0), std::invalid_argument);
}

TEST(SummarizeErrors, SignedMeanAndAbsoluteQuantiles) {
  const ErrorSummary s = summarizeErrors({-1.0, 2.0, -3.0, 4.0});
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 0.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.p90, 3.7);  // h = 0.9 * 3 = 2.7: 3 + 0.7 * (4 - 3)
  EXPECT_DOUBLE_EQ(s.max_abs, 4.0);
  const ErrorSummary one = summarizeErrors({-0.25});
  EXPECT_DOUBLE_EQ(one.mean, -0.25);
  EXPECT_DOUBLE_EQ(one.median, 0.25);
  EXPECT_DOUBLE_EQ(one.p90, 0.25);
  EXPECT_DOUBLE_EQ(one.max_abs, 0.25);
}

TEST(SummarizeErrors, EmptyIsNaNAndNonFiniteIsRejected) {
  const ErrorSummary s = summarizeErrors({});
  EXPECT_EQ(s.count, 0u);
  EXPECT_TRUE(std::isnan(s.mean));
  EXPECT_TRUE(std::isnan(s.median));
  EXPECT_TRUE(std::isnan(s.p90));
  EXPECT_TRUE(std::isnan(s.max_abs));
  EXPECT_THROW(summarizeErrors({1.0, std::nan("")}), std::invalid_argument);
  EXPECT_THROW(summarizeErrors({HUGE_VAL}), std::invalid_argument);
}

}  // namespace
}  // namespace dingdent::evaluation
