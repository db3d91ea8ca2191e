#include <gtest/gtest.h>

#include "dingdent/common/error.h"
#include "dingdent/pipeline/chain.h"
#include "dingdent/pipeline/chain_runner.h"
#include "fake_stages.h"

using namespace dingdent;
using namespace dingdent::pipeline;

namespace {
RunContext contextWithPoints(std::size_t n) {
  RunContext c;
  c.input_path = "scan.xyz";
  c.data.cloud = std::make_shared<Cloud>();
  c.data.cloud->resize(n);
  return c;
}
}  // namespace

TEST(ChainRunner, RunsInOrderAndRecordsEachStage) {
  const auto registry = test::fakeRegistry();
  const Chain chain = loadChainText(
      "- type: filters.fake\n  drop: 10\n- type: filters.fake_normals\n  drop: 5\n- type: surface.fake_mesher\n",
      "c.yaml", registry);
  RunContext context = contextWithPoints(100);
  test::fakeRunLog().clear();
  const auto records = runChain(chain, context, false);
  EXPECT_EQ(test::fakeRunLog(), (std::vector<std::string>{"filters.fake:100", "filters.fake_normals:90", "surface.fake_mesher:85"}));
  ASSERT_EQ(records.size(), 3u);
  EXPECT_EQ(records[0].in, "100 points");
  EXPECT_EQ(records[0].out, "90 points");
  EXPECT_EQ(records[1].out, "85 points with normals");
  EXPECT_EQ(records[2].extra["ran"], "surface.fake_mesher");
  EXPECT_TRUE(context.data.mesh);
}

TEST(ChainRunner, TaggedInputsTakeTheDataAsItWasAfterThatStage) {
  const auto registry = test::fakeRegistry();
  const Chain chain = loadChainText(
      "- type: filters.fake\n  tag: raw\n  drop: 1\n- type: filters.fake\n  drop: 50\n- type: filters.fake\n  inputs: raw\n",
      "c.yaml", registry);
  RunContext context = contextWithPoints(100);
  test::fakeRunLog().clear();
  runChain(chain, context, false);
  EXPECT_EQ(test::fakeRunLog().back(), "filters.fake:99");
}

TEST(ChainRunner, MeshInputSkipsSurfaceBuildingStages) {
  const auto registry = test::fakeRegistry();
  const Chain chain = loadChainText("- type: filters.fake_normals\n- type: surface.fake_mesher\n- type: analysis.fake\n",
                                    "c.yaml", registry);
  RunContext context = contextWithPoints(10);
  context.data.mesh = std::make_shared<geometry::TriangleMesh>();
  test::fakeRunLog().clear();
  const auto records = runChain(chain, context, true);
  EXPECT_EQ(test::fakeRunLog(), (std::vector<std::string>{"analysis.fake:10"}));
  EXPECT_TRUE(records[0].skipped);
  EXPECT_TRUE(records[1].skipped);
  EXPECT_FALSE(records[2].skipped);
}

TEST(ChainRunner, StageErrorsNameTheStage) {
  StageRegistry registry;
  StageInfo info;
  info.type = "filters.broken";
  info.needs = bits(DataKind::Points);
  info.create = [](const Parameters&) -> std::unique_ptr<Stage> {
    struct Broken : Stage {
      void run(RunContext&) override { throw InputError("", "no points left"); }
    };
    return std::make_unique<Broken>();
  };
  registry.add(info);
  const Chain chain = loadChainText("- type: filters.broken\n", "c.yaml", registry);
  RunContext context = contextWithPoints(3);
  try {
    runChain(chain, context, false);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "scan.xyz: stage filters.broken: no points left");
  }
}
