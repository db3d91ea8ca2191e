// The rows the certainty model is fitted on: each candidate of a run labelled real when a
// truth of its type lies within reach, many candidates to one truth.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "dingdent/common/error.h"
#include "dingdent/evaluation/candidate_evidence.h"

using namespace dingdent;

namespace {
nlohmann::json candidate(const char* type, double x, double y, double z, double first) {
  return {{"id", 1}, {"type", type}, {"centroid", {x, y, z}}, {"x", {first, 0.5}}};
}

nlohmann::json reportWith(const nlohmann::json& candidates) {
  nlohmann::json bounds = {{"name", "classification.bounds"},
                           {"evidence", {{"features", {"depth_to_noise", "fill"}}, {"candidates", candidates}}}};
  nlohmann::json report;
  report["stages"] = nlohmann::json::array({nlohmann::json{{"name", "analysis.octree"}}, bounds});
  return report;
}

evaluation::GroundTruth oneDentAt(double x, double y, double radius) {
  evaluation::GroundTruth truth;
  evaluation::TruthDeformation dent;
  dent.type = "dent";
  dent.center = Eigen::Vector3d(x, y, 0.0);
  dent.radius_mm = radius;
  truth.deformations.push_back(dent);
  return truth;
}
}  // namespace

TEST(CandidateEvidence, RealWithinTheTruthsReachAndOfItsTypeOnly) {
  const auto report = reportWith(nlohmann::json::array({candidate("dent", 108.0, 100.0, 0.0, 3.0),   // 8 mm off a 7 mm dent: within 7 + 2
                                  candidate("dent", 103.0, 100.0, 0.0, 2.5),   // a second view of it: real too
                                  candidate("ding", 100.0, 100.0, 0.0, 2.0),   // right place, wrong type
                                  candidate("dent", 110.0, 100.0, 0.0, 1.0)}));  // 10 mm off: beyond the reach
  evaluation::CandidateEvidence evidence;
  evaluation::addRunEvidence(report, oneDentAt(100.0, 100.0, 7.0), 2.0, "r.json", evidence);
  EXPECT_EQ(evidence.labels, (std::vector<int>{1, 1, 0, 0}));
  EXPECT_EQ(evidence.positives(), 2u);
  ASSERT_EQ(evidence.matrix().rows(), 4);
  EXPECT_DOUBLE_EQ(evidence.matrix()(1, 0), 2.5);
  EXPECT_EQ(evidence.features, (std::vector<std::string>{"depth_to_noise", "fill"}));
}

TEST(CandidateEvidence, ARunWithoutEvidenceOrWithOtherFeaturesIsRefusedByName) {
  evaluation::CandidateEvidence evidence;
  try {
    evaluation::addRunEvidence(nlohmann::json{{"stages", nlohmann::json::array()}}, {}, 2.0, "runs/a/report.json", evidence);
    FAIL() << "a report without evidence was read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "runs/a/report.json");
  }
  evidence.features = {"something", "else"};
  EXPECT_THROW(evaluation::addRunEvidence(reportWith(nlohmann::json::array({candidate("dent", 0, 0, 0, 1)})), {}, 2.0, "b.json", evidence), InputError);
  evidence.features.clear();
  auto bad = reportWith(nlohmann::json::array({candidate("dent", 0, 0, 0, 1)}));
  bad["stages"][1]["evidence"]["candidates"][0]["x"] = {1.0};
  EXPECT_THROW(evaluation::addRunEvidence(bad, {}, 2.0, "c.json", evidence), InputError);
}
