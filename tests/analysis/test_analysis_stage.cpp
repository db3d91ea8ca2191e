// The analysis.octree stage adapter: built from the registry with checked parameters, run on a
// context holding a mesh.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "dingdent/analysis/octree_analysis.h"
#include "dingdent/common/error.h"
#include "dingdent/pipeline/chain.h"
#include "dingdent/pipeline/run_context.h"
#include "dingdent/pipeline/stage_registry.h"
#include "stage_runner.h"
#include "synthetic_panels.h"

namespace dingdent {
namespace {
using pipeline::RunContext;

// analysis.octree with its defaults and the given parameters.
void runStage(RunContext& context, const std::map<std::string, std::string>& set = {}) {
  test::runStage("analysis.octree", context, set);
}

RunContext panelContext() {
  test::PanelSpec spec;
  spec.size_x = 200;
  spec.size_y = 150;
  spec.noise = 0.01f;
  spec.bumps = {{60, 70, 30, -1.0f}};
  RunContext context;
  context.data.mesh = std::make_shared<geometry::TriangleMesh>(test::makePanel(spec));
  context.min_size_mm = 15;
  context.max_size_mm = 40;
  return context;
}

TEST(AnalysisStage, PutsTheResultIntoTheContextAndTheReport) {
  RunContext context = panelContext();
  runStage(context);
  ASSERT_TRUE(context.data.analysis);
  EXPECT_TRUE(pipeline::contains(context.data.available(), pipeline::bits(pipeline::DataKind::Analysis)));
  const auto& r = *context.data.analysis;
  EXPECT_TRUE(r.level_derived);
  EXPECT_EQ(r.triangle_s.size(), context.data.mesh->triangleCount());
  const nlohmann::json& rep = context.stageReport();
  EXPECT_EQ(rep.at("level").get<int>(), r.analysis_level);
  EXPECT_DOUBLE_EQ(rep.at("cell_size_mm").get<double>(), r.cellSize(r.analysis_level));
  EXPECT_EQ(rep.at("variant"), "triangle_area");
  EXPECT_EQ(rep.at("metric"), "s");
  EXPECT_EQ(rep.at("threshold").at("mode"), "auto");
  EXPECT_EQ(rep.at("threshold").at("method"), analysis::kDefaultAutoMethod);
  EXPECT_EQ(rep.at("threshold").at("bin").get<int>(), r.threshold.bin);
  const auto& counts = rep.at("histogram").at("counts");
  ASSERT_EQ(counts.size(), 256u);
  std::uint64_t total = 0;
  for (const auto& c : counts) total += c.get<std::uint64_t>();
  EXPECT_EQ(total, rep.at("nodes").get<std::uint64_t>());
  EXPECT_EQ(rep.at("feature_nodes").get<std::size_t>(), r.feature_nodes.size());
  EXPECT_GT(r.feature_nodes.size(), 0u);
}

TEST(AnalysisStage, ExplicitLevelVariantAndThreshold) {
  RunContext context = panelContext();
  runStage(context, {{"level", "4"}, {"variant", "point_uniform"}, {"metric", "sigma"}, {"threshold", "bin"},
                     {"threshold_bin", "200"}});
  const auto& r = *context.data.analysis;
  EXPECT_EQ(r.analysis_level, 4);
  EXPECT_FALSE(r.level_derived);
  EXPECT_EQ(r.variant, analysis::Variant::PointUniform);
  EXPECT_EQ(r.metric, analysis::Metric::Sigma);
  EXPECT_EQ(r.threshold.bin, 200);
  EXPECT_EQ(context.stageReport().at("threshold").at("mode"), "bin");
}

TEST(AnalysisStage, NoMeshIsAnInputError) {
  RunContext context;
  EXPECT_THROW(runStage(context), InputError);
}

}  // namespace
}  // namespace dingdent
