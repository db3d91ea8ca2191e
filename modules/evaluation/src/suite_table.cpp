#include "dingdent/evaluation/suite_table.h"

#include <cmath>
#include <cstdio>
#include <sstream>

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

namespace {
std::string seconds(double s) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", s);
  return buffer;
}
std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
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

std::string SuiteTable::csv() const {
  std::ostringstream out;
  out << "scan,status,truths,detections,true_positives,false_positives,false_negatives,recall,precision,f1,"
         "type_accuracy,mean_localization_mm,seconds\n";
  auto line = [&](const std::string& name, const std::string& status, const EvaluationMetrics& m, double secs) {
    out << csvField(name) << "," << csvField(status) << "," << m.truths << "," << m.detections << "," << m.true_positives
        << "," << m.falsePositives() << "," << m.falseNegatives() << "," << formatRatio(m.recall(), true) << ","
        << formatRatio(m.precision(), true) << "," << formatRatio(m.f1(), true) << ","
        << formatRatio(m.typeAccuracy(), true) << "," << formatRatio(m.meanLocalizationError(), true) << ","
        << seconds(secs) << "\n";
  };
  double total_seconds = 0.0;
  for (const SuiteRow& r : rows_) {
    total_seconds += r.seconds;
    if (r.ran)
      line(r.scan, "ok", r.metrics, r.seconds);
    else
      out << csvField(r.scan) << "," << csvField("failed: " + r.error) << "," << r.metrics.truths << ",,,,,,,,,,"
          << seconds(r.seconds) << "\n";
  }
  line("total", "ok", total(), total_seconds);
  return out.str();
}

}  // namespace dingdent::evaluation
