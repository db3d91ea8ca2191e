// `dingdent experiment --shard K/N` + `dingdent merge` against one unsharded run of the same
// small experiment (two committed scans and a broken one, a two-value sweep: 6 runs, 2 of
// them failing): the tables must be the same bytes, but for the CSVs' `seconds` (the stage
// times each execution measures, different between any two runs, sharded or not).
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "../experiment/tiny_experiment.h"
#include "test_support.h"

namespace fs = std::filesystem;
using dingdent::test::readTextFile;
using dingdent::test::runCommand;
using dingdent::test::TempDir;
using dingdent::test::writeTextFile;

namespace {
std::string bin() { return "env -u DISPLAY " + dingdent::test::dingdentBinary().string() + " -q "; }

// A CSV's text with the column named `column` emptied on every line (no quoted commas before it).
std::string withoutColumn(const std::string& csv, const std::string& column) {
  std::istringstream in(csv);
  std::string line, out;
  int index = -1;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::size_t start = 0;
    for (std::size_t comma; (comma = line.find(',', start)) != std::string::npos; start = comma + 1)
      fields.push_back(line.substr(start, comma - start));
    fields.push_back(line.substr(start));
    if (index < 0)
      for (std::size_t i = 0; i < fields.size(); ++i)
        if (fields[i] == column) index = static_cast<int>(i);
    if (index < 0 || fields.size() <= static_cast<std::size_t>(index)) return "no column " + column + ": " + line;
    if (!out.empty()) fields[index].clear();  // not the header
    for (std::size_t i = 0; i < fields.size(); ++i) out += (i ? "," : "") + fields[i];
    out += "\n";
  }
  return out;
}

int lineCount(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

class ExperimentShards : public ::testing::Test {
protected:
  void SetUp() override {
    if (!fs::exists(dingdent::test::dingdentBinary())) GTEST_SKIP() << "skipped: the dingdent binary is not built";
    dingdent::test::makeTinyExperiment(dir.path(), true);
  }
  dingdent::test::CommandResult shard(const std::string& k_of_n, const std::string& out) {
    return runCommand(bin() + "experiment " + (dir / "exp.yaml").string() + " --shard " + k_of_n + " --output " + (dir / out).string());
  }
  dingdent::test::CommandResult merge(const std::string& folders, const std::string& out) {
    return runCommand(bin() + "merge " + folders + " --output " + (dir / out).string());
  }
  std::string folder(const std::string& name) { return (dir / name).string() + " "; }
  TempDir dir;
};
}  // namespace

TEST_F(ExperimentShards, ShardedAndMergedTablesAreTheUnshardedBytes) {
  const auto full = runCommand(bin() + "experiment " + (dir / "exp.yaml").string() + " --jobs 2 --output " + (dir / "full").string());
  ASSERT_EQ(full.exit_code, 1) << "the broken scan's two runs fail\n" << full.err << full.out;
  for (const char* k : {"0", "1", "2"}) {
    const auto r = shard(std::string(k) + "/3", std::string("s") + k);
    ASSERT_EQ(r.exit_code, 0) << "a shard that ran all its runs exits 0, failures or not\n" << r.err << r.out;
    EXPECT_NE(r.out.find("shard " + std::string(k) + "/3: 2 of 6 runs"), std::string::npos) << r.out;
    EXPECT_TRUE(fs::exists(dir / (std::string("s") + k) / "shard.json"));
    EXPECT_FALSE(fs::exists(dir / (std::string("s") + k) / "results.csv")) << "a shard makes no tables";
  }
  const auto merged = merge(folder("s2") + folder("s0") + folder("s1"), "merged");
  ASSERT_EQ(merged.exit_code, 1) << "the merge reports the failed runs\n" << merged.err << merged.out;
  const std::string md = readTextFile(dir / "full" / "results.md");
  ASSERT_NE(md.find("| default | small | cell_fraction=0.8 |"), std::string::npos) << md;
  EXPECT_EQ(readTextFile(dir / "merged" / "results.md"), md);
  for (const char* table : {"results.csv", "results_scans.csv"}) {
    const std::string expected = withoutColumn(readTextFile(dir / "full" / table), "seconds");
    ASSERT_NE(expected.find("cell_fraction=0.8"), std::string::npos) << table << "\n" << expected;
    EXPECT_EQ(withoutColumn(readTextFile(dir / "merged" / table), "seconds"), expected) << table;
  }
  EXPECT_NE(readTextFile(dir / "merged" / "results_scans.csv").find("dingdent run exited 2"), std::string::npos);

  // The merged folder is an unsharded run's: a plain rerun there resumes the 4 finished runs,
  // and over those same runs the unsharded command writes the merge's CSVs exactly, seconds
  // included (the 2 failing runs fail again with the same error).
  const std::string merged_csv = readTextFile(dir / "merged" / "results.csv");
  const std::string merged_scans = readTextFile(dir / "merged" / "results_scans.csv");
  const auto rerun = runCommand(bin() + "experiment " + (dir / "exp.yaml").string() + " --output " + (dir / "merged").string());
  EXPECT_NE(rerun.out.find("6 runs: 2 run now, 4 resumed, 2 failed"), std::string::npos) << rerun.out << rerun.err;
  EXPECT_EQ(readTextFile(dir / "merged" / "results.csv"), merged_csv);
  EXPECT_EQ(readTextFile(dir / "merged" / "results_scans.csv"), merged_scans);
}

TEST_F(ExperimentShards, AMissingOrRepeatedShardOrKAtNIsExitTwoNamingIt) {
  const auto bad = shard("3/3", "s3");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err.rfind("dingdent: error: --shard: K in '3/3' must be below N", 0), 0u) << bad.err;
  EXPECT_EQ(lineCount(bad.err), 1) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "s3" / "runs")) << "nothing ran";

  ASSERT_EQ(shard("0/2", "s0").exit_code, 0);
  ASSERT_EQ(shard("1/2", "s1").exit_code, 0);
  fs::copy(dir / "s1", dir / "again", fs::copy_options::recursive);

  const auto missing = merge(folder("s0"), "m1");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.err.rfind("dingdent: error: shard 1/2: missing (given: " + (dir / "s0").string() + " (0/2))", 0), 0u)
      << missing.err;
  EXPECT_EQ(lineCount(missing.err), 1) << missing.err;
  EXPECT_FALSE(fs::exists(dir / "m1" / "results.csv"));

  const auto twice = merge(folder("s0") + folder("s1") + folder("again"), "m2");
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_NE(twice.err.find((dir / "again").string() + ": shard 1/2 is given twice (also " + (dir / "s1").string() + ")"),
            std::string::npos)
      << twice.err;

  const auto unfinished = merge(folder("s0") + folder("scans"), "m3");  // no shard.json there
  EXPECT_EQ(unfinished.exit_code, 2);
  EXPECT_NE(unfinished.err.find("shard.json: missing"), std::string::npos) << unfinished.err;

  // The experiment file changed after the shards ran: merging would mix two experiments.
  writeTextFile(dir / "exp.yaml", readTextFile(dir / "exp.yaml") + "notes: changed\n");
  const auto changed = merge(folder("s0") + folder("s1"), "m4");
  EXPECT_EQ(changed.exit_code, 2);
  EXPECT_NE(changed.err.find("has changed since the shards ran"), std::string::npos) << changed.err;
}
