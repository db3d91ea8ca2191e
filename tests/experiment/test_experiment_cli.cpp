// `dingdent experiment` end to end on two tiny committed scans and a two-value sweep.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"
#include "tiny_experiment.h"

namespace fs = std::filesystem;
using dingdent::test::readTextFile;
using dingdent::test::runCommand;
using dingdent::test::TempDir;
using dingdent::test::writeTextFile;

namespace {
bool haveBinary() { return fs::exists(dingdent::test::dingdentBinary()); }
std::string bin() { return dingdent::test::dingdentBinary().string(); }

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) out.push_back(line);
  return out;
}

void makeExperiment(const TempDir& dir, bool with_broken_scan) { dingdent::test::makeTinyExperiment(dir.path(), with_broken_scan); }

const char* kSummaryHeader =
    "chain,scan_set,point,x,analysis.octree.cell_fraction,scans,failed,truths,detections,rejected,true_positives,"
    "false_positives,false_negatives,recall,precision,f1,type_accuracy,mean_localization_mm,seconds,target_truths,"
    "target_true_positives,target_false_positives,target_recall,target_precision,target_type_accuracy";
const char* kScanHeader =
    "chain,scan_set,point,scan,status,truths,detections,rejected,true_positives,false_positives,false_negatives,recall,"
    "precision,f1,type_accuracy,mean_localization_mm,certainties,seconds,error,target_truths,target_true_positives,"
    "target_false_positives";
}  // namespace

TEST(ExperimentCommand, OneRowPerSweepValueAndOnePerScanAndRerunsNothing) {
  if (!haveBinary()) GTEST_SKIP() << "skipped: the dingdent binary is not built";
  TempDir dir;
  makeExperiment(dir, false);
  const std::string cmd = "env -u DISPLAY " + bin() + " -q experiment " + (dir / "exp.yaml").string() + " --jobs 2 --output " +
                          (dir / "out").string();
  const auto first = runCommand(cmd);
  ASSERT_EQ(first.exit_code, 0) << first.err << first.out;
  EXPECT_NE(first.out.find("4 runs: 4 run now, 0 resumed, 0 failed"), std::string::npos) << first.out;

  const auto summary = lines(readTextFile(dir / "out" / "results.csv"));
  ASSERT_EQ(summary.size(), 3u) << readTextFile(dir / "out" / "results.csv");
  EXPECT_EQ(summary[0], kSummaryHeader);
  EXPECT_EQ(summary[1].rfind("default,small,cell_fraction=1.0,1,1.0,2,0,2,", 0), 0u) << summary[1];
  EXPECT_EQ(summary[2].rfind("default,small,cell_fraction=0.8,0.8,0.8,2,0,2,", 0), 0u) << summary[2];
  const auto scans = lines(readTextFile(dir / "out" / "results_scans.csv"));
  ASSERT_EQ(scans.size(), 5u);
  EXPECT_EQ(scans[0], kScanHeader);
  for (std::size_t i = 1; i < scans.size(); ++i) EXPECT_NE(scans[i].find(",ok,1,"), std::string::npos) << scans[i];
  // Both small dents are found with the default chain at the default cell fraction; both are in
  // the target scope (exact meshes: no noise), so the scope columns say the same.
  EXPECT_NE(summary[1].find(",2,0,2,2,"), std::string::npos) << summary[1];
  EXPECT_NE(summary[1].find(",2,2,0,1.000,1.000,1.000"), std::string::npos) << summary[1];

  const std::string md = readTextFile(dir / "out" / "results.md");
  EXPECT_NE(md.find("## tiny"), std::string::npos);
  EXPECT_NE(md.find("| default | small | cell_fraction=0.8 | 2 | 2 |"), std::string::npos) << md;
  // The scope's recall and precision with their 95% Wilson intervals: 2 of 2 is [0.34, 1.00].
  EXPECT_NE(md.find("| 2 | 1.000 [0.34, 1.00] | 1.000 [0.34, 1.00] | 1.000 |"), std::string::npos) << md;
  EXPECT_NE(md.find("_No plot: no display"), std::string::npos) << md;  // DISPLAY unset: skipped, said so
  const fs::path report = dir / "out" / "runs" / "default" / "analysis.octree.cell_fraction__cell_fraction_1.0" / "small" /
                          "artificial_flat_small_dent" / "report.json";
  ASSERT_TRUE(fs::exists(report));
  EXPECT_TRUE(fs::exists(report.parent_path() / "evaluation.json"));
  const auto stamp = fs::last_write_time(report);

  const auto second = runCommand(cmd);
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_NE(second.out.find("4 runs: 0 run now, 4 resumed, 0 failed"), std::string::npos) << second.out;
  EXPECT_EQ(fs::last_write_time(report), stamp);
  EXPECT_EQ(lines(readTextFile(dir / "out" / "results.csv")), summary);

  // Changing the sweep reruns only what changed.
  std::string exp = readTextFile(dir / "exp.yaml");
  exp.replace(exp.find("0.8]"), 4, "0.9]");
  writeTextFile(dir / "exp.yaml", exp);
  const auto third = runCommand(cmd);
  ASSERT_EQ(third.exit_code, 0) << third.err;
  EXPECT_NE(third.out.find("4 runs: 2 run now, 2 resumed, 0 failed"), std::string::npos) << third.out;
}

TEST(ExperimentCommand, AFailingRunIsRecordedAndTheRestContinue) {
  if (!haveBinary()) GTEST_SKIP() << "skipped: the dingdent binary is not built";
  TempDir dir;
  makeExperiment(dir, true);
  const auto r = runCommand("env -u DISPLAY " + bin() + " -q experiment " + (dir / "exp.yaml").string() + " --output " +
                            (dir / "out").string());
  EXPECT_EQ(r.exit_code, 1) << r.err << r.out;  // ran, with failures
  EXPECT_NE(r.out.find("6 runs: 6 run now, 0 resumed, 2 failed"), std::string::npos) << r.out;
  const auto summary = lines(readTextFile(dir / "out" / "results.csv"));
  ASSERT_EQ(summary.size(), 3u);
  // 3 scans, 1 failed, 3 truths (the broken scan's one counts as missed), 2 found; in scope too.
  EXPECT_EQ(summary[1].rfind("default,small,cell_fraction=1.0,1,1.0,3,1,3,", 0), 0u) << summary[1];
  EXPECT_NE(summary[1].find(",3,2,0,0.667,1.000,1.000"), std::string::npos) << summary[1];
  const auto scans = lines(readTextFile(dir / "out" / "results_scans.csv"));
  ASSERT_EQ(scans.size(), 7u);
  int failed = 0, ok = 0;
  for (std::size_t i = 1; i < scans.size(); ++i) {
    if (scans[i].find(",broken,failed,1,") != std::string::npos) {
      ++failed;
      EXPECT_NE(scans[i].find("dingdent run exited 2"), std::string::npos) << scans[i];
    } else if (scans[i].find(",ok,1,") != std::string::npos) {
      ++ok;
    }
  }
  EXPECT_EQ(failed, 2);
  EXPECT_EQ(ok, 4);
  EXPECT_NE(readTextFile(dir / "out" / "results.md").find("failed: dingdent run exited 2"), std::string::npos);
}

TEST(ExperimentCommand, BadExperimentFileExitsTwo) {
  if (!haveBinary()) GTEST_SKIP() << "skipped: the dingdent binary is not built";
  TempDir dir;
  writeTextFile(dir / "exp.yaml", "chains: [{name: a}]\nscan_sets: [{name: s, path: nowhere}]\n");
  const auto r = runCommand(bin() + " experiment " + (dir / "exp.yaml").string() + " --output " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("dingdent: error: scan set s"), std::string::npos) << r.err;
}

TEST(ExperimentCommand, PlotsUnderAVirtualDisplay) {
  if (!haveBinary()) GTEST_SKIP() << "skipped: the dingdent binary is not built";
  if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0) GTEST_SKIP() << "skipped: xvfb-run is not installed";
  TempDir dir;
  makeExperiment(dir, false);
  const auto r = runCommand("xvfb-run -a " + bin() + " -q experiment " + (dir / "exp.yaml").string() + " --output " +
                            (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path png = dir / "out" / "recall_precision.png";
  ASSERT_TRUE(fs::exists(png)) << readTextFile(dir / "out" / "results.md");
  const std::string bytes = readTextFile(png);
  ASSERT_GT(bytes.size(), 1000u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  EXPECT_NE(readTextFile(dir / "out" / "results.md").find("![recall and precision"), std::string::npos);
}
