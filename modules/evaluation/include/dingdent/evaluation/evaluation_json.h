#pragma once
// One scan's evaluation as JSON (written by evaluate --json and by evaluate-suite into
// runs/NAME/evaluation.json): the metrics, then every match, miss and false alarm.
#include <nlohmann/json.hpp>

#include <vector>

#include "dingdent/evaluation/detection_matcher.h"

namespace dingdent::evaluation {

// {"metrics": {truths, detections, true_positives, false_positives, false_negatives, recall,
//  precision, f1, type_accuracy, mean_localization_mm}, "matches": [{truth, detection_id,
//  distance_mm, truth_type, detected_type, type_correct}], "missed": [{truth, type, center}],
//  "false_alarms": [{detection_id, type, centroid}]}; truth indices are 1-based; undefined
// ratios are null. Also "target_metrics" (the same keys over the target scope, plus
// out_of_scope_truths and out_of_scope_matches), "target_scope" {depth_to_noise,
// noise_sigma_mm, min_size_mm, max_size_mm} and "in_target_scope" on each match and miss.
nlohmann::json evaluationToJson(const EvaluationResult& result, const GroundTruth& truth,
                                const std::vector<Detection>& detections);

}  // namespace dingdent::evaluation
