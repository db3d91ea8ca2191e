#include "dingdent/evaluation/suite_table.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "dingdent/common/format.h"

namespace dingdent::evaluation {

std::string formatRatio(double value, bool for_csv) {
  if (std::isnan(value)) return for_csv ? "" : "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", value);
  return buffer;
}

EvaluationMetrics SuiteTable::total() const {
  EvaluationMetrics sum;
  for (const SuiteRow& r : rows_) sum += r.metrics;  // a failed row holds only its truths
  return sum;
}

TargetScopeMetrics SuiteTable::targetTotal() const {
  TargetScopeMetrics sum;
  for (const SuiteRow& r : rows_) sum += r.target;
  return sum;
}

namespace {
std::string seconds(double s) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", s);
  return buffer;
}
}  // namespace

std::string SuiteTable::markdown() const {
  std::ostringstream out;
  out << "| scan | truths | detections | TP | FP | FN | recall | precision | F1 | type acc. | loc. err. (mm) | s |\n"
      << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  auto line = [&](const std::string& name, const EvaluationMetrics& m, double secs) {
    out << "| " << name << " | " << m.truths << " | " << m.detections << " | " << m.true_positives << " | "
        << m.falsePositives() << " | " << m.falseNegatives() << " | " << formatRatio(m.recall()) << " | "
        << formatRatio(m.precision()) << " | " << formatRatio(m.f1()) << " | " << formatRatio(m.typeAccuracy())
        << " | " << formatRatio(m.meanLocalizationError()) << " | " << seconds(secs) << " |\n";
  };
  double total_seconds = 0.0;
  std::size_t failed = 0;
  for (const SuiteRow& r : rows_) {
    total_seconds += r.seconds;
    if (r.ran) {
      line(r.scan, r.metrics, r.seconds);
    } else {
      ++failed;
      std::string error = r.error;
      for (char& c : error)
        if (c == '|' || c == '\n') c = ' ';
      out << "| " << r.scan << " | " << r.metrics.truths << " | failed: " << error << " | | | | | | | | | " << seconds(r.seconds)
          << " |\n";
    }
  }
  line("**total** (" + std::to_string(rows_.size() - failed) + " scans" +
           (failed ? ", " + std::to_string(failed) + " failed" : std::string()) + ")",
       total(), total_seconds);
  return out.str();
}

std::string SuiteTable::targetMarkdown() const {
  std::ostringstream out;
  out << "| scan | truths in scope | TP | FP | FN | recall | precision | type acc. | out of scope | out of scope found |\n"
      << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  auto line = [&](const std::string& name, const TargetScopeMetrics& t) {
    const EvaluationMetrics& m = t.metrics;
    out << "| " << name << " | " << m.truths << " | " << m.true_positives << " | " << m.falsePositives() << " | "
        << m.falseNegatives() << " | " << formatRatio(m.recall()) << " | " << formatRatio(m.precision()) << " | "
        << formatRatio(m.typeAccuracy()) << " | " << t.out_of_scope_truths << " | " << t.out_of_scope_matches << " |\n";
  };
  std::size_t failed = 0;
  for (const SuiteRow& r : rows_) {
    if (r.ran) {
      line(r.scan, r.target);
    } else {
      ++failed;
      out << "| " << r.scan << " | " << r.target.metrics.truths << " | failed | | | | | | " << r.target.out_of_scope_truths
          << " | |\n";
    }
  }
  line("**total** (" + std::to_string(rows_.size() - failed) + " scans" +
           (failed ? ", " + std::to_string(failed) + " failed" : std::string()) + ")",
       targetTotal());
  return out.str();
}

std::string SuiteTable::csv() const {
  std::ostringstream out;
  out << "scan,status,truths,detections,true_positives,false_positives,false_negatives,recall,precision,f1,"
         "type_accuracy,mean_localization_mm,seconds,"
         "target_truths,target_true_positives,target_false_positives,target_false_negatives,target_recall,"
         "target_precision,target_type_accuracy,out_of_scope_truths,out_of_scope_matches\n";
  auto line = [&](const std::string& name, const std::string& status, const EvaluationMetrics& m,
                  const TargetScopeMetrics& target, double secs) {
    const EvaluationMetrics& t = target.metrics;
    out << csvCell(name) << "," << csvCell(status) << "," << m.truths << "," << m.detections << "," << m.true_positives
        << "," << m.falsePositives() << "," << m.falseNegatives() << "," << formatRatio(m.recall(), true) << ","
        << formatRatio(m.precision(), true) << "," << formatRatio(m.f1(), true) << ","
        << formatRatio(m.typeAccuracy(), true) << "," << formatRatio(m.meanLocalizationError(), true) << ","
        << seconds(secs) << "," << t.truths << "," << t.true_positives << "," << t.falsePositives() << ","
        << t.falseNegatives() << "," << formatRatio(t.recall(), true) << "," << formatRatio(t.precision(), true) << ","
        << formatRatio(t.typeAccuracy(), true) << "," << target.out_of_scope_truths << "," << target.out_of_scope_matches
        << "\n";
  };
  double total_seconds = 0.0;
  for (const SuiteRow& r : rows_) {
    total_seconds += r.seconds;
    if (r.ran)
      line(r.scan, "ok", r.metrics, r.target, r.seconds);
    else
      out << csvCell(r.scan) << "," << csvCell("failed: " + r.error) << "," << r.metrics.truths << ",,,,,,,,,,"
          << seconds(r.seconds) << "," << r.target.metrics.truths << ",,,,,,," << r.target.out_of_scope_truths << ",\n";
  }
  line("total", "ok", total(), targetTotal(), total_seconds);
  return out.str();
}

}  // namespace dingdent::evaluation
