#pragma once
// The table `dingdent evaluate-suite` writes: one row per scan and a total row
// (micro-averaged: counts summed over the scans, the ratios computed from the sums; a scan
// whose run failed counts its truths as missed).
#include <string>
#include <vector>

#include "dingdent/evaluation/detection_matcher.h"

namespace dingdent::evaluation {

struct SuiteRow {
  std::string scan;
  bool ran = false;       // the chain ran and left a report
  std::string error;      // why not, when !ran
  EvaluationMetrics metrics;  // for a failed row: only truths
  TargetScopeMetrics target;  // the target scope; for a failed row: only the truth counts
  double seconds = 0.0;
};

class SuiteTable {
public:
  void add(SuiteRow row) { rows_.push_back(std::move(row)); }
  const std::vector<SuiteRow>& rows() const { return rows_; }
  // Over all rows; a failed row contributes its truths (as misses) and nothing else.
  EvaluationMetrics total() const;
  TargetScopeMetrics targetTotal() const;  // likewise, over the target scope

  std::string markdown() const;
  // The target scope per scan and a total: truths in scope, TP, FP, FN, recall, precision,
  // type accuracy, then the out-of-scope truths and how many of them were found.
  std::string targetMarkdown() const;
  // scan,status,truths,detections,true_positives,false_positives,false_negatives,recall,
  // precision,f1,type_accuracy,mean_localization_mm,seconds, then the target scope:
  // target_truths,target_true_positives,target_false_positives,target_false_negatives,
  // target_recall,target_precision,target_type_accuracy,out_of_scope_truths,out_of_scope_matches;
  // empty cells for undefined values. Columns are only ever appended (scripts read them).
  std::string csv() const;

private:
  std::vector<SuiteRow> rows_;
};

// "0.667", or "-" for NaN (markdown) / "" (csv).
std::string formatRatio(double value, bool for_csv = false);

}  // namespace dingdent::evaluation
