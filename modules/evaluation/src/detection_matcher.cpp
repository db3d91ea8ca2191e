#include "dingdent/evaluation/detection_matcher.h"

#include <algorithm>
#include <tuple>

namespace dingdent::evaluation {

EvaluationMetrics& EvaluationMetrics::operator+=(const EvaluationMetrics& o) {
  truths += o.truths;
  detections += o.detections;
  true_positives += o.true_positives;
  type_correct += o.type_correct;
  localization_error_sum += o.localization_error_sum;
  return *this;
}

TargetScopeMetrics& TargetScopeMetrics::operator+=(const TargetScopeMetrics& o) {
  metrics += o.metrics;
  out_of_scope_truths += o.out_of_scope_truths;
  out_of_scope_matches += o.out_of_scope_matches;
  return *this;
}

EvaluationResult DetectionMatcher::match(const GroundTruth& truth, const std::vector<Detection>& detections) const {
  const auto& truths = truth.deformations;
  struct Candidate {
    double distance;
    std::size_t t, d;
  };
  std::vector<Candidate> candidates;
  for (std::size_t t = 0; t < truths.size(); ++t)
    for (std::size_t d = 0; d < detections.size(); ++d) {
      const double dist = (detections[d].centroid - truths[t].center).norm();
      if (dist <= truths[t].radius_mm + tolerance_mm_) candidates.push_back({dist, t, d});
    }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return std::tie(a.distance, a.t, a.d) < std::tie(b.distance, b.t, b.d);
  });

  EvaluationResult result;
  std::vector<bool> truth_used(truths.size(), false), detection_used(detections.size(), false);
  for (const Candidate& c : candidates) {
    if (truth_used[c.t] || detection_used[c.d]) continue;
    truth_used[c.t] = detection_used[c.d] = true;
    Match m;
    m.truth = c.t;
    m.detection = c.d;
    m.distance_mm = c.distance;
    m.type_correct = detections[c.d].type == truths[c.t].type;
    result.matches.push_back(m);
  }
  for (std::size_t t = 0; t < truths.size(); ++t)
    if (!truth_used[t]) result.missed_truths.push_back(t);
  for (std::size_t d = 0; d < detections.size(); ++d)
    if (!detection_used[d]) result.false_detections.push_back(d);

  EvaluationMetrics& m = result.metrics;
  m.truths = truths.size();
  m.detections = detections.size();
  m.true_positives = result.matches.size();
  for (const Match& match : result.matches) {
    m.type_correct += match.type_correct ? 1 : 0;
    m.localization_error_sum += match.distance_mm;
  }

  // The target scope: classify the matches made above, no second matching.
  TargetScopeMetrics& target = result.target;
  result.truth_in_target_scope.resize(truths.size());
  for (std::size_t t = 0; t < truths.size(); ++t) {
    result.truth_in_target_scope[t] = inTargetScope(truths[t], truth);
    if (result.truth_in_target_scope[t])
      ++target.metrics.truths;
    else
      ++target.out_of_scope_truths;
  }
  for (const Match& match : result.matches) {
    if (!result.truth_in_target_scope[match.truth]) {
      ++target.out_of_scope_matches;
      continue;
    }
    ++target.metrics.true_positives;
    target.metrics.type_correct += match.type_correct ? 1 : 0;
    target.metrics.localization_error_sum += match.distance_mm;
  }
  target.metrics.detections = detections.size() - target.out_of_scope_matches;
  return result;
}

}  // namespace dingdent::evaluation
