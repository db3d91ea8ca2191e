// --shard K/N parsing, the experiment's split, and the manifest checks merge relies on.
#include <gtest/gtest.h>

#include <set>

#include "dingdent/cluster/shard.h"
#include "dingdent/cluster/shard_manifest.h"
#include "dingdent/common/error.h"
#include "dingdent/experiment/run_shards.h"
#include "test_support.h"

using namespace dingdent;
namespace fs = std::filesystem;

TEST(Shard, ParsesZeroBasedKOfN) {
  const cluster::Shard s = cluster::parseShard("2/4");
  EXPECT_EQ(s.index, 2u);
  EXPECT_EQ(s.count, 4u);
  EXPECT_EQ(s.text(), "2/4");
  EXPECT_TRUE(s.owns(2));
  EXPECT_TRUE(s.owns(6));
  EXPECT_FALSE(s.owns(3));
  EXPECT_EQ(cluster::parseShard("0/1").count, 1u);
}

TEST(Shard, RejectsKAtOrAboveNAndMalformedText) {
  for (const char* bad : {"4/4", "5/4", "0/0", "-1/4", "1/", "/4", "1", "a/4", "1/4x", " 1/4", "1/1000000"}) {
    try {
      cluster::parseShard(bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), "--shard") << bad;
    }
  }
}

// Plain runs are dealt round-robin; an offset sweep's run goes with its base run.
TEST(ExperimentRunSplit, OffsetRunsGoWithTheirBaseAndEveryRunIsInOneShard) {
  experiment::RunPlan plan;
  for (int i = 0; i < 3; ++i) plan.runs.emplace_back();  // three base runs (scans a, b, c)
  for (int i = 0; i < 3; ++i) {
    experiment::PlannedRun offset;
    offset.base_run = static_cast<std::size_t>(i);
    plan.runs.push_back(offset);
  }
  std::vector<int> shard_of(plan.runs.size(), -1);
  for (std::size_t k = 0; k < 2; ++k) {
    const std::vector<bool> mine = experiment::shardRuns(plan, cluster::Shard{k, 2});
    for (std::size_t i = 0; i < mine.size(); ++i) {
      if (!mine[i]) continue;
      EXPECT_EQ(shard_of[i], -1) << "run " << i << " in two shards";
      shard_of[i] = static_cast<int>(k);
    }
  }
  EXPECT_EQ(shard_of, (std::vector<int>{0, 1, 0, 0, 1, 0}));
}

namespace {
cluster::ShardManifest manifest(const fs::path& dir, std::size_t k, std::size_t n, std::size_t total) {
  cluster::ShardManifest m;
  m.kind = "batch";
  m.source = "in";
  m.fingerprint = "options";
  m.shard = {k, n};
  m.total = total;
  for (std::size_t i = k; i < total; i += n) m.items.push_back({i, "scan" + std::to_string(i), "ok", ""});
  fs::create_directories(dir);
  cluster::writeShardManifest(dir, m);
  return cluster::readShardManifest(dir);
}

std::string problemOf(const std::vector<cluster::ShardManifest>& set) {
  try {
    cluster::mergedItems(cluster::checkShardSet(set));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(ShardManifest, ACompleteSetMergesInTheUnshardedOrder) {
  test::TempDir dir;
  const auto items = cluster::mergedItems(cluster::checkShardSet(
      {manifest(dir / "s2", 2, 3, 7), manifest(dir / "s0", 0, 3, 7), manifest(dir / "s1", 1, 3, 7)}));
  ASSERT_EQ(items.size(), 7u);
  for (std::size_t i = 0; i < items.size(); ++i) EXPECT_EQ(items[i].id, "scan" + std::to_string(i));
}

TEST(ShardManifest, AMissingShardIsNamed) {
  test::TempDir dir;
  const std::string problem = problemOf({manifest(dir / "s0", 0, 3, 7), manifest(dir / "s2", 2, 3, 7)});
  EXPECT_EQ(problem.rfind("shard 1/3: missing", 0), 0u) << problem;
}

TEST(ShardManifest, ARepeatedShardIsNamedWithBothFolders) {
  test::TempDir dir;
  const std::string problem =
      problemOf({manifest(dir / "s0", 0, 2, 4), manifest(dir / "s1", 1, 2, 4), manifest(dir / "again", 1, 2, 4)});
  EXPECT_NE(problem.find((dir / "again").string() + ": shard 1/2 is given twice"), std::string::npos) << problem;
  EXPECT_NE(problem.find((dir / "s1").string()), std::string::npos) << problem;
}

TEST(ShardManifest, AShardOfAnotherRunIsRefused) {
  test::TempDir dir;
  cluster::ShardManifest other = manifest(dir / "s1", 1, 2, 4);
  other.fingerprint = "other options";
  const std::string problem = problemOf({manifest(dir / "s0", 0, 2, 4), other});
  EXPECT_NE(problem.find("is not a shard of the same run"), std::string::npos) << problem;
  EXPECT_NE(problem.find("differs"), std::string::npos) << problem;
  const std::string count = problemOf({manifest(dir / "t0", 0, 2, 4), manifest(dir / "t1", 1, 3, 4)});
  EXPECT_NE(count.find("N: 3 against 2"), std::string::npos) << count;
}

TEST(ShardManifest, AMissingOrMalformedManifestIsAnInputError) {
  test::TempDir dir;
  EXPECT_THROW(cluster::readShardManifest(dir.path()), InputError);
  test::writeTextFile(dir / cluster::kShardManifestName, "{\"kind\": \"batch\"}");
  try {
    cluster::readShardManifest(dir.path());
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), (dir / cluster::kShardManifestName).string());
  }
}
