#pragma once
// Statistics for scoring detections honestly: how sure a rate is (Wilson interval, bootstrap
// over scenes), how well certainties rank true detections above false ones (AUROC), how well
// they match observed rates (reliability bins, expected calibration error), and a summary of
// signed measurement errors. Pure functions of their inputs: no I/O, no global state, and the
// bootstrap's random numbers depend only on the seed (identical on every standard library).
//
// Conventions shared with EvaluationMetrics (detection_matcher.h): with nothing to find,
// recall is 1; with nothing reported, precision is 1; F1 is their harmonic mean, 0 when both
// are 0. Quantiles are the linear interpolation between order statistics (Hyndman & Fan 1996,
// The American Statistician 50(4), definition 7; numpy's and R's default): the q-quantile of
// sorted x[0..n-1] is x[floor(h)] + (h - floor(h)) * (x[floor(h)+1] - x[floor(h)]), h = q (n - 1).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace dingdent::evaluation {

struct Interval {
  double low, high;
};

// Wilson score interval for a binomial proportion (Wilson 1927, JASA 22(158); recommended over
// the normal "Wald" interval by Brown, Cai & DasGupta 2001, Statistical Science 16(2)): with
// p = successes / trials, n = trials,
//   centre = (p + z^2 / 2n) / (1 + z^2 / n),
//   half   = z / (1 + z^2 / n) * sqrt(p (1 - p) / n + z^2 / 4n^2).
// It stays inside [0, 1] and is not empty at p = 0 or 1 (0/10 -> [0, 0.2775]); the bound at
// p = 0 is exactly 0 and at p = 1 exactly 1. The default z is the standard normal's 97.5 %
// quantile (a two-sided 95 % interval). trials = 0 -> [0, 1] (nothing is known).
// Throws std::invalid_argument when successes > trials or z is not finite and positive.
Interval wilsonInterval(std::size_t successes, std::size_t trials, double z = 1.959963984540054);

// One scene's detection counts (as EvaluationMetrics::true_positives, falsePositives(),
// falseNegatives()).
struct SceneCounts {
  std::size_t true_positives, false_positives, false_negatives;
};

// Percentile bootstrap interval of the micro-averaged F1 over scenes (Efron & Tibshirani 1993,
// An Introduction to the Bootstrap, ch. 13): `resamples` times, as many scenes as given are
// drawn with replacement, their counts summed and the F1 of the sums taken (EvaluationMetrics'
// convention); the interval is the (1 - level) / 2 and (1 + level) / 2 quantiles of those F1
// values (definition 7 above). Scenes, not detections, are resampled, because detections of
// one scene are not independent (same panel, same noise). Deterministic for a seed: the
// generator is std::mt19937_64 (its output sequence is fixed by the C++ standard) and a scene
// index is drawn from it by rejection (a raw 64-bit value at or above the largest multiple of
// the scene count below 2^64 is drawn again, an accepted one taken modulo the count), not through
// std::uniform_int_distribution, whose algorithm differs between standard libraries.
// Empty input or resamples = 0 -> [NaN, NaN]. Throws std::invalid_argument when level is not
// in (0, 1).
Interval bootstrapF1(const std::vector<SceneCounts>& scenes, std::size_t resamples = 2000, std::uint64_t seed = 1,
                     double level = 0.95);

// Area under the ROC curve of certainties: the probability that a random positive (true
// detection) scores above a random negative (false detection), ties counting one half. By the
// Mann-Whitney U statistic (Mann & Whitney 1947, Ann. Math. Statist. 18(1); Hanley & McNeil
// 1982, Radiology 143(1)): all values ranked together, tied values given their mean rank,
//   AUROC = (R_pos - n_pos (n_pos + 1) / 2) / (n_pos n_neg),
// R_pos the positives' rank sum. O(n log n) (one sort). 1 = perfect separation, 0 = reversed,
// 0.5 = no information (e.g. all tied). NaN when either set is empty. Infinite values rank as
// they order; throws std::invalid_argument on a NaN value.
double auroc(const std::vector<double>& positives, const std::vector<double>& negatives);

// One bin of a reliability diagram: certainties in [low, high) (the last bin includes 1).
// mean_certainty and observed_rate (share of the bin's detections that are correct) are NaN
// when count is 0.
struct ReliabilityBin {
  double low, high;
  std::size_t count;
  double mean_certainty;
  double observed_rate;
};

struct Calibration {
  std::vector<ReliabilityBin> bins;  // all `bins` bins, empty ones included, increasing
  double expected_calibration_error;
};

// Reliability bins and the expected calibration error (DeGroot & Fienberg 1983, The
// Statistician 32; ECE as in Naeini, Cooper & Hauskrecht 2015, AAAI, and Guo, Pleiss, Sun &
// Weinberger 2017, ICML): `bins` equal-width bins over [0, 1], bin k = [k / bins, (k + 1) / bins),
// a certainty c falling in bin min(floor(c * bins), bins - 1) (so 1.0 is in the last one);
//   ECE = sum over bins of count / N * |observed_rate - mean_certainty|   (empty bins add 0).
// 0 = the certainties are the observed rates; NaN when N = 0 (the bins are still returned).
// Throws std::invalid_argument when the sizes differ, a certainty is not finite or outside
// [0, 1], or bins < 1.
Calibration calibration(const std::vector<double>& certainty, const std::vector<bool>& correct, int bins = 10);

// Signed measurement errors (measured - true, e.g. depth in mm) summarised: mean of the signed
// values (the bias), and median, 90th percentile (definition 7 above) and maximum of their
// absolute values (the size). All NaN (count 0) when empty. Throws std::invalid_argument on a
// non-finite error.
struct ErrorSummary {
  std::size_t count;
  double mean, median, p90, max_abs;
};
ErrorSummary summarizeErrors(std::vector<double> errors);

}  // namespace dingdent::evaluation
