#pragma once
// An experiment's results as tables: one summary row per chain x scan set x sweep point
// (counts summed over the set's scans, ratios from the sums; a failed run counts its truths
// as missed), and one row per run.
#include <optional>
#include <string>
#include <vector>

#include "dingdent/evaluation/detection_matcher.h"
#include "dingdent/experiment/experiment_runner.h"

namespace dingdent::experiment {

struct SummaryRow {
  std::string chain, scan_set, point;
  std::vector<std::string> parameter_values;  // per RunPlan::parameters; empty when not swept here
  std::optional<double> x;                     // the point's x, else the set's x
  std::size_t scans = 0, failed = 0, rejected = 0;
  evaluation::EvaluationMetrics metrics;
  evaluation::TargetScopeMetrics target;  // over the target scope (evaluate-suite's second table)
  double seconds = 0.0;
};

std::vector<SummaryRow> summarize(const ExperimentResult& result);

// chain,scan_set,point,x,<parameters...>,scans,failed,truths,detections,rejected,true_positives,
// false_positives,false_negatives,recall,precision,f1,type_accuracy,mean_localization_mm,seconds,
// target_truths,target_true_positives,target_false_positives,target_recall,target_precision,
// target_type_accuracy
std::string summaryCsv(const ExperimentResult& result);
// chain,scan_set,point,scan,status,truths,detections,rejected,true_positives,false_positives,
// false_negatives,recall,precision,f1,type_accuracy,mean_localization_mm,certainties,seconds,error,
// target_truths,target_true_positives,target_false_positives
std::string scanCsv(const ExperimentResult& result);
// "## NAME", description, notes, the summary table, plot_markdown (the plot or why there is
// none), the per-scan table.
std::string resultsMarkdown(const ExperimentResult& result, const std::string& plot_markdown);

}  // namespace dingdent::experiment
