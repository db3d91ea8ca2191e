#include "dingdent/experiment/result_table.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <tuple>

#include "dingdent/common/format.h"
#include "dingdent/evaluation/score_statistics.h"
#include "dingdent/evaluation/suite_table.h"

namespace dingdent::experiment {
namespace {

// Missing values (NaN) as empty cells.
std::string shortest(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}
std::string mdCell(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : c == '\n' ? std::string(" ") : std::string(1, c);
  return out;
}

std::string scoreCells(const evaluation::EvaluationMetrics& m, bool csv) {
  using evaluation::formatRatio;
  const std::string sep = csv ? "," : " | ";
  std::ostringstream o;
  o << m.true_positives << sep << m.falsePositives() << sep << m.falseNegatives() << sep << formatRatio(m.recall(), csv) << sep
    << formatRatio(m.precision(), csv) << sep << formatRatio(m.f1(), csv) << sep << formatRatio(m.typeAccuracy(), csv) << sep;
  const double loc = m.meanLocalizationError();
  o << (std::isfinite(loc) ? fixedOrEmpty(loc, 3) : (csv ? "" : "-"));
  return o.str();
}
// "0.950 [0.83, 0.99]": a ratio with its 95% Wilson interval (score_statistics.h), for tables
// read by people; nothing when there is nothing to count.
std::string ratioWithInterval(std::size_t successes, std::size_t trials) {
  if (trials == 0) return "-";
  const evaluation::Interval i = evaluation::wilsonInterval(successes, trials);
  return evaluation::formatRatio(static_cast<double>(successes) / trials) + " [" + fixedOrEmpty(i.low, 2) + ", " + fixedOrEmpty(i.high, 2) + "]";
}

// In-scope truths, recall, precision and type accuracy over the target scope; in markdown,
// recall and precision with their 95% Wilson intervals.
std::string targetCells(const evaluation::TargetScopeMetrics& t, bool csv) {
  using evaluation::formatRatio;
  const std::string sep = csv ? "," : " | ";
  const evaluation::EvaluationMetrics& m = t.metrics;
  std::ostringstream o;
  if (csv) {
    o << m.truths << sep << m.true_positives << sep << m.falsePositives() << sep << formatRatio(m.recall(), csv) << sep
      << formatRatio(m.precision(), csv) << sep;
  } else {
    o << m.truths << sep << ratioWithInterval(m.true_positives, m.truths) << sep
      << (m.detections == 0 ? formatRatio(m.precision()) : ratioWithInterval(m.true_positives, m.detections)) << sep;
  }
  o << formatRatio(m.typeAccuracy(), csv);
  return o.str();
}
std::string certaintyList(const std::vector<double>& c) {
  std::string out;
  for (double v : c) out += (out.empty() ? "" : " ") + (std::isfinite(v) ? fixedOrEmpty(v, 3) : std::string("-"));
  return out;
}
}  // namespace

std::vector<SummaryRow> summarize(const ExperimentResult& result) {
  const RunPlan& plan = result.plan;
  std::map<std::tuple<std::size_t, std::size_t, std::size_t>, std::size_t> index;
  std::vector<SummaryRow> rows;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    const PlannedRun& run = plan.runs[i];
    const RunOutcome& o = result.outcomes[i];
    const auto key = std::make_tuple(run.chain, run.point, run.scan_set);
    auto it = index.find(key);
    if (it == index.end()) {
      SummaryRow row;
      const SweepPoint& point = plan.points[run.point];
      row.chain = result.spec.chains[run.chain].name;
      row.scan_set = result.spec.scan_sets[run.scan_set].name;
      row.point = point.label;
      row.x = point.x ? point.x : result.spec.scan_sets[run.scan_set].x;
      for (const std::string& p : plan.parameters) {
        std::string value;
        for (std::size_t k = 0; k < point.values.size(); ++k) {
          if (point.values[k].first != p) continue;
          const std::string& v = point.values[k].second;
          value = point.offset_from[k].empty() ? v : std::strtod(v.c_str(), nullptr) == 0.0 ? "auto" : (v[0] == '-' ? "auto" + v : "auto+" + v);
        }
        row.parameter_values.push_back(value);
      }
      it = index.emplace(key, rows.size()).first;
      rows.push_back(row);
    }
    SummaryRow& row = rows[it->second];
    ++row.scans;
    if (o.status == RunStatus::Failed) {
      ++row.failed;
      row.metrics.truths += o.metrics.truths;
      row.target.metrics.truths += o.target.metrics.truths;
    } else {
      row.metrics += o.metrics;
      row.target += o.target;
      row.rejected += o.rejected;
      row.seconds += o.seconds;
    }
  }
  return rows;
}

std::string summaryCsv(const ExperimentResult& result) {
  std::ostringstream o;
  o << "chain,scan_set,point,x";
  for (const std::string& p : result.plan.parameters) o << "," << csvCell(p);
  o << ",scans,failed,truths,detections,rejected,true_positives,false_positives,false_negatives,recall,precision,f1,"
       "type_accuracy,mean_localization_mm,seconds,target_truths,target_true_positives,target_false_positives,target_recall,"
       "target_precision,target_type_accuracy\n";
  for (const SummaryRow& r : summarize(result)) {
    o << csvCell(r.chain) << "," << csvCell(r.scan_set) << "," << csvCell(r.point) << "," << (r.x ? shortest(*r.x) : "");
    for (const std::string& v : r.parameter_values) o << "," << csvCell(v);
    o << "," << r.scans << "," << r.failed << "," << r.metrics.truths << "," << r.metrics.detections << "," << r.rejected << ","
      << scoreCells(r.metrics, true) << "," << fixedOrEmpty(r.seconds, 2) << "," << targetCells(r.target, true) << "\n";
  }
  return o.str();
}

std::string scanCsv(const ExperimentResult& result) {
  std::ostringstream o;
  o << "chain,scan_set,point,scan,status,truths,detections,rejected,true_positives,false_positives,false_negatives,recall,"
       "precision,f1,type_accuracy,mean_localization_mm,certainties,seconds,error,target_truths,target_true_positives,"
       "target_false_positives\n";
  const RunPlan& plan = result.plan;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    const PlannedRun& run = plan.runs[i];
    const RunOutcome& out = result.outcomes[i];
    const bool ok = out.status != RunStatus::Failed;
    o << csvCell(result.spec.chains[run.chain].name) << "," << csvCell(result.spec.scan_sets[run.scan_set].name) << ","
      << csvCell(plan.points[run.point].label) << "," << csvCell(run.scan.name) << "," << (ok ? "ok" : "failed") << ","
      << out.metrics.truths << ",";
    if (ok)
      o << out.metrics.detections << "," << out.rejected << "," << scoreCells(out.metrics, true) << ","
        << csvCell(certaintyList(out.certainties)) << "," << fixedOrEmpty(out.seconds, 2) << ",";
    else
      o << ",,,,,,,,,,,,,";
    o << csvCell(out.error) << "," << out.target.metrics.truths << ",";
    if (ok) o << out.target.metrics.true_positives << "," << out.target.metrics.falsePositives();
    else o << ",";
    o << "\n";
  }
  return o.str();
}

std::string resultsMarkdown(const ExperimentResult& result, const std::string& plot_markdown) {
  const ExperimentSpec& spec = result.spec;
  const RunPlan& plan = result.plan;
  const bool show_point = plan.points.size() > 1 || (!plan.points.empty() && plan.points[0].label != "base");
  std::ostringstream o;
  o << "## " << spec.name << "\n\n";
  if (!spec.description.empty()) o << spec.description << "\n\n";
  o << "Chains: ";
  for (std::size_t c = 0; c < spec.chains.size(); ++c) {
    const ChainSpec& ch = spec.chains[c];
    o << (c ? "; " : "") << "`" << ch.name << "` = " << (ch.config.empty() ? std::string("built-in default") : ch.config.filename().string());
    for (const auto& [from, to] : ch.replace) o << ", " << from << " -> " << to;
    for (const std::string& r : ch.remove) o << ", without " << r;
    for (const std::string& s : ch.set) o << ", `" << s << "`";
  }
  o << ". Scan sets: ";
  for (std::size_t s = 0; s < spec.scan_sets.size(); ++s)
    o << (s ? ", " : "") << "`" << spec.scan_sets[s].name << "` (" << plan.scans[s].size() << " scans)";
  o << ". A detection matches a truth within radius + " << shortest(spec.tolerance_mm) << " mm of its centre; counts are summed over "
    << "a set's scans; a failed run counts its truths as missed. The scope columns score the issue's target scope as "
    << "`dingdent evaluate-suite` does: truths whose diameter lies in the operator's range and whose depth is at least 5x "
    << "the scanner's noise; a detection of an out-of-scope truth counts neither way.\n\n";
  if (!spec.notes.empty()) o << spec.notes << (spec.notes.back() == '\n' ? "" : "\n") << "\n";

  o << "| chain | set |" << (show_point ? " point |" : "")
    << " scans | truths | detections | rejected | TP | FP | FN | recall | precision | F1 | type acc. | loc. err. (mm) | failed |"
       " in scope | scope recall [95% Wilson] | scope precision [95% Wilson] | scope type acc. |\n";
  o << "|---|---|" << (show_point ? "---|" : "") << "---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const SummaryRow& r : summarize(result)) {
    o << "| " << mdCell(r.chain) << " | " << mdCell(r.scan_set) << " | " << (show_point ? mdCell(r.point) + " | " : "") << r.scans
      << " | " << r.metrics.truths << " | " << r.metrics.detections << " | " << r.rejected << " | " << scoreCells(r.metrics, false)
      << " | " << r.failed << " | " << targetCells(r.target, false) << " |\n";
  }
  o << "\n" << plot_markdown << "\n\n";
  o << "<details><summary>Per scan (" << plan.runs.size() << " runs: " << result.executed << " run now, " << result.resumed
    << " resumed, " << result.failed << " failed)</summary>\n\n";
  o << "| chain | set |" << (show_point ? " point |" : "")
    << " scan | truths | detections | rejected | TP | FP | FN | recall | precision | F1 | type acc. | loc. err. (mm) | certainty per truth |\n";
  o << "|---|---|" << (show_point ? "---|" : "") << "---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    const PlannedRun& run = plan.runs[i];
    const RunOutcome& out = result.outcomes[i];
    o << "| " << mdCell(spec.chains[run.chain].name) << " | " << mdCell(spec.scan_sets[run.scan_set].name) << " | "
      << (show_point ? mdCell(plan.points[run.point].label + (out.resolved.empty() ? "" : " (" + out.resolved + ")")) + " | " : "")
      << mdCell(run.scan.name) << " | " << out.metrics.truths << " | ";
    if (out.status == RunStatus::Failed)
      o << "failed: " << mdCell(out.error) << " | | | | | | | | | | | |\n";
    else
      o << out.metrics.detections << " | " << out.rejected << " | " << scoreCells(out.metrics, false) << " | "
        << certaintyList(out.certainties) << " |\n";
  }
  o << "\n</details>\n";
  return o.str();
}

}  // namespace dingdent::experiment
