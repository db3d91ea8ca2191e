#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "test_support.h"

namespace fs = std::filesystem;
using dingdent::test::runCommand;
using dingdent::test::writeTextFile;

namespace {
bool haveBinary() { return fs::exists(dingdent::test::dingdentBinary()); }
std::string bin() { return dingdent::test::dingdentBinary().string(); }
}  // namespace

TEST(EvaluateCommand, PrintsTheMetrics) {
  if (!haveBinary()) GTEST_SKIP() << "skipped: the dingdent binary is not built";
  dingdent::test::TempDir dir;
  writeTextFile(dir / "t.json", R"({"deformations": [
      {"type": "dent", "center": [0, 0, 0], "radius_mm": 10, "depth_mm": 2},
      {"type": "ding", "center": [100, 0, 0], "radius_mm": 10, "depth_mm": 2}]})");
  writeTextFile(dir / "r.json", R"({"schema": "dingdent.report/1", "deformations": [
      {"id": 1, "type": "dent", "certainty": 0.7, "centroid": [3, 4, 0]},
      {"id": 2, "type": "dent", "certainty": 0.6, "centroid": [300, 0, 0]}]})");
  const auto r = runCommand(bin() + " evaluate --truth " + (dir / "t.json").string() + " --report " + (dir / "r.json").string() +
                            " --json " + (dir / "e.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string json = dingdent::test::readTextFile(dir / "e.json");
  EXPECT_NE(json.find("\"true_positives\": 1"), std::string::npos) << json;
  EXPECT_NE(json.find("\"false_alarms\""), std::string::npos) << json;
  for (const char* s : {"truths: 2", "detections: 2", "true positives: 1", "recall: 0.500", "precision: 0.500",
                        "F1: 0.500", "type accuracy: 1.000", "mean localization error: 5.000 mm"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
}

TEST(EvaluateCommand, PrintsTheTargetScopeLine) {
  if (!haveBinary()) GTEST_SKIP() << "skipped: the dingdent binary is not built";
  dingdent::test::TempDir dir;
  // Truth 1 in scope (2 mm >= 5 x 0.1 mm); truth 2 too shallow (0.3 mm): out of scope.
  writeTextFile(dir / "t.json", R"({"noise_sigma_mm": 0.1, "operator": {"min_size_mm": 8, "max_size_mm": 50},
    "deformations": [
      {"type": "dent", "center": [0, 0, 0], "radius_mm": 10, "depth_mm": 2},
      {"type": "ding", "center": [100, 0, 0], "radius_mm": 10, "depth_mm": 0.3}]})");
  // One detection on the out-of-scope ding, one false alarm; the dent is missed.
  writeTextFile(dir / "r.json", R"({"schema": "dingdent.report/1", "deformations": [
      {"id": 1, "type": "ding", "certainty": 0.7, "centroid": [101, 0, 0]},
      {"id": 2, "type": "dent", "certainty": 0.6, "centroid": [300, 0, 0]}]})");
  const auto r = runCommand(bin() + " evaluate --truth " + (dir / "t.json").string() + " --report " + (dir / "r.json").string() +
                            " --json " + (dir / "e.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* s : {"truths: 2", "true positives: 1", "false positives: 1", "false negatives: 1",
                        "target scope (diameter 8-50 mm, depth >= 5 x noise 0.1 mm): truths 1, TP 0, FP 1, FN 1, "
                        "recall 0.000, precision 0.000, type accuracy -; out of scope 1, found 1 (not counted)",
                        "match: truth 2 (ding) <- detection 1 (ding), 1.000 mm, out of target scope\n",
                        "missed: truth 1 (dent) at 0.0, 0.0, 0.0\n"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
  const auto json = nlohmann::json::parse(dingdent::test::readTextFile(dir / "e.json"));
  EXPECT_EQ(json["metrics"]["true_positives"], 1);
  EXPECT_EQ(json["target_metrics"]["true_positives"], 0);
  EXPECT_EQ(json["target_metrics"]["false_positives"], 1);
  EXPECT_EQ(json["target_metrics"]["out_of_scope_matches"], 1);
}

TEST(EvaluateCommand, MissingOrEmptyFilesExitTwo) {
  if (!haveBinary()) GTEST_SKIP() << "skipped: the dingdent binary is not built";
  dingdent::test::TempDir dir;
  writeTextFile(dir / "t.json", R"({"deformations": []})");
  writeTextFile(dir / "empty.json", "");
  auto r = runCommand(bin() + " evaluate --truth " + (dir / "t.json").string() + " --report " + (dir / "none.json").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  r = runCommand(bin() + " evaluate --truth " + (dir / "t.json").string() + " --report " + (dir / "empty.json").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("empty"), std::string::npos) << r.err;
}

TEST(EvaluateSuiteCommand, EmptyFolderIsAnError) {
  if (!haveBinary()) GTEST_SKIP() << "skipped: the dingdent binary is not built";
  dingdent::test::TempDir dir;
  const auto r = runCommand(bin() + " evaluate-suite " + dir.path().string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("truth"), std::string::npos) << r.err;
}

// An 80 x 60 mm panel with one 20 x 1.5 mm dent, scanned from 400 mm above (dingdent synth).
const char* const kOneDentSpec = R"(
defaults:
  panel: {size_mm: [80, 60]}
  scanner: {viewpoint: [0, 0, 400], spacing_mm: 1.5, noise_sigma_mm: 0.02}
  operator: {min_size_mm: 10, max_size_mm: 30}
scans:
  - name: one_dent
    deformations: [{type: dent, position: [5, 0], diameter_mm: 20, depth_mm: 1.5}]
)";

TEST(EvaluateSuiteCommand, RunsEveryScanWithATruthAndWritesTheTables) {
  if (!haveBinary()) GTEST_SKIP() << "skipped: the dingdent binary is not built";
  dingdent::test::TempDir dir;
  writeTextFile(dir / "spec.yaml", std::string(kOneDentSpec) + "  - name: clean\n");
  const auto scans = dir / "scans";
  auto r = runCommand(bin() + " -q synth " + (dir / "spec.yaml").string() + " --output " + scans.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  writeTextFile(scans / "stray.ply", "not a scan without a truth: ignored");
  for (const char* mode : {"", " --subprocess"}) {
    SCOPED_TRACE(mode);
    const auto out = dir / (std::string("suite") + (*mode ? "-sub" : ""));
    r = runCommand(bin() + " -q evaluate-suite " + scans.string() + " --output " + out.string() + mode);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string csv = dingdent::test::readTextFile(out / "suite.csv");
    EXPECT_NE(csv.find("\nclean,ok,0,"), std::string::npos) << csv;
    EXPECT_NE(csv.find("\none_dent,ok,1,"), std::string::npos) << csv;
    EXPECT_NE(csv.find("\ntotal,ok,1,"), std::string::npos) << csv;
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4) << csv;
    // The target-scope columns come after the old ones: the 20 x 1.5 mm dent at noise
    // 0.02 mm and range 10-30 mm is in scope.
    EXPECT_NE(csv.find(",mean_localization_mm,seconds,target_truths,"), std::string::npos) << csv;
    const auto begin = csv.find("\none_dent,ok,") + 1;
    std::vector<std::string> cells;
    std::string cell;
    for (char c : csv.substr(begin, csv.find('\n', begin) - begin) + ",") {
      if (c != ',') { cell += c; continue; }
      cells.push_back(cell);
      cell.clear();
    }
    ASSERT_EQ(cells.size(), 22u) << csv;
    EXPECT_EQ(cells[13], "1") << csv;  // target_truths
    EXPECT_EQ(cells[20], "0") << csv;  // out_of_scope_truths
    const std::string md = dingdent::test::readTextFile(out / "suite.md");
    EXPECT_NE(md.find("## Target scope"), std::string::npos) << md;
    EXPECT_NE(md.find("| scan | truths in scope | TP | FP | FN |"), std::string::npos) << md;
    const auto eval = nlohmann::json::parse(dingdent::test::readTextFile(out / "runs" / "one_dent" / "evaluation.json"));
    EXPECT_EQ(eval["target_metrics"]["truths"], 1);
    EXPECT_EQ(eval["target_scope"]["noise_sigma_mm"], 0.02);
    EXPECT_TRUE(fs::exists(out / "suite.md"));
    EXPECT_TRUE(fs::exists(out / "runs" / "one_dent" / "report.json"));
    EXPECT_TRUE(fs::exists(out / "runs" / "one_dent" / "evaluation.json"));
    EXPECT_NE(r.out.find("| one_dent | 1 |"), std::string::npos) << r.out;
  }
}

// --withhold-viewpoint: the runs are not told the truth's viewpoint (in process and in child
// processes alike), and the tables say so, so that type accuracy without it can be measured.
TEST(EvaluateSuiteCommand, WithholdViewpointLeavesTheOutsideToTheScan) {
  if (!haveBinary()) GTEST_SKIP() << "skipped: the dingdent binary is not built";
  dingdent::test::TempDir dir;
  writeTextFile(dir / "spec.yaml", kOneDentSpec);
  const auto scans = dir / "scans";
  auto r = runCommand(bin() + " -q synth " + (dir / "spec.yaml").string() + " --output " + scans.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto source = [](const fs::path& out) {
    return nlohmann::json::parse(dingdent::test::readTextFile(out / "runs" / "one_dent" / "report.json"))
        .value("viewpoint_source", "");
  };
  for (const char* mode : {"", " --jobs 2"}) {
    SCOPED_TRACE(mode);
    const auto given = dir / (std::string("given") + (*mode ? "-jobs" : ""));
    r = runCommand(bin() + " -q evaluate-suite " + scans.string() + " --output " + given.string() + mode);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(source(given), "--viewpoint");
    EXPECT_NE(dingdent::test::readTextFile(given / "scores.md").find("given the truth's viewpoint"), std::string::npos);
    const auto withheld = dir / (std::string("withheld") + (*mode ? "-jobs" : ""));
    r = runCommand(bin() + " -q evaluate-suite " + scans.string() + " --withhold-viewpoint --output " + withheld.string() + mode);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string decided = source(withheld);
    EXPECT_NE(decided, "--viewpoint");
    EXPECT_FALSE(decided.empty());
    for (const char* table : {"scores.md", "suite.md"})
      EXPECT_NE(dingdent::test::readTextFile(withheld / table).find("Viewpoint withheld (--withhold-viewpoint)"), std::string::npos)
          << table;
  }
}

TEST(EvaluateSuiteCommand, AScanThatFailsIsARowNotAnAbort) {
  if (!haveBinary()) GTEST_SKIP() << "skipped: the dingdent binary is not built";
  dingdent::test::TempDir dir;
  writeTextFile(dir / "broken.truth.json", R"({"deformations": [{"type": "dent", "center": [0,0,0], "radius_mm": 5, "depth_mm": 1}]})");
  writeTextFile(dir / "broken.ply", "ply\nformat ascii 1.0\nelement vertex 3\n");  // truncated
  writeTextFile(dir / "orphan.truth.json", R"({"deformations": []})");        // no scan beside it
  const auto r = runCommand(bin() + " -q evaluate-suite " + dir.path().string() + " --output " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = dingdent::test::readTextFile(dir / "out" / "suite.csv");
  EXPECT_NE(csv.find("\nbroken,failed: "), std::string::npos) << csv;
  EXPECT_NE(csv.find("\norphan,failed: "), std::string::npos) << csv;
  EXPECT_NE(csv.find("\ntotal,ok,1,0,0,0,1,0.000,"), std::string::npos) << csv;
}

// The corpus end to end, small: two splits drawn by `synth --split --jobs`, scored side by side
// by `evaluate-suite --jobs` (each scene in its own process, so its memory is measured).
TEST(EvaluateSuiteCommand, CorpusSplitsSideBySideWithIntervalsAndConditions) {
  if (!haveBinary()) GTEST_SKIP() << "skipped: the dingdent binary is not built";
  dingdent::test::TempDir dir;
  writeTextFile(dir / "corpus.yaml", R"(
distributions:
  seed: 77
  scenes: 6
  split: {train: [1, 3], test: [4, 6], sealed: [7, 7]}
  points_budget: 15000
  model_share: 0
  real_share: 0
  spacing_mm: [1.5, 3]
  crop_mm: [150, 200]
)");
  for (const char* split : {"train", "test"}) {
    const auto r = runCommand(bin() + " -q synth " + (dir / "corpus.yaml").string() + " --split " + split + " --jobs 2 --output " +
                              (dir / split).string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  std::size_t truths = 0;
  for (const auto& e : fs::directory_iterator(dir / "train")) truths += e.path().string().find(".truth.json") != std::string::npos;
  EXPECT_EQ(truths, 3u) << "scenes 1-3 are the train split";
  const auto r = runCommand(bin() + " -q evaluate-suite " + (dir / "train").string() + " " + (dir / "test").string() +
                            " --jobs 2 --output " + (dir / "scores").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string md = dingdent::test::readTextFile(dir / "scores" / "scores.md");
  for (const char* s : {"| | train | test |", "recall [95% Wilson]", "F1 [95% bootstrap over scenes]", "certainty AUROC",
                        "**spacing**", "**deformation profile**", "peak memory per scene"})
    EXPECT_NE(md.find(s), std::string::npos) << s << "\n" << md;
  const std::string summary = dingdent::test::readTextFile(dir / "scores" / "summary.csv");
  EXPECT_EQ(summary.rfind("set,scenes,failed,truths,", 0), 0u) << summary;
  EXPECT_NE(summary.find("\ntrain,3,0,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\ntest,3,0,"), std::string::npos) << summary;
  // Peak memory was measured (the last two columns are not empty).
  EXPECT_EQ(summary.find(",\n"), std::string::npos) << summary;
  EXPECT_TRUE(fs::exists(dir / "scores" / "train" / "suite.csv"));
  EXPECT_TRUE(fs::exists(dir / "scores" / "test" / "runs"));
  EXPECT_TRUE(fs::exists(dir / "scores" / "train-detections.csv"));
  const std::string conditions = dingdent::test::readTextFile(dir / "scores" / "conditions.csv");
  EXPECT_NE(conditions.find("train,units,"), std::string::npos) << conditions;
}
