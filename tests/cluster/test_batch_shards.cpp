// `dingdent batch --shard K/N` + `dingdent merge`: the merged summary.csv lists every scan in
// the unsharded order with the unsharded row (only the seconds differ between any two runs).
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "../cli/cli_fixture.h"

using namespace dingdent::test;
namespace fs = std::filesystem;

namespace {
// summary.csv's lines with the seconds column (the 4th) blanked.
std::vector<std::string> rowsWithoutSeconds(const fs::path& summary) {
  std::vector<std::string> out;
  std::istringstream in(readTextFile(summary));
  std::string line;
  while (std::getline(in, line)) {
    std::size_t comma = 0;
    for (int k = 0; k < 3 && comma != std::string::npos; ++k) comma = line.find(',', comma + (k ? 1 : 0));
    const std::size_t end = comma == std::string::npos ? comma : line.find(',', comma + 1);
    if (end != std::string::npos) line.erase(comma + 1, end - comma - 1);
    out.push_back(line);
  }
  return out;
}
}  // namespace

TEST(BatchShards, MergedSummaryIsTheUnshardedOneAndAMissingShardIsExitTwo) {
  if (!fs::exists(dingdentBinary())) GTEST_SKIP() << "skipped: the dingdent binary is not built";
  TempDir dir;
  fs::create_directory(dir / "scans");
  writeTextFile(dir / "scans" / "a_plane.xyz", planeXyz(false));
  writeTextFile(dir / "scans" / "b_outliers.xyz", planeXyz(true, 1.0f, 4));
  writeTextFile(dir / "scans" / "c_broken.ply", "ply\nformat ascii 1.0\nelement vertex 9\nend_header\n");
  const std::string scans = quote(dir / "scans");
  const auto full = runDingdent("-q batch " + scans + " --output " + quote(dir / "full"));
  ASSERT_EQ(full.exit_code, 1) << full.err;
  for (const char* k : {"0", "1"}) {
    const auto r = runDingdent("-q batch " + scans + " --shard " + k + "/2 --output " + quote(dir / (std::string("s") + k)));
    ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  }
  EXPECT_TRUE(fs::exists(dir / "s0" / "a_plane" / "report.json")) << "scan 0 goes to shard 0";
  EXPECT_TRUE(fs::exists(dir / "s1" / "b_outliers" / "report.json")) << "scan 1 goes to shard 1";
  EXPECT_TRUE(fs::exists(dir / "s0" / "c_broken.log")) << "scan 2 goes to shard 0";

  const auto merged = runDingdent("-q merge " + quote(dir / "s1") + " " + quote(dir / "s0") + " --output " + quote(dir / "merged"));
  EXPECT_EQ(merged.exit_code, 1) << "c_broken failed\n" << merged.err << merged.out;
  const auto expected = rowsWithoutSeconds(dir / "full" / "summary.csv");
  ASSERT_EQ(expected.size(), 4u);
  EXPECT_EQ(rowsWithoutSeconds(dir / "merged" / "summary.csv"), expected);
  EXPECT_TRUE(fs::exists(dir / "merged" / "a_plane" / "report.json"));
  EXPECT_TRUE(fs::exists(dir / "merged" / "b_outliers" / "report.json"));
  EXPECT_TRUE(fs::exists(dir / "merged" / "c_broken.log"));

  const auto missing = runDingdent("merge " + quote(dir / "s1") + " --output " + quote(dir / "m2"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.err.rfind("dingdent: error: shard 0/2: missing", 0), 0u) << missing.err;
  const auto over = runDingdent("batch " + scans + " --shard 2/2 --output " + quote(dir / "s2"));
  EXPECT_EQ(over.exit_code, 2);
  EXPECT_EQ(over.err.rfind("dingdent: error: --shard: K in '2/2' must be below N", 0), 0u) << over.err;
  EXPECT_FALSE(fs::exists(dir / "s2")) << "refused before anything was written";
}
