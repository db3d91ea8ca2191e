// The certainty model: its evidence is free of units and density, its fit recovers a known
// logistic law and is calibrated on what it was fitted on, and a rejection can name the
// evidence that weighed most against a candidate.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dingdent/classification/certainty_fit.h"
#include "dingdent/classification/certainty_model.h"

using namespace dingdent;
using classification::SegmentMeasurement;

namespace {
SegmentMeasurement measuredDent(double scale) {
  SegmentMeasurement m;
  m.weighted = true;
  m.depth_mm = 0.4 * scale;
  m.noise_mm = 0.02 * scale;
  m.surface_noise_mm = 0.05 * scale;
  m.width_mm = 20.0 * scale;
  m.height_mm = 15.0 * scale;
  m.footprint_fill = 0.8;
  m.surround_coverage = 1.0;
  m.weighted_certainty = 0.95;
  m.steepness = 1.2;
  m.footprint_points = 140;
  m.area_mm2 = 250.0 * scale * scale;
  return m;
}

std::size_t indexOf(const std::string& name) {
  const auto& names = classification::evidenceNames();
  return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
}
// n rows of two quantities, drawn by second(first) from a standard normal's first draw, each
// labelled real with the probability logistic(logit(a, b)).
template <class Second, class Logit>
std::pair<Eigen::MatrixXd, std::vector<int>> labelledRows(unsigned seed, int n, Second second, Logit logit) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd rows(n, 2);
  std::vector<int> labels(n);
  for (int i = 0; i < n; ++i) {
    rows(i, 0) = normal(rng);
    rows(i, 1) = second(rows(i, 0), normal(rng));
    const double z = logit(rows(i, 0), rows(i, 1));
    labels[static_cast<std::size_t>(i)] = std::uniform_real_distribution<double>(0, 1)(rng) < 1.0 / (1.0 + std::exp(-z));
  }
  return {rows, labels};
}
}  // namespace

TEST(CertaintyEvidence, TheSameDentInMetresOrAtTenfoldSpacingReadsTheSame) {
  // Every length in the evidence is a ratio: the same dent measured in other units, with the
  // spacing and size range scaled alike, gives the same evidence.
  const Eigen::VectorXd mm = classification::measureEvidence(measuredDent(1.0), 0.5, 10.0);
  const Eigen::VectorXd scaled = classification::measureEvidence(measuredDent(10.0), 5.0, 100.0);
  ASSERT_EQ(mm.size(), static_cast<Eigen::Index>(classification::evidenceNames().size()));
  EXPECT_LT((mm - scaled).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(mm(static_cast<Eigen::Index>(indexOf("depth_to_noise"))), std::log(20.0), 1e-9);
  EXPECT_NEAR(mm(static_cast<Eigen::Index>(indexOf("samples_across"))), std::log(40.0), 1e-9);
  EXPECT_NEAR(mm(static_cast<Eigen::Index>(indexOf("area_to_min_disc"))), std::log(250.0 / (M_PI / 16.0 * 100.0)), 1e-9);
}

TEST(CertaintyEvidence, AFewSamplesSpreadOverTheSmallestWidthAreNotABowl) {
  // A resampling pattern of a dense scan (as on the 10 M-point bench panel, --min-size 5): a
  // few vertices spread over 5 mm with 0.9 mm^2 standing out of the noise, against a 20 mm
  // dent's 250 mm^2. The pattern's area is less than the half-depth footprint of the smallest
  // bell asked for, the dent's more. (tests/pipeline: the built-in model rejects the pattern.)
  SegmentMeasurement pattern = measuredDent(1.0);
  pattern.width_mm = 5.0;
  pattern.height_mm = 4.0;
  pattern.area_mm2 = 0.9;
  const Eigen::VectorXd dent = classification::measureEvidence(measuredDent(1.0), 0.5, 5.0);
  const Eigen::VectorXd blob = classification::measureEvidence(pattern, 0.5, 5.0);
  const auto area = static_cast<Eigen::Index>(indexOf("area_to_min_disc"));
  EXPECT_NEAR(blob(area), std::log(0.9 / (M_PI / 16.0 * 25.0)), 1e-9);
  EXPECT_LT(blob(area), 0.0) << "less than the half-depth footprint of the smallest bell asked for";
  EXPECT_GT(dent(area), 0.0);
}

TEST(CertaintyEvidence, ZeroNoiseAndZeroDepthStayFinite) {
  SegmentMeasurement m = measuredDent(1.0);
  m.noise_mm = 0.0;
  m.depth_mm = 0.0;
  const Eigen::VectorXd x = classification::measureEvidence(m, 0.5, 10.0);
  EXPECT_TRUE(x.allFinite());
}

TEST(CertaintyFit, RecoversAKnownLogisticLawAndIsCalibratedOnItsRows) {
  const int n = 6000;
  const auto [rows, labels] = labelledRows(
      7, n, [](double, double e) { return 3.0 + 2.0 * e; }, [](double a, double b) { return -0.5 + 1.5 * a - 0.4 * (b - 3.0); });
  classification::CertaintyFitSettings settings;
  settings.ridge = 0.0;
  const auto fit = classification::fitCertaintyModel(rows, labels, {"a", "b"}, settings);
  // In raw units: weight / scale.
  EXPECT_NEAR(fit.model.weights(0) / fit.model.scale(0), 1.5, 0.15);
  EXPECT_NEAR(fit.model.weights(1) / fit.model.scale(1), -0.4, 0.06);
  EXPECT_LT(fit.iterations, 20);
  // Without a ridge, the intercept's score equation makes the mean probability the observed rate.
  double mean_p = 0.0, rate = 0.0;
  for (int i = 0; i < n; ++i) {
    mean_p += fit.model.probability(rows.row(i).transpose()) / n;
    rate += labels[static_cast<std::size_t>(i)] / static_cast<double>(n);
  }
  EXPECT_NEAR(mean_p, rate, 1e-6);
}

TEST(CertaintyFit, AWeightIsKeptOnTheSideItsMeaningGives) {
  // Two readings of one quantity (b = a + a little noise), the label following 2a - b: left
  // free, b takes a negative weight that a cancels, which says "more of b, less likely real".
  const auto [rows, labels] = labelledRows(
      5, 3000, [](double a, double e) { return a + 0.3 * e; }, [](double a, double b) { return 2.0 * a - b; });
  classification::CertaintyFitSettings settings;
  const auto free = classification::fitCertaintyModel(rows, labels, {"a", "b"}, settings);
  ASSERT_LT(free.model.weights(1), -0.1) << "the case the directions are for";
  settings.directions = {+1, +1};
  const auto kept = classification::fitCertaintyModel(rows, labels, {"a", "b"}, settings);
  EXPECT_EQ(kept.model.weights(1), 0.0) << "held at 0, not pushed past it";
  EXPECT_GT(kept.model.weights(0), 0.1);
  EXPECT_GE(kept.log_loss, free.log_loss) << "a constrained optimum cannot fit better";
  settings.directions = {+1, 0};
  EXPECT_LT(classification::fitCertaintyModel(rows, labels, {"a", "b"}, settings).model.weights(1), -0.1) << "0: free";
}

TEST(CertaintyModel, EveryQuantityHasADirectionAndTheStatedOnesPointTheirWay) {
  const auto& names = classification::evidenceNames();
  const auto& directions = classification::evidenceDirections();
  ASSERT_EQ(directions.size(), names.size());
  const auto direction = [&](const char* name) {
    return directions[static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin())];
  };
  EXPECT_EQ(direction("depth_to_noise"), +1);
  EXPECT_EQ(direction("surround_coverage"), +1);
  EXPECT_EQ(direction("area_to_min_disc"), +1);
  EXPECT_EQ(direction("continuation"), -1);
  EXPECT_EQ(direction("width_to_min_size"), 0);
}

TEST(CertaintyFit, RefusesRowsWithOneClassOrNone) {
  Eigen::MatrixXd rows = Eigen::MatrixXd::Random(10, 2);
  EXPECT_THROW(classification::fitCertaintyModel(rows, std::vector<int>(10, 1), {"a", "b"}), std::invalid_argument);
  EXPECT_THROW(classification::fitCertaintyModel(Eigen::MatrixXd(0, 2), {}, {"a", "b"}), std::invalid_argument);
  EXPECT_THROW(classification::fitCertaintyModel(rows, std::vector<int>(9, 1), {"a", "b"}), std::invalid_argument);
}

TEST(CertaintyModel, TheWeakestEvidenceIsTheOneThatLowersTheLogitMost) {
  classification::CertaintyModel model;
  model.features = {"depth", "fill"};
  model.weights = Eigen::Vector2d(2.0, 1.0);
  model.mean = Eigen::Vector2d(3.0, 0.7);
  model.scale = Eigen::Vector2d(1.0, 0.1);
  EXPECT_EQ(model.weakestEvidence(Eigen::Vector2d(2.5, 0.75)), 0u);  // depth -1, fill +0.5
  EXPECT_EQ(model.weakestEvidence(Eigen::Vector2d(3.5, 0.4)), 1u);   // depth +1, fill -3
  EXPECT_NEAR(model.probability(Eigen::Vector2d(3.0, 0.7)), 0.5, 1e-12);
  model.intercept = 800.0;  // far beyond exp's range: still a probability
  EXPECT_EQ(model.probability(Eigen::Vector2d(3.0, 0.7)), 1.0);
}

TEST(CertaintyFit, OutOfFoldProbabilitiesComeFromTheModelFittedOnTheOtherFolds) {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = 400;
  Eigen::MatrixXd rows(n, 1);
  std::vector<int> labels(n), groups(n);
  for (int i = 0; i < n; ++i) {
    rows(i, 0) = normal(rng);
    labels[static_cast<std::size_t>(i)] = rows(i, 0) + normal(rng) > 0.0;
    groups[static_cast<std::size_t>(i)] = i / 10;  // 40 scenes of 10 candidates
  }
  const auto p = classification::crossValidatedProbabilities(rows, labels, groups, 2, {"x"});
  // Fold 1 holds the odd groups: its rows are predicted by the model of the even groups.
  std::vector<Eigen::Index> even;
  std::vector<int> even_labels;
  for (int i = 0; i < n; ++i)
    if (groups[static_cast<std::size_t>(i)] % 2 == 0) even.push_back(i), even_labels.push_back(labels[static_cast<std::size_t>(i)]);
  const auto fit = classification::fitCertaintyModel(rows(even, Eigen::all), even_labels, {"x"});
  EXPECT_NEAR(p[10], fit.model.probability(rows.row(10).transpose()), 1e-12);  // row 10: group 1, odd
  const auto in_sample = classification::fitCertaintyModel(rows, labels, {"x"});
  EXPECT_GT(std::abs(p[10] - in_sample.model.probability(rows.row(10).transpose())), 1e-9);
  for (double v : p) EXPECT_TRUE(std::isfinite(v));
}
