#include "dingdent/evaluation/evaluation_json.h"

#include <cmath>

namespace dingdent::evaluation {

using nlohmann::json;

namespace {
json ratio(double v) { return std::isnan(v) ? json(nullptr) : json(std::round(v * 1e6) / 1e6); }
json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
json metricsJson(const EvaluationMetrics& m) {
  return {{"truths", m.truths},
          {"detections", m.detections},
          {"true_positives", m.true_positives},
          {"false_positives", m.falsePositives()},
          {"false_negatives", m.falseNegatives()},
          {"recall", ratio(m.recall())},
          {"precision", ratio(m.precision())},
          {"f1", ratio(m.f1())},
          {"type_accuracy", ratio(m.typeAccuracy())},
          {"mean_localization_mm", ratio(m.meanLocalizationError())}};
}
}  // namespace

json evaluationToJson(const EvaluationResult& result, const GroundTruth& truth, const std::vector<Detection>& detections) {
  auto inScope = [&](std::size_t t) { return t < result.truth_in_target_scope.size() && result.truth_in_target_scope[t]; };
  json out;
  out["metrics"] = metricsJson(result.metrics);
  out["target_metrics"] = metricsJson(result.target.metrics);
  out["target_metrics"]["out_of_scope_truths"] = result.target.out_of_scope_truths;
  out["target_metrics"]["out_of_scope_matches"] = result.target.out_of_scope_matches;
  out["target_scope"] = {{"depth_to_noise", kTargetDepthToNoise},
                         {"noise_sigma_mm", truth.noise_sigma_mm},
                         {"min_size_mm", truth.min_size_mm},
                         {"max_size_mm", truth.max_size_mm}};
  out["matches"] = json::array();
  for (const Match& match : result.matches)
    out["matches"].push_back({{"truth", match.truth + 1},
                              {"detection_id", detections[match.detection].id},
                              {"distance_mm", ratio(match.distance_mm)},
                              {"truth_type", truth.deformations[match.truth].type},
                              {"detected_type", detections[match.detection].type},
                              {"type_correct", match.type_correct},
                              {"in_target_scope", inScope(match.truth)}});
  out["missed"] = json::array();
  for (std::size_t t : result.missed_truths)
    out["missed"].push_back({{"truth", t + 1},
                             {"type", truth.deformations[t].type},
                             {"center", vec(truth.deformations[t].center)},
                             {"in_target_scope", inScope(t)}});
  out["false_alarms"] = json::array();
  for (std::size_t d : result.false_detections)
    out["false_alarms"].push_back(
        {{"detection_id", detections[d].id}, {"type", detections[d].type}, {"centroid", vec(detections[d].centroid)}});
  return out;
}

}  // namespace dingdent::evaluation
