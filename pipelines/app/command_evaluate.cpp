// dingdent evaluate --truth T.json --report R.json: scores one report against its truth.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "commands.h"
#include "dingdent/common/error.h"
#include "dingdent/evaluation/detection_matcher.h"
#include "dingdent/evaluation/evaluation_json.h"
#include "dingdent/evaluation/suite_table.h"

namespace dingdent::app {
namespace {

struct EvaluateArgs {
  std::string truth, report, json_path;
  double tolerance_mm = 2.0;
};

int runEvaluate(const EvaluateArgs& args) {
  if (!(args.tolerance_mm >= 0.0) || !std::isfinite(args.tolerance_mm))
    throw InputError("--tolerance", "must be a non-negative number of mm");
  const evaluation::GroundTruth truth = evaluation::readGroundTruth(args.truth);
  const evaluation::DetectionReport report = evaluation::readDetectionReport(args.report);
  evaluation::DetectionMatcher matcher;
  matcher.setTolerance(args.tolerance_mm);
  const evaluation::EvaluationResult r = matcher.match(truth, report.detections);
  const evaluation::EvaluationMetrics& m = r.metrics;
  std::printf("truths: %zu\n", m.truths);
  std::printf("detections: %zu\n", m.detections);
  std::printf("true positives: %zu\n", m.true_positives);
  std::printf("false positives: %zu\n", m.falsePositives());
  std::printf("false negatives: %zu\n", m.falseNegatives());
  std::printf("recall: %s\n", evaluation::formatRatio(m.recall()).c_str());
  std::printf("precision: %s\n", evaluation::formatRatio(m.precision()).c_str());
  std::printf("F1: %s\n", evaluation::formatRatio(m.f1()).c_str());
  std::printf("type accuracy: %s\n", evaluation::formatRatio(m.typeAccuracy()).c_str());
  const double loc = m.meanLocalizationError();
  std::printf("mean localization error: %s\n", std::isnan(loc) ? "-" : (evaluation::formatRatio(loc) + " mm").c_str());
  const evaluation::EvaluationMetrics& tm = r.target.metrics;
  std::printf("target scope (%s): truths %zu, TP %zu, FP %zu, FN %zu, recall %s, precision %s, type accuracy %s; "
              "out of scope %zu, found %zu (not counted)\n",
              evaluation::describeTargetScope(truth).c_str(), tm.truths, tm.true_positives, tm.falsePositives(),
              tm.falseNegatives(), evaluation::formatRatio(tm.recall()).c_str(), evaluation::formatRatio(tm.precision()).c_str(),
              evaluation::formatRatio(tm.typeAccuracy()).c_str(), r.target.out_of_scope_truths, r.target.out_of_scope_matches);
  const char* out_of_scope = ", out of target scope";
  for (const evaluation::Match& match : r.matches) {
    const auto& t = truth.deformations[match.truth];
    const auto& d = report.detections[match.detection];
    std::printf("match: truth %zu (%s) <- detection %lld (%s), %.3f mm%s%s\n", match.truth + 1, t.type.c_str(), d.id,
                d.type.c_str(), match.distance_mm, match.type_correct ? "" : ", wrong type",
                r.truth_in_target_scope[match.truth] ? "" : out_of_scope);
  }
  for (std::size_t t : r.missed_truths)
    std::printf("missed: truth %zu (%s) at %.1f, %.1f, %.1f%s\n", t + 1, truth.deformations[t].type.c_str(),
                truth.deformations[t].center.x(), truth.deformations[t].center.y(), truth.deformations[t].center.z(),
                r.truth_in_target_scope[t] ? "" : out_of_scope);
  for (std::size_t d : r.false_detections)
    std::printf("false alarm: detection %lld (%s) at %.1f, %.1f, %.1f\n", report.detections[d].id,
                report.detections[d].type.c_str(), report.detections[d].centroid.x(), report.detections[d].centroid.y(),
                report.detections[d].centroid.z());
  if (!args.json_path.empty()) {
    std::ofstream out(args.json_path, std::ios::binary);
    out << evaluation::evaluationToJson(r, truth, report.detections).dump(2) << "\n";
    if (!out) throw InputError(args.json_path, "cannot write");
  }
  return 0;
}

}  // namespace

void addEvaluateCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* cmd = app.add_subcommand("evaluate", "score a report.json against a NAME.truth.json");
  cmd->add_option("--truth", args->truth, "ground truth (NAME.truth.json from dingdent synth)")->required();
  cmd->add_option("--report", args->report, "report.json from dingdent run")->required();
  cmd->add_option("--tolerance", args->tolerance_mm,
                  "a detection matches a truth within radius_mm + this many mm of its centre")->capture_default_str();
  cmd->add_option("--json", args->json_path, "also write the metrics, matches, misses and false alarms to this JSON file");
  cmd->callback([args, &action] { action = [args] { return runEvaluate(*args); }; });
}

}  // namespace dingdent::app
