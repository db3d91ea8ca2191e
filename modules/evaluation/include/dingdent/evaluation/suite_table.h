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
  double seconds = 0.0;
};

class SuiteTable {
public:
  void add(SuiteRow row) { rows_.push_back(std::move(row)); }
  const std::vector<SuiteRow>& rows() const { return rows_; }
  // Over all rows; a failed row contributes its truths (as misses) and nothing else.
  EvaluationMetrics total() const;

  std::string markdown() const;
  // scan,status,truths,detections,true_positives,false_positives,false_negatives,recall,
  // precision,f1,type_accuracy,mean_localization_mm,seconds ; empty cells for undefined values.
  std::string csv() const;

private:
  std::vector<SuiteRow> rows_;
};

// "0.667", or "-" for NaN (markdown) / "" (csv).
std::string formatRatio(double value, bool for_csv = false);

}  // namespace dingdent::evaluation
