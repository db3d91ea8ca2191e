#include <gtest/gtest.h>

#include "dingdent/pipeline/chain.h"
#include "dingdent/pipeline/scan_run.h"
#include "dingdent/pipeline/stage_registry.h"
#include "test_support.h"

using namespace dingdent::pipeline;

TEST(StageRegistry, EveryBuiltinStageIsWellFormed) {
  const auto& registry = StageRegistry::builtin();
  for (const char* type : {"filters.crop_box", "filters.passthrough", "filters.statistical_outlier", "filters.radius_outlier",
                           "filters.voxel_grid", "filters.mls", "filters.normals", "writers.ply", "writers.pcd"})
    EXPECT_NE(registry.find(type), nullptr) << type;
  for (const auto& [type, info] : registry.all()) {
    EXPECT_EQ(type.find('.') != std::string::npos, true) << type << " is named family.name";
    EXPECT_FALSE(info.summary.empty()) << type;
    EXPECT_TRUE(info.create) << type;
    for (const auto& p : info.params) {
      EXPECT_FALSE(p.help.empty()) << type << "." << p.name;
      // The declared default must pass the stage's own checks.
      if (!std::holds_alternative<std::monostate>(p.default_value)) {
        EXPECT_NO_THROW(convertParam(p, formatParamValue(p.default_value), type)) << type << "." << p.name;
      }
    }
  }
}

TEST(StageRegistry, DocsStagesMdIsUpToDate) {
  const std::string committed = dingdent::test::readTextFile(dingdent::test::sourceDir() / "docs" / "stages.md");
  EXPECT_EQ(committed, stageReferenceMarkdown(StageRegistry::builtin()))
      << "docs/stages.md is stale: run `build/bin/dingdent stages --markdown > docs/stages.md`";
}

TEST(StageRegistry, BuiltinDefaultAndShippedChainsAreValid) {
  EXPECT_NO_THROW(loadChainText(defaultChainYaml(), "<default>"));
  const auto dir = dingdent::test::sourceDir() / "config";
  ASSERT_TRUE(std::filesystem::is_directory(dir)) << dir << " is not a folder: no shipped chain to check";
  std::size_t chains = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".yaml") {
      EXPECT_NO_THROW(loadChainFile(entry.path().string())) << entry.path();
      ++chains;
    }
  // default.yaml and filters_only.yaml today: checking none would pass having checked nothing.
  EXPECT_GE(chains, 2u) << "only " << chains << " chain(s) (*.yaml) found in " << dir;
}

TEST(StageRegistry, DefaultChainIsConfigDefaultYaml) {
  EXPECT_EQ(defaultChainYaml(), dingdent::test::readTextFile(dingdent::test::sourceDir() / "config" / "default.yaml"));
}
