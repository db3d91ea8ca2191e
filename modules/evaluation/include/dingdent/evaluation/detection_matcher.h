#pragma once
// Scoring detections against the truth. A detection can match a truth when its centroid
// lies within radius_mm + tolerance (2 mm) of the truth's centre. Matching is one-to-one,
// nearest pairs first (greedy on distance; equal distances go to the lower truth index,
// then the lower detection index), so the result never depends on list order beyond that.
#include <cstddef>
#include <limits>
#include <vector>

#include "dingdent/evaluation/detection_report.h"
#include "dingdent/evaluation/ground_truth.h"

namespace dingdent::evaluation {

struct Match {
  std::size_t truth = 0;      // index into the truth's deformations
  std::size_t detection = 0;  // index into the detections
  double distance_mm = 0.0;
  bool type_correct = false;
};

struct EvaluationMetrics {
  std::size_t truths = 0;
  std::size_t detections = 0;
  std::size_t true_positives = 0;
  std::size_t type_correct = 0;         // among the matches
  double localization_error_sum = 0.0;  // sum of match distances, mm

  std::size_t falsePositives() const { return detections - true_positives; }
  std::size_t falseNegatives() const { return truths - true_positives; }
  // With nothing to find, recall is 1; with nothing reported, precision is 1 (nothing
  // reported wrongly). F1 is their harmonic mean (0 when both are 0).
  double recall() const { return truths == 0 ? 1.0 : static_cast<double>(true_positives) / truths; }
  double precision() const { return detections == 0 ? 1.0 : static_cast<double>(true_positives) / detections; }
  double f1() const {
    const double p = precision(), r = recall();
    return p + r > 0.0 ? 2.0 * p * r / (p + r) : 0.0;
  }
  // NaN when there are no matches.
  double typeAccuracy() const {
    return true_positives == 0 ? std::numeric_limits<double>::quiet_NaN() : static_cast<double>(type_correct) / true_positives;
  }
  double meanLocalizationError() const {
    return true_positives == 0 ? std::numeric_limits<double>::quiet_NaN() : localization_error_sum / true_positives;
  }
  // Sums the counts (micro-average) for a total over several scans.
  EvaluationMetrics& operator+=(const EvaluationMetrics& other);
};

// The metrics over the target scope (inTargetScope in ground_truth.h), from the same
// one-to-one matching over all truths: in-scope truths are scored as usual; a detection
// matched to an out-of-scope truth is a "don't care" (neither a true nor a false positive:
// it is left out of metrics.detections); an unmatched out-of-scope truth is not a miss;
// unmatched detections are false positives here as in the metrics over all truths.
struct TargetScopeMetrics {
  EvaluationMetrics metrics;              // truths: those in scope; detections: all but the don't-cares
  std::size_t out_of_scope_truths = 0;
  std::size_t out_of_scope_matches = 0;   // the don't-cares (out-of-scope truths found)
  TargetScopeMetrics& operator+=(const TargetScopeMetrics& other);
};

struct EvaluationResult {
  std::vector<Match> matches;               // in the order they were made (nearest first)
  std::vector<std::size_t> missed_truths;   // truth indices without a detection
  std::vector<std::size_t> false_detections;  // detection indices without a truth
  EvaluationMetrics metrics;                // over all truths
  std::vector<bool> truth_in_target_scope;  // per truth index
  TargetScopeMetrics target;
};

class DetectionMatcher {
public:
  void setTolerance(double tolerance_mm) { tolerance_mm_ = tolerance_mm; }
  double tolerance() const { return tolerance_mm_; }

  EvaluationResult match(const GroundTruth& truth, const std::vector<Detection>& detections) const;

private:
  double tolerance_mm_ = 2.0;
};

}  // namespace dingdent::evaluation
