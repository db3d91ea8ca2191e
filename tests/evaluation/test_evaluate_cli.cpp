#include <gtest/gtest.h>

#include <filesystem>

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
  const auto r = runCommand(bin() + " evaluate --truth " + (dir / "t.json").string() + " --report " + (dir / "r.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* s : {"truths: 2", "detections: 2", "true positives: 1", "recall: 0.500", "precision: 0.500",
                        "F1: 0.500", "type accuracy: 1.000", "mean localization error: 5.000 mm"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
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
