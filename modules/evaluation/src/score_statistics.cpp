#include "dingdent/evaluation/score_statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "dingdent/evaluation/detection_matcher.h"

namespace dingdent::evaluation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Definition 7 of Hyndman & Fan on sorted, non-empty values.
double quantileOfSorted(const std::vector<double>& sorted, double q) {
  const double h = q * static_cast<double>(sorted.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(h));
  if (below + 1 >= sorted.size()) return sorted.back();
  return sorted[below] + (h - static_cast<double>(below)) * (sorted[below + 1] - sorted[below]);
}

// A uniform index in [0, n), n > 0, from the generator's raw 64-bit output: values in the
// incomplete last block of n are drawn again, so every index is equally likely.
std::size_t uniformIndex(std::mt19937_64& generator, std::uint64_t n) {
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % n;
  std::uint64_t value = generator();
  while (value >= limit) value = generator();
  return static_cast<std::size_t>(value % n);
}

double f1Of(std::size_t tp, std::size_t fp, std::size_t fn) {
  EvaluationMetrics metrics;
  metrics.true_positives = tp;
  metrics.detections = tp + fp;
  metrics.truths = tp + fn;
  return metrics.f1();
}

}  // namespace

Interval wilsonInterval(std::size_t successes, std::size_t trials, double z) {
  if (successes > trials)
    throw std::invalid_argument("wilsonInterval: " + std::to_string(successes) + " successes in " +
                                std::to_string(trials) + " trials");
  if (!std::isfinite(z) || z <= 0.0) throw std::invalid_argument("wilsonInterval: z must be finite and positive");
  if (trials == 0) return {0.0, 1.0};
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double z2 = z * z;
  const double denominator = 1.0 + z2 / n;
  const double centre = (p + z2 / (2.0 * n)) / denominator;
  const double half = z / denominator * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n));
  const double low = successes == 0 ? 0.0 : std::max(0.0, centre - half);
  const double high = successes == trials ? 1.0 : std::min(1.0, centre + half);
  return {low, high};
}

Interval bootstrapF1(const std::vector<SceneCounts>& scenes, std::size_t resamples, std::uint64_t seed,
                     double level) {
  if (!(level > 0.0 && level < 1.0)) throw std::invalid_argument("bootstrapF1: level must be in (0, 1)");
  if (scenes.empty() || resamples == 0) return {kNaN, kNaN};
  std::mt19937_64 generator(seed);
  std::vector<double> f1s;
  f1s.reserve(resamples);
  for (std::size_t r = 0; r < resamples; ++r) {
    std::size_t tp = 0, fp = 0, fn = 0;
    for (std::size_t k = 0; k < scenes.size(); ++k) {
      const SceneCounts& s = scenes[uniformIndex(generator, scenes.size())];
      tp += s.true_positives, fp += s.false_positives, fn += s.false_negatives;
    }
    f1s.push_back(f1Of(tp, fp, fn));
  }
  std::sort(f1s.begin(), f1s.end());
  return {quantileOfSorted(f1s, (1.0 - level) / 2.0), quantileOfSorted(f1s, (1.0 + level) / 2.0)};
}

double auroc(const std::vector<double>& positives, const std::vector<double>& negatives) {
  if (positives.empty() || negatives.empty()) return kNaN;
  struct Scored {
    double value;
    bool positive;
  };
  std::vector<Scored> all;
  all.reserve(positives.size() + negatives.size());
  for (double v : positives) all.push_back({v, true});
  for (double v : negatives) all.push_back({v, false});
  for (const Scored& s : all)
    if (std::isnan(s.value)) throw std::invalid_argument("auroc: a certainty is NaN");
  std::sort(all.begin(), all.end(), [](const Scored& a, const Scored& b) { return a.value < b.value; });
  // Ranks 1..N; a run of ties [i, j) shares the mean rank (i + 1 + j) / 2.
  double positive_rank_sum = 0.0;
  for (std::size_t i = 0; i < all.size();) {
    std::size_t j = i;
    std::size_t tied_positives = 0;
    while (j < all.size() && all[j].value == all[i].value) tied_positives += all[j++].positive ? 1 : 0;
    positive_rank_sum += static_cast<double>(tied_positives) * (static_cast<double>(i + 1 + j) / 2.0);
    i = j;
  }
  const double n_pos = static_cast<double>(positives.size()), n_neg = static_cast<double>(negatives.size());
  return (positive_rank_sum - n_pos * (n_pos + 1.0) / 2.0) / (n_pos * n_neg);
}

Calibration calibration(const std::vector<double>& certainty, const std::vector<bool>& correct, int bins) {
  if (certainty.size() != correct.size())
    throw std::invalid_argument("calibration: " + std::to_string(certainty.size()) + " certainties but " +
                                std::to_string(correct.size()) + " correctness flags");
  if (bins < 1) throw std::invalid_argument("calibration: bins must be at least 1, not " + std::to_string(bins));
  for (std::size_t i = 0; i < certainty.size(); ++i)
    if (!std::isfinite(certainty[i]) || certainty[i] < 0.0 || certainty[i] > 1.0)
      throw std::invalid_argument("calibration: certainty " + std::to_string(i) + " is " +
                                  std::to_string(certainty[i]) + ", not a finite value in [0, 1]");
  const std::size_t count = static_cast<std::size_t>(bins);
  std::vector<double> certainty_sum(count, 0.0);
  std::vector<std::size_t> members(count, 0), hits(count, 0);
  for (std::size_t i = 0; i < certainty.size(); ++i) {
    const std::size_t k = std::min(static_cast<std::size_t>(std::floor(certainty[i] * bins)), count - 1);
    certainty_sum[k] += certainty[i];
    ++members[k];
    if (correct[i]) ++hits[k];
  }
  Calibration result;
  result.expected_calibration_error = certainty.empty() ? kNaN : 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    ReliabilityBin bin{static_cast<double>(k) / bins, static_cast<double>(k + 1) / bins, members[k], kNaN, kNaN};
    if (members[k] > 0) {
      bin.mean_certainty = certainty_sum[k] / static_cast<double>(members[k]);
      bin.observed_rate = static_cast<double>(hits[k]) / static_cast<double>(members[k]);
      result.expected_calibration_error += static_cast<double>(members[k]) / static_cast<double>(certainty.size()) *
                                           std::abs(bin.observed_rate - bin.mean_certainty);
    }
    result.bins.push_back(bin);
  }
  return result;
}

ErrorSummary summarizeErrors(std::vector<double> errors) {
  ErrorSummary summary{errors.size(), kNaN, kNaN, kNaN, kNaN};
  if (errors.empty()) return summary;
  double sum = 0.0;
  for (std::size_t i = 0; i < errors.size(); ++i) {
    if (!std::isfinite(errors[i]))
      throw std::invalid_argument("summarizeErrors: error " + std::to_string(i) + " is not finite");
    sum += errors[i];
    errors[i] = std::abs(errors[i]);
  }
  summary.mean = sum / static_cast<double>(errors.size());
  std::sort(errors.begin(), errors.end());
  summary.median = quantileOfSorted(errors, 0.5);
  summary.p90 = quantileOfSorted(errors, 0.9);
  summary.max_abs = errors.back();
  return summary;
}

}  // namespace dingdent::evaluation
