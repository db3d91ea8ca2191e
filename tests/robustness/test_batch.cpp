// dingdent batch: every scan of a folder in its own process, a failing scan recorded while
// the others complete, summary.csv, resumable, and the same report whatever --jobs.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <fstream>

#include "../cli/cli_fixture.h"

using namespace dingdent::test;
namespace fs = std::filesystem;

namespace {

// Timings differ between runs: every "ms" (or "*_ms") field is dropped before comparing.
void dropTimings(nlohmann::json& j) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end();) {
      const std::string& key = it.key();
      if (key == "ms" || (key.size() > 3 && key.compare(key.size() - 3, 3, "_ms") == 0)) it = j.erase(it);
      else {
        dropTimings(*it);
        ++it;
      }
    }
  } else if (j.is_array()) {
    for (auto& e : j) dropTimings(e);
  }
}

nlohmann::json reportWithoutTimings(const fs::path& p) {
  std::ifstream in(p);
  auto j = nlohmann::json::parse(in);
  dropTimings(j);
  return j;
}

std::vector<std::vector<std::string>> readCsv(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::string field;
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quoted) {
        if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') field += '"', ++i;
        else if (c == '"') quoted = false;
        else field += c;
      } else if (c == '"') quoted = true;
      else if (c == ',') row.push_back(field), field.clear();
      else field += c;
    }
    row.push_back(field);
    rows.push_back(row);
  }
  return rows;
}

class Batch : public ::testing::Test {
protected:
  void SetUp() override {
    fs::create_directory(dir / "scans");
    writeTextFile(dir / "scans" / "a_plane.xyz", planeXyz(false));
    writeTextFile(dir / "scans" / "b_outliers.xyz", planeXyz(true, 1.0f, 4));
    writeTextFile(dir / "scans" / "c_broken.ply", "ply\nformat ascii 1.0\nelement vertex 1000\nproperty float x\n"
                                                 "property float y\nproperty float z\nend_header\n0 0 0\n");
    writeTextFile(dir / "scans" / "notes.md", "not a scan\n");
    fs::create_directory(dir / "scans" / "sub.ply");  // a folder, not a scan
  }
  CommandResult batch(const std::string& out, const std::string& args = "") {
    return runDingdent("batch " + quote(dir / "scans") + " --output " + quote(dir / out) + " " + args);
  }
  TempDir dir;
};

}  // namespace

TEST_F(Batch, RunsEveryScanRecordsTheFailureAndWritesTheSummary) {
  const auto r = batch("out", "--jobs 2");
  EXPECT_EQ(r.signal, 0) << r.err;
  EXPECT_EQ(r.exit_code, 1) << "one scan failed\n" << r.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "a_plane" / "report.json"));
  EXPECT_TRUE(fs::exists(dir / "out" / "b_outliers" / "report.json"));
  EXPECT_FALSE(fs::exists(dir / "out" / "c_broken")) << "a failed scan leaves no folder";
  EXPECT_TRUE(fs::exists(dir / "out" / "c_broken.log"));
  const auto rows = readCsv(dir / "out" / "summary.csv");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"scan", "status", "deformations", "seconds", "error"}));
  EXPECT_EQ(rows[1][0], "a_plane.xyz");
  EXPECT_EQ(rows[1][1], "ok");
  EXPECT_EQ(rows[1][2], "0") << "a flat plane has no deformation";
  EXPECT_EQ(rows[2][0], "b_outliers.xyz");
  EXPECT_EQ(rows[2][1], "ok");
  EXPECT_EQ(rows[3][0], "c_broken.ply");
  EXPECT_EQ(rows[3][1], "failed");
  EXPECT_EQ(rows[3][2], "");
  EXPECT_NE(rows[3][4].find("c_broken.ply"), std::string::npos) << "the scan's own one-line error: " << rows[3][4];
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_GE(std::stod(rows[i][3]), 0.0);
}

TEST_F(Batch, AllGoodIsExitZero) {
  fs::remove(dir / "scans" / "c_broken.ply");
  const auto r = batch("out", "--jobs 1 --min-size 4 --max-size 30");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("2 scans: 2 ok, 0 skipped, 0 failed"), std::string::npos) << r.out;
  std::ifstream in(dir / "out" / "a_plane" / "report.json");
  const auto report = nlohmann::json::parse(in);
  EXPECT_EQ(report["operator"]["min_size_mm"], 4.0) << "the options reach every scan";
  EXPECT_EQ(report["operator"]["max_size_mm"], 30.0);
}

TEST_F(Batch, ResumesBySkippingScansWithAReport) {
  ASSERT_EQ(batch("out").exit_code, 1);
  const auto first = fs::last_write_time(dir / "out" / "a_plane" / "report.json");
  fs::remove_all(dir / "out" / "b_outliers");
  const auto r = batch("out");
  EXPECT_EQ(r.exit_code, 1) << "the broken scan is tried again and fails again";
  EXPECT_EQ(fs::last_write_time(dir / "out" / "a_plane" / "report.json"), first) << "not run again";
  const auto rows = readCsv(dir / "out" / "summary.csv");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[1][1], "skipped");
  EXPECT_EQ(rows[1][2], "0") << "a skipped scan's count comes from its report";
  EXPECT_EQ(rows[2][1], "ok");
  EXPECT_EQ(rows[3][1], "failed");
}

TEST_F(Batch, TheSameScanGivesTheSameReportWhateverTheJobCount) {
  fs::remove(dir / "scans" / "c_broken.ply");
  ASSERT_EQ(batch("one", "--jobs 1").exit_code, 0);
  ASSERT_EQ(batch("two", "--jobs 2").exit_code, 0);
  for (const std::string scan : {"a_plane", "b_outliers"}) {
    const auto a = reportWithoutTimings(dir / "one" / scan / "report.json");
    const auto b = reportWithoutTimings(dir / "two" / scan / "report.json");
    EXPECT_EQ(a, b) << scan << ":\n" << a.dump(1) << "\n" << b.dump(1);
    EXPECT_FALSE(a["stages"].empty());
  }
}

TEST_F(Batch, BadArgumentsAreExitTwoBeforeAnyScanRuns) {
  for (const std::string args : {"--jobs 0", "--min-size 50 --max-size 5", "--config nowhere.yaml",
                                 "--set filters.voxel_grid.nope=1", "--viewpoint 1,2", "--max-memory lots"}) {
    const auto r = batch("out", args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("dingdent: error: ", 0), 0u) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out" / "summary.csv")) << args;
  }
  const auto r = runDingdent("batch " + quote(dir / "scans" / "a_plane.xyz") + " --output " + quote(dir / "out"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("a_plane.xyz: is not a folder"), std::string::npos) << r.err;
}
