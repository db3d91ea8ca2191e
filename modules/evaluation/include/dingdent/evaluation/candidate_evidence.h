#pragma once
// The rows the certainty model is fitted on (classification/certainty_fit.h): every
// candidate classification.bounds weighed by probability in a run (report.json's
// classification.bounds stage entry, "evidence": {"features": [...], "candidates": [{"id",
// "type", "centroid", "x": [...]}]}), labelled against the scan's truth.
//
// A candidate is real (label 1) when a truth deformation of its type has its centre within
// the truth's radius + tolerance of the candidate's centroid: the detection matcher's reach,
// but many-to-one, because the model judges each candidate on its own (two views of one dent
// are both real; which is reported is decided after). Truths outside the operator's range or
// below the noise count as real too: a real deformation of the wrong size is the size
// bounds' business, not the certainty's.
#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include <string>
#include <vector>

#include "dingdent/evaluation/ground_truth.h"

namespace dingdent::evaluation {

struct CandidateEvidence {
  std::vector<std::string> features;  // from the first run read; every run must agree
  std::vector<std::vector<double>> rows;
  std::vector<int> labels;
  std::vector<std::string> scenes;    // the run each row came from

  Eigen::MatrixXd matrix() const;
  std::size_t positives() const;
};

// Adds the candidates of one run's report.json (parsed) to `evidence`. Throws InputError
// naming `origin` when the report has no classification.bounds evidence (a chain without
// decision: probability) or its features disagree with the rows already read.
void addRunEvidence(const nlohmann::json& report, const GroundTruth& truth, double tolerance_mm, const std::string& origin,
                    CandidateEvidence& evidence);

// Adds every run of an evaluate-suite output folder (SUITE/runs/NAME/report.json), each
// labelled against NAME.truth.json beside the scan its report names as "input" (resolved from
// the current folder, as evaluate-suite wrote it). Throws InputError when the folder holds no
// runs, or a run's truth cannot be found.
void addSuiteEvidence(const std::string& suite_dir, double tolerance_mm, CandidateEvidence& evidence);

}  // namespace dingdent::evaluation
