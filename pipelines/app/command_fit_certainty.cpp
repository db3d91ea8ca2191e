// dingdent fit-certainty SUITE... --output MODEL.yaml: fits the certainty model (the
// probability that a candidate is real, classification/certainty_model.h) on the candidates
// of evaluate-suite runs, labelled against their truths. The built-in model is this command's
// output on the corpus's train split (config/models/certainty.yaml); a user fits their own scanner's
// labelled scans the same way and passes it as classification.bounds.certainty_model.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "dingdent/classification/certainty_fit.h"
#include "dingdent/common/error.h"
#include "dingdent/common/format.h"
#include "dingdent/evaluation/candidate_evidence.h"
#include "dingdent/evaluation/score_statistics.h"
#include "dingdent/pipeline/certainty_model_file.h"
#include "text_file.h"

namespace dingdent::app {
namespace {

struct FitArgs {
  std::vector<std::string> suites;
  std::string output;
  std::string fitted_on;
  double ridge = 1.0;
  double tolerance_mm = 2.0;
  int folds = 5;
};

// AUROC on the rows fitted: how well the model separates what it was fitted on (not evidence
// of how it does on unseen scans: evaluate-suite on a test split says that).
double fittedAuroc(const classification::CertaintyModel& model, const Eigen::MatrixXd& rows,
                   const evaluation::CandidateEvidence& evidence) {
  std::vector<double> real, other;
  for (Eigen::Index r = 0; r < rows.rows(); ++r)
    (evidence.labels[static_cast<std::size_t>(r)] ? real : other).push_back(model.probability(rows.row(r).transpose()));
  return evaluation::auroc(real, other);
}

// Each scene a group, numbered in the order the rows came.
std::vector<int> sceneGroups(const evaluation::CandidateEvidence& evidence) {
  std::vector<int> groups;
  int group = -1;
  for (std::size_t i = 0; i < evidence.scenes.size(); ++i) {
    if (i == 0 || evidence.scenes[i] != evidence.scenes[i - 1]) ++group;
    groups.push_back(group);
  }
  return groups;
}

// The out-of-fold figures: how the model does on the runs' scenes it was not fitted on.
void printCrossValidation(const FitArgs& args, const Eigen::MatrixXd& rows, const evaluation::CandidateEvidence& evidence,
                          const classification::CertaintyFitSettings& settings) {
  if (args.folds < 2) return;
  const auto p = classification::crossValidatedProbabilities(rows, evidence.labels, sceneGroups(evidence),
                                                             args.folds, evidence.features, settings);
  std::vector<double> real, other, certainty;
  std::vector<bool> correct;
  std::size_t kept_real = 0, kept = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!std::isfinite(p[i])) continue;
    (evidence.labels[i] ? real : other).push_back(p[i]);
    certainty.push_back(p[i]);
    correct.push_back(evidence.labels[i] == 1);
    if (p[i] >= 0.5) ++kept, kept_real += static_cast<std::size_t>(evidence.labels[i]);
  }
  std::printf("%d-fold cross-validation by scene: AUROC %s, ECE %s; at p >= 0.5 %zu kept, %zu of them real\n", args.folds,
              fixed(evaluation::auroc(real, other), 3).c_str(),
              fixed(evaluation::calibration(certainty, correct).expected_calibration_error, 3).c_str(), kept, kept_real);
}

void printModel(const classification::CertaintyFitResult& fit, const Eigen::MatrixXd& rows,
                const evaluation::CandidateEvidence& evidence) {
  std::printf("candidates: %zu (%zu real)\n", evidence.rows.size(), evidence.positives());
  std::printf("iterations: %d, mean log loss %s, AUROC on the rows fitted %s\n", fit.iterations, fixed(fit.log_loss, 4).c_str(),
              fixed(fittedAuroc(fit.model, rows, evidence), 3).c_str());
  std::printf("%-20s %9s %9s %9s\n", "feature", "weight", "mean", "scale");
  for (std::size_t i = 0; i < fit.model.features.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    std::printf("%-20s %9s %9s %9s\n", fit.model.features[i].c_str(), fixed(fit.model.weights(k), 3).c_str(),
                fixed(fit.model.mean(k), 3).c_str(), fixed(fit.model.scale(k), 3).c_str());
  }
}

int runFit(const FitArgs& args) {
  if (!(args.ridge >= 0.0) || !std::isfinite(args.ridge)) throw InputError("--ridge", "must be a non-negative number");
  if (!(args.tolerance_mm >= 0.0) || !std::isfinite(args.tolerance_mm))
    throw InputError("--tolerance", "must be a non-negative number of mm");
  evaluation::CandidateEvidence evidence;
  for (const auto& suite : args.suites) evaluation::addSuiteEvidence(suite, args.tolerance_mm, evidence);
  if (evidence.features != classification::evidenceNames())
    throw InputError(args.suites.front(), "its runs' evidence was measured by another version of dingdent (rerun evaluate-suite)");
  const Eigen::MatrixXd rows = evidence.matrix();
  classification::CertaintyFitSettings settings;
  settings.ridge = args.ridge;
  settings.directions = classification::evidenceDirections();
  classification::CertaintyFitResult fit;
  try {
    fit = classification::fitCertaintyModel(rows, evidence.labels, evidence.features, settings);
  } catch (const std::invalid_argument& e) {
    throw InputError(args.suites.front(), e.what());
  }
  fit.model.fitted_on = args.fitted_on.empty() ? std::to_string(evidence.rows.size()) + " candidates of " +
                                                     std::to_string(args.suites.size()) + " evaluate-suite folder(s)"
                                               : args.fitted_on;
  printModel(fit, rows, evidence);
  printCrossValidation(args, rows, evidence, settings);
  writeTextAtomically(args.output, pipeline::certaintyModelYaml(fit.model));
  std::printf("model: %s\n", args.output.c_str());
  return 0;
}

}  // namespace

void addFitCertaintyCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<FitArgs>();
  CLI::App* cmd = app.add_subcommand("fit-certainty",
                                     "fit the certainty model (probability that a candidate is real) on evaluate-suite runs");
  cmd->add_option("suite", args->suites, "evaluate-suite output folder(s) (SUITE/runs/NAME/report.json)")->required();
  cmd->add_option("-o,--output", args->output, "the model's YAML file (e.g. config/models/certainty.yaml)")->required();
  cmd->add_option("--fitted-on", args->fitted_on, "what the runs were, recorded in the model (default: a count)");
  cmd->add_option("--ridge", args->ridge, "L2 weight on the standardised weights")->capture_default_str();
  cmd->add_option("--tolerance", args->tolerance_mm, "a candidate is real within a truth's radius + this, mm")->capture_default_str();
  cmd->add_option("--folds", args->folds, "cross-validation folds by scene for the out-of-fold figures (0: none)")->capture_default_str();
  cmd->callback([args, &action] { action = [args] { return runFit(*args); }; });
}

}  // namespace dingdent::app
