#include "dingdent/evaluation/corpus_scores.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <sstream>

#include "dingdent/common/format.h"

namespace dingdent::evaluation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string number(double v, const char* format = "%.3f") {
  if (!std::isfinite(v)) return "-";
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

std::string csvNumber(double v) { return std::isfinite(v) ? number(v, "%.6g") : std::string(); }

// "0.712 [0.65, 0.77] (37/52)"
std::string rateText(const RateWithInterval& r) {
  if (r.trials == 0) return "-";
  const Interval i = r.interval();
  return number(r.value()) + " [" + number(i.low, "%.2f") + ", " + number(i.high, "%.2f") + "] (" +
         std::to_string(r.successes) + "/" + std::to_string(r.trials) + ")";
}

// The match of each detection, by detection index (null: a false detection).
std::vector<const Match*> matchOfDetection(const SceneScore& s) {
  std::vector<const Match*> match_of(s.detections.size(), nullptr);
  for (const Match& m : s.result.matches) match_of[m.detection] = &m;
  return match_of;
}

bool inScope(const SceneScore& s, std::size_t truth) {
  return truth < s.result.truth_in_target_scope.size() && s.result.truth_in_target_scope[truth];
}

// Issue 15's measurement targets for one in-scope match (CorpusSummary::depth_within_tolerance).
void countWithinTolerance(const GroundTruth& truth, const TruthDeformation& t, const Detection& d, const Match& match,
                          CorpusSummary& out) {
  const double tolerance = std::max(kDepthToleranceShare * t.depth_mm, kDepthToleranceMm);
  ++out.depth_within_tolerance.trials;
  if (std::abs(d.depth_mm - t.depth_mm) <= tolerance) ++out.depth_within_tolerance.successes;
  if (truth.spacing_mm <= 0.0 || truth.spacing_mm > kLocationSpacingMm) return;
  ++out.location_within_tolerance.trials;
  if (match.distance_mm <= kLocationToleranceMm) ++out.location_within_tolerance.successes;
}

}  // namespace

double RateWithInterval::value() const { return trials == 0 ? kNaN : static_cast<double>(successes) / trials; }
Interval RateWithInterval::interval() const { return wilsonInterval(successes, trials); }

CorpusSummary CorpusScores::summary() const {
  CorpusSummary out;
  std::vector<SceneCounts> counts;
  std::vector<double> depth, width, location, seconds, memory;
  for (const SceneScore& s : scenes_) {
    ++out.scenes;
    if (!s.ran) ++out.failed;
    const EvaluationMetrics& m = s.result.target.metrics;
    out.truths += m.truths;
    out.detections += m.detections;
    out.recall.successes += m.true_positives;
    out.recall.trials += m.truths;
    out.precision.successes += m.true_positives;
    out.precision.trials += m.detections;
    out.type_accuracy.successes += m.type_correct;
    out.type_accuracy.trials += m.true_positives;
    counts.push_back({m.true_positives, m.falsePositives(), m.falseNegatives()});
    for (const Match& match : s.result.matches) {
      const TruthDeformation& t = s.truth.deformations[match.truth];
      const Detection& d = s.detections[match.detection];
      depth.push_back(d.depth_mm - t.depth_mm);
      width.push_back(d.width_mm - 2.0 * t.radius_mm);
      location.push_back(match.distance_mm);
      if (inScope(s, match.truth)) countWithinTolerance(s.truth, t, d, match, out);
    }
    seconds.push_back(s.seconds);
    if (s.peak_mb) memory.push_back(*s.peak_mb);
  }
  const double p = out.precision.trials ? out.precision.value() : 1.0, r = out.recall.trials ? out.recall.value() : 1.0;
  out.f1 = p + r > 0.0 ? 2.0 * p * r / (p + r) : 0.0;
  out.f1_interval = bootstrapF1(counts);
  std::vector<double> certainty;
  std::vector<bool> correct;
  certainties(certainty, correct);
  std::vector<double> positives, negatives;
  for (std::size_t i = 0; i < certainty.size(); ++i) (correct[i] ? positives : negatives).push_back(certainty[i]);
  out.auroc = auroc(positives, negatives);
  out.calibration = calibration(certainty, correct);
  out.depth_error = summarizeErrors(depth);
  out.width_error = summarizeErrors(width);
  out.location_error = summarizeErrors(location);
  out.seconds = summarizeErrors(seconds);
  out.peak_mb = summarizeErrors(memory);
  return out;
}

void CorpusScores::certainties(std::vector<double>& certainty, std::vector<bool>& correct) const {
  certainty.clear();
  correct.clear();
  for (const SceneScore& s : scenes_) {
    const std::vector<const Match*> match_of = matchOfDetection(s);
    for (std::size_t i = 0; i < s.detections.size(); ++i) {
      certainty.push_back(std::min(1.0, std::max(0.0, s.detections[i].certainty)));
      correct.push_back(match_of[i] != nullptr);
    }
  }
}

std::vector<ConditionRow> CorpusScores::conditions() const {
  std::map<std::pair<std::string, std::string>, ConditionRow> rows;
  for (const SceneScore& s : scenes_) {
    const EvaluationMetrics& m = s.result.target.metrics;
    for (const auto& [key, label] : s.truth.conditions) {
      ConditionRow& row = rows[{key, label}];
      row.condition = key;
      row.label = label;
      ++row.scenes;
      row.recall.successes += m.true_positives;
      row.recall.trials += m.truths;
      row.precision.successes += m.true_positives;
      row.precision.trials += m.detections;
      row.all_truths += s.truth.deformations.size();
      row.all_found += s.result.matches.size();
    }
    std::vector<bool> found(s.truth.deformations.size(), false);
    for (const Match& match : s.result.matches) found[match.truth] = true;
    for (std::size_t t = 0; t < s.truth.deformations.size(); ++t)
      for (const auto& [key, label] : s.truth.deformations[t].conditions) {
        ConditionRow& row = rows[{"deformation " + key, label}];
        row.condition = "deformation " + key;
        row.label = label;
        row.per_deformation = true;
        ++row.all_truths;
        if (found[t]) ++row.all_found;
        if (inScope(s, t)) {
          ++row.recall.trials;
          if (found[t]) ++row.recall.successes;
        }
      }
  }
  std::vector<ConditionRow> out;
  for (auto& kv : rows) out.push_back(kv.second);
  return out;
}

std::string summaryMarkdown(const std::vector<std::string>& names, const std::vector<CorpusSummary>& sets) {
  std::ostringstream md;
  md << "| |";
  for (const std::string& n : names) md << " " << n << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < names.size(); ++i) md << "---|";
  md << "\n";
  auto row = [&](const std::string& label, auto cell) {
    md << "| " << label << " |";
    for (const CorpusSummary& s : sets) md << " " << cell(s) << " |";
    md << "\n";
  };
  auto errors = [](const ErrorSummary& e) {
    if (e.count == 0) return std::string("-");
    return number(e.mean, "%+.3f") + " / " + number(e.median, "%.3f") + " / " + number(e.p90, "%.3f") + " (" + std::to_string(e.count) + ")";
  };
  // Times and memory are never negative: no sign, and the largest instead of a count.
  auto amounts = [](const ErrorSummary& e, const char* format) {
    if (e.count == 0) return std::string("-");
    return number(e.mean, format) + " / " + number(e.median, format) + " / " + number(e.p90, format) + " / " + number(e.max_abs, format);
  };
  row("scenes (failed runs)", [](const CorpusSummary& s) { return std::to_string(s.scenes) + " (" + std::to_string(s.failed) + ")"; });
  row("deformations in scope", [](const CorpusSummary& s) { return std::to_string(s.truths); });
  row("recall [95% Wilson]", [](const CorpusSummary& s) { return rateText(s.recall); });
  row("precision [95% Wilson]", [](const CorpusSummary& s) { return rateText(s.precision); });
  row("F1 [95% bootstrap over scenes]", [](const CorpusSummary& s) {
    return number(s.f1) + " [" + number(s.f1_interval.low, "%.2f") + ", " + number(s.f1_interval.high, "%.2f") + "]";
  });
  row("type accuracy (of the found)", [](const CorpusSummary& s) { return rateText(s.type_accuracy); });
  row("certainty AUROC (true vs false)", [](const CorpusSummary& s) { return number(s.auroc); });
  row("expected calibration error (10 bins)", [](const CorpusSummary& s) { return number(s.calibration.expected_calibration_error); });
  row("depth error, mm: mean / median abs / p90 abs (n)", [&](const CorpusSummary& s) { return errors(s.depth_error); });
  char depth_label[96], location_label[96];
  std::snprintf(depth_label, sizeof depth_label, "depth within max(%g%%, %g mm) (in scope)", 100.0 * kDepthToleranceShare,
                kDepthToleranceMm);
  std::snprintf(location_label, sizeof location_label, "location within %g mm, spacing <= %g mm (in scope)",
                kLocationToleranceMm, kLocationSpacingMm);
  row(depth_label, [](const CorpusSummary& s) { return rateText(s.depth_within_tolerance); });
  row("width error, mm: mean / median abs / p90 abs (n)", [&](const CorpusSummary& s) { return errors(s.width_error); });
  row("location error, mm: mean / median / p90 (n)", [&](const CorpusSummary& s) { return errors(s.location_error); });
  row(location_label, [](const CorpusSummary& s) { return rateText(s.location_within_tolerance); });
  row("seconds per scene: mean / median / p90 / max", [&](const CorpusSummary& s) { return amounts(s.seconds, "%.2f"); });
  row("peak memory per scene, MB: mean / median / p90 / max", [&](const CorpusSummary& s) { return amounts(s.peak_mb, "%.0f"); });
  return md.str();
}

std::string conditionsMarkdown(const std::vector<std::string>& names, const std::vector<std::vector<ConditionRow>>& sets) {
  // Every (condition, label) of any set, in order; a set without it shows "-".
  std::map<std::pair<std::string, std::string>, std::vector<const ConditionRow*>> table;
  for (std::size_t i = 0; i < sets.size(); ++i)
    for (const ConditionRow& r : sets[i]) {
      auto& cells = table[{r.condition, r.label}];
      cells.resize(sets.size(), nullptr);
      cells[i] = &r;
    }
  std::ostringstream md;
  std::string current;
  for (const auto& [key, cells] : table) {
    if (key.first != current) {
      current = key.first;
      const bool per_deformation = current.rfind("deformation ", 0) == 0;
      md << "\n**" << current << "**\n\n| " << current << " |";
      for (const std::string& n : names) md << " " << n << ": recall |" << (per_deformation ? " " + n + ": found / all |" : " " + n + ": precision |");
      md << "\n|---|";
      for (std::size_t i = 0; i < names.size(); ++i) md << "---|---|";
      md << "\n";
    }
    md << "| " << key.second << " |";
    for (const ConditionRow* r : cells) {
      if (!r) {
        md << " - | - |";
        continue;
      }
      md << " " << rateText(r->recall) << " |";
      if (r->per_deformation) md << " " << r->all_found << " / " << r->all_truths << " |";
      else md << " " << rateText(r->precision) << " |";
    }
    md << "\n";
  }
  return md.str();
}

std::string summaryCsv(const std::vector<std::string>& names, const std::vector<CorpusSummary>& sets) {
  std::ostringstream csv;
  csv << "set,scenes,failed,truths,detections,recall,recall_low,recall_high,precision,precision_low,precision_high,"
         "f1,f1_low,f1_high,type_accuracy,auroc,ece,depth_error_mean,depth_error_median_abs,width_error_mean,"
         "width_error_median_abs,location_error_median,depth_within_tolerance,location_within_tolerance,seconds_mean,"
         "seconds_p90,peak_mb_mean,peak_mb_max\n";
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const CorpusSummary& s = sets[i];
    const Interval r = s.recall.interval(), p = s.precision.interval();
    csv << csvCell(names[i]) << "," << s.scenes << "," << s.failed << "," << s.truths << "," << s.detections << ","
        << csvNumber(s.recall.value()) << "," << csvNumber(r.low) << "," << csvNumber(r.high) << "," << csvNumber(s.precision.value())
        << "," << csvNumber(p.low) << "," << csvNumber(p.high) << "," << csvNumber(s.f1) << "," << csvNumber(s.f1_interval.low) << ","
        << csvNumber(s.f1_interval.high) << "," << csvNumber(s.type_accuracy.value()) << "," << csvNumber(s.auroc) << ","
        << csvNumber(s.calibration.expected_calibration_error) << "," << csvNumber(s.depth_error.mean) << ","
        << csvNumber(s.depth_error.median) << "," << csvNumber(s.width_error.mean) << "," << csvNumber(s.width_error.median) << ","
        << csvNumber(s.location_error.median) << "," << csvNumber(s.depth_within_tolerance.value()) << ","
        << csvNumber(s.location_within_tolerance.value()) << "," << csvNumber(s.seconds.mean) << "," << csvNumber(s.seconds.p90) << ","
        << csvNumber(s.peak_mb.mean) << "," << csvNumber(s.peak_mb.max_abs) << "\n";
  }
  return csv.str();
}

std::string conditionsCsv(const std::vector<std::string>& names, const std::vector<std::vector<ConditionRow>>& sets) {
  std::ostringstream csv;
  csv << "set,condition,label,scenes,in_scope_truths,found_in_scope,recall,recall_low,recall_high,detections,"
         "true_detections,precision,precision_low,precision_high,all_truths,all_found\n";
  for (std::size_t i = 0; i < sets.size(); ++i)
    for (const ConditionRow& r : sets[i]) {
      const Interval ri = r.recall.interval(), pi = r.precision.interval();
      csv << csvCell(names[i]) << "," << csvCell(r.condition) << "," << csvCell(r.label) << "," << r.scenes << "," << r.recall.trials
          << "," << r.recall.successes << "," << csvNumber(r.recall.value()) << "," << (r.recall.trials ? csvNumber(ri.low) : "") << ","
          << (r.recall.trials ? csvNumber(ri.high) : "") << "," << (r.per_deformation ? "" : std::to_string(r.precision.trials)) << ","
          << (r.per_deformation ? "" : std::to_string(r.precision.successes)) << "," << csvNumber(r.precision.value()) << ","
          << (r.precision.trials ? csvNumber(pi.low) : "") << "," << (r.precision.trials ? csvNumber(pi.high) : "") << ","
          << r.all_truths << "," << r.all_found << "\n";
    }
  return csv.str();
}

std::string detectionsCsv(const CorpusScores& scores) {
  std::ostringstream csv;
  csv << "scene,detection_id,type,certainty,true,truth,in_scope,depth_error_mm,width_error_mm,location_error_mm\n";
  for (const SceneScore& s : scores.scenes()) {
    const std::vector<const Match*> match_of = matchOfDetection(s);
    for (std::size_t i = 0; i < s.detections.size(); ++i) {
      const Detection& d = s.detections[i];
      const Match* m = match_of[i];
      csv << csvCell(s.scene) << "," << d.id << "," << d.type << "," << csvNumber(d.certainty) << "," << (m ? 1 : 0) << ",";
      if (m) {
        const TruthDeformation& t = s.truth.deformations[m->truth];
        csv << m->truth + 1 << "," << (inScope(s, m->truth) ? 1 : 0) << "," << csvNumber(d.depth_mm - t.depth_mm) << ","
            << csvNumber(d.width_mm - 2.0 * t.radius_mm) << "," << csvNumber(m->distance_mm) << "\n";
      } else {
        csv << ",,,,\n";
      }
    }
  }
  return csv.str();
}

}  // namespace dingdent::evaluation
