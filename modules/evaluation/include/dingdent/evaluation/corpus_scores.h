#pragma once
// What a corpus's evaluation says, and how sure it is: the scores of many scenes gathered,
// then summarised with their uncertainty (score_statistics.h) and broken down by the
// conditions the corpus labelled each scene and each deformation with (corpus truth files).
//
// The conventions, in one place:
//  - Detection figures are over the target scope (ground_truth.h: inTargetScope): a detection
//    matched to an out-of-scope truth is neither true nor false; an unfound out-of-scope truth
//    is not a miss. The per-condition table for `size` shows how many out-of-range truths were
//    reported all the same.
//  - Recall and precision carry 95% Wilson intervals (the counts are pooled over the scenes);
//    F1 a 95% percentile bootstrap over scenes (scenes are the unit that is sampled: the
//    deformations of one scene share its scanner, surface and noise, so they are not
//    independent draws).
//  - Certainty: a detection is "true" when it matched any truth (in scope or not), "false"
//    when it matched none. AUROC is the chance that a true detection carries a higher
//    certainty than a false one; calibration compares each certainty bin's mean with the
//    share of true detections in it (expected calibration error, 10 bins).
//  - Measurement errors are detected minus true: depth (mm), width (detected width minus the
//    truth's diameter, mm) and location (centroid to truth centre, mm).
//  - A scene whose run failed counts its in-scope truths as missed.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dingdent/evaluation/detection_matcher.h"
#include "dingdent/evaluation/detection_report.h"
#include "dingdent/evaluation/ground_truth.h"
#include "dingdent/evaluation/score_statistics.h"

namespace dingdent::evaluation {

struct SceneScore {
  std::string scene;
  GroundTruth truth;
  std::vector<Detection> detections;
  EvaluationResult result;  // empty when the run failed
  bool ran = false;
  std::string error;
  double seconds = 0.0;
  std::optional<double> peak_mb;  // measured when the scene ran in its own process
};

// A rate with its interval, from counts.
struct RateWithInterval {
  std::size_t successes = 0, trials = 0;
  double value() const;  // NaN when trials == 0
  Interval interval() const;
};

constexpr double kDepthToleranceShare = 0.10, kDepthToleranceMm = 0.05;
constexpr double kLocationToleranceMm = 1.0, kLocationSpacingMm = 1.0;

struct CorpusSummary {
  std::size_t scenes = 0, failed = 0;
  std::size_t truths = 0, detections = 0;  // target scope (detections: all but the don't-cares)
  RateWithInterval recall, precision, type_accuracy;
  double f1 = 0.0;
  Interval f1_interval{0.0, 0.0};
  double auroc = 0.0;                      // NaN without both true and false detections
  Calibration calibration;
  ErrorSummary depth_error, width_error, location_error;
  // Issue 15's measurement targets, over the in-scope deformations found: depth within
  // max(kDepthToleranceShare x the true depth, kDepthToleranceMm); location within
  // kLocationToleranceMm where the scan's spacing is known and at most kLocationSpacingMm.
  RateWithInterval depth_within_tolerance, location_within_tolerance;
  ErrorSummary seconds, peak_mb;           // per scene (signed values are all positive here)
};

// One row of a per-condition table: the scenes (scene conditions) or deformations
// (deformation conditions) with this label.
struct ConditionRow {
  std::string condition, label;
  bool per_deformation = false;
  std::size_t scenes = 0;
  RateWithInterval recall;     // target scope
  RateWithInterval precision;  // scene conditions only
  std::size_t all_truths = 0, all_found = 0;  // every truth with the label and how many were matched
};

class CorpusScores {
public:
  void add(SceneScore score) { scenes_.push_back(std::move(score)); }
  const std::vector<SceneScore>& scenes() const { return scenes_; }

  CorpusSummary summary() const;
  // Every condition key found in the truths, every label, sorted by key then label.
  std::vector<ConditionRow> conditions() const;
  // The certainties of the detections and whether each was true (for the reliability plot).
  void certainties(std::vector<double>& certainty, std::vector<bool>& correct) const;

private:
  std::vector<SceneScore> scenes_;
};

// Tables over one or several corpora side by side (train | test), one column group per set.
// Markdown for people, CSV for scripts (one row per set and metric or condition).
std::string summaryMarkdown(const std::vector<std::string>& names, const std::vector<CorpusSummary>& sets);
std::string conditionsMarkdown(const std::vector<std::string>& names, const std::vector<std::vector<ConditionRow>>& sets);
std::string summaryCsv(const std::vector<std::string>& names, const std::vector<CorpusSummary>& sets);
std::string conditionsCsv(const std::vector<std::string>& names, const std::vector<std::vector<ConditionRow>>& sets);
// One row per detection: scene, id, type, certainty, true, truth index (1-based, or empty),
// in scope, depth, width and location errors; and one per scene: seconds, peak memory.
std::string detectionsCsv(const CorpusScores& scores);

}  // namespace dingdent::evaluation
