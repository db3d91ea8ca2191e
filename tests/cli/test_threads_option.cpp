// The global --threads option: it reaches the parallel loops, and the results do not depend on it.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_fixture.h"

using namespace dingdent::test;
namespace fs = std::filesystem;

namespace {
// report.json without its timings ("ms"), which are the only fields a thread count may change.
nlohmann::json withoutTimings(nlohmann::json v) {
  if (v.is_object()) {
    v.erase("ms");
    for (auto& [key, value] : v.items()) value = withoutTimings(value);
  } else if (v.is_array()) {
    for (auto& value : v) value = withoutTimings(value);
  }
  return v;
}
}  // namespace

TEST(ThreadsOption, OneAndTwoThreadsWriteTheSameReportAndMesh) {
  TempDir dir;
  const auto scans = dir / "scans";
  auto r = runDingdent("-q synth " + quote(sourceDir() / "scans" / "sweep.yaml") + " --output " + quote(scans) +
                       " --only sweep_dent25_n0p1_sp0p8");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  fs::path scan;
  for (const auto& e : fs::directory_iterator(scans))
    if (e.path().extension() == ".ply") scan = e.path();
  ASSERT_FALSE(scan.empty()) << "synth wrote no .ply into " << scans;
  std::string report[2], mesh[2];
  for (int threads : {1, 2}) {
    const fs::path out = dir / ("t" + std::to_string(threads));
    r = runDingdent("-v --threads " + std::to_string(threads) + " run " + quote(scan) + " --output " + quote(out));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("parallel loops on " + std::to_string(threads) + " threads"), std::string::npos) << r.err;
    report[threads - 1] = readTextFile(out / "report.json");
    mesh[threads - 1] = readTextFile(out / "mesh.ply");
  }
  const auto one = withoutTimings(nlohmann::json::parse(report[0]));
  const auto two = withoutTimings(nlohmann::json::parse(report[1]));
  ASSERT_FALSE(one["deformations"].empty()) << "the scan's dent is found, so there is something to compare";
  EXPECT_EQ(one, two);
  EXPECT_TRUE(mesh[0] == mesh[1]) << "mesh.ply differs between --threads 1 and 2";
}

TEST(ThreadsOption, AfterTheSubcommandToo) {
  const auto r = runDingdent("stages -v --threads 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("parallel loops on 3 threads"), std::string::npos) << r.err;
}

TEST(ThreadsOption, ZeroIsRefusedWithOneLine) {
  const auto r = runDingdent("--threads 0 stages");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("dingdent: error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--threads"), std::string::npos) << r.err;
}
