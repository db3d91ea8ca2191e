#include "dingdent/evaluation/candidate_evidence.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>

#include "dingdent/common/error.h"
#include "json_file.h"

namespace dingdent::evaluation {
namespace {
const nlohmann::json* boundsEvidence(const nlohmann::json& report) {
  if (!report.contains("stages") || !report["stages"].is_array()) return nullptr;
  for (const auto& stage : report["stages"])
    if (stage.value("name", "") == "classification.bounds" && stage.contains("evidence")) return &stage["evidence"];
  return nullptr;
}

bool isReal(const std::string& type, const Eigen::Vector3d& centroid, const GroundTruth& truth, double tolerance_mm) {
  return std::any_of(truth.deformations.begin(), truth.deformations.end(), [&](const TruthDeformation& t) {
    const double reach = t.radius_mm + tolerance_mm;
    return t.type == type && (t.center - centroid).squaredNorm() <= reach * reach;
  });
}
}  // namespace

Eigen::MatrixXd CandidateEvidence::matrix() const {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(features.size()));
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t c = 0; c < features.size(); ++c) m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows[r][c];
  return m;
}

std::size_t CandidateEvidence::positives() const {
  return static_cast<std::size_t>(std::count(labels.begin(), labels.end(), 1));
}

void addRunEvidence(const nlohmann::json& report, const GroundTruth& truth, double tolerance_mm, const std::string& origin,
                    CandidateEvidence& evidence) {
  const nlohmann::json* found = boundsEvidence(report);
  if (!found) throw InputError(origin, "has no classification.bounds evidence (run the chain with decision: probability)");
  try {
    const auto features = (*found).at("features").get<std::vector<std::string>>();
    if (evidence.features.empty()) evidence.features = features;
    if (features != evidence.features) throw InputError(origin, "its evidence has other features than the runs read before");
    for (const auto& c : (*found).at("candidates")) {
      const auto x = c.at("x").get<std::vector<double>>();
      if (x.size() != features.size()) throw InputError(origin, "a candidate's evidence has the wrong length");
      const auto p = c.at("centroid").get<std::vector<double>>();
      if (p.size() != 3) throw InputError(origin, "a candidate's centroid is not x,y,z");
      evidence.rows.push_back(x);
      evidence.labels.push_back(isReal(c.at("type").get<std::string>(), {p[0], p[1], p[2]}, truth, tolerance_mm) ? 1 : 0);
      evidence.scenes.push_back(origin);
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(origin, std::string("unreadable classification.bounds evidence: ") + e.what());
  }
}

void addSuiteEvidence(const std::string& suite_dir, double tolerance_mm, CandidateEvidence& evidence) {
  namespace fs = std::filesystem;
  const fs::path runs = fs::path(suite_dir) / "runs";
  std::error_code ec;
  if (!fs::is_directory(runs, ec)) throw InputError(suite_dir, "has no runs/ folder (an evaluate-suite output is needed)");
  std::vector<fs::path> reports;
  for (const auto& entry : fs::directory_iterator(runs))
    if (fs::is_regular_file(entry.path() / "report.json")) reports.push_back(entry.path() / "report.json");
  if (reports.empty()) throw InputError(runs.string(), "holds no NAME/report.json");
  std::sort(reports.begin(), reports.end());
  for (const auto& path : reports) {
    const nlohmann::json report = detail::readJsonFile(path.string(), "report");
    const fs::path input = report.value("input", "");
    const std::string name = path.parent_path().filename().string();
    const fs::path truth_path = input.parent_path() / (name + ".truth.json");
    if (input.empty() || !fs::exists(truth_path))
      throw InputError(path.string(), "its truth " + truth_path.string() + " is not there (run fit-certainty from where evaluate-suite ran)");
    addRunEvidence(report, readGroundTruth(truth_path.string()), tolerance_mm, path.string(), evidence);
  }
}

}  // namespace dingdent::evaluation
