// The experiment file's model, its expansion into runs and the chain variants.
#include <gtest/gtest.h>

#include <string>

#include "dingdent/common/error.h"
#include "dingdent/experiment/chain_variant.h"
#include "dingdent/experiment/experiment_spec.h"
#include "dingdent/experiment/run_plan.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace dingdent::experiment;
using dingdent::test::TempDir;
using dingdent::test::writeTextFile;

namespace {
void makeScans(const fs::path& dir, std::initializer_list<const char*> names) {
  fs::create_directories(dir);
  for (const char* n : names) {
    writeTextFile(dir / (std::string(n) + ".truth.json"), R"({"deformations": []})");
    writeTextFile(dir / (std::string(n) + ".ply"), "ply\n");
  }
}
}  // namespace

TEST(ExperimentSpec, ReadsChainsSetsAndSweeps) {
  TempDir dir;
  const ExperimentSpec spec = parseExperiment(R"(
name: demo
chains:
  - {name: a}
  - name: b
    config: chains/b.yaml
    set: {analysis.octree.metric: sigma}
    replace: {classification.weighted: classification.point_count}
    remove: [classification.bounds]
scan_sets:
  - {name: s, path: scans, x: 2.5}
sweeps:
  - {parameter: analysis.octree.level, range: [3, 5]}
  - grid:
      - {parameter: x.y, values: [1, 2]}
      - {parameter: u.v, values: [a, b, c]}
)", dir / "exp.yaml");
  EXPECT_EQ(spec.name, "demo");
  ASSERT_EQ(spec.chains.size(), 2u);
  EXPECT_TRUE(spec.chains[0].config.empty());
  EXPECT_EQ(spec.chains[1].config, (dir.path() / "chains/b.yaml").lexically_normal());
  ASSERT_EQ(spec.chains[1].set.size(), 1u);
  EXPECT_EQ(spec.chains[1].set[0], "analysis.octree.metric=sigma");
  EXPECT_EQ(spec.chains[1].replace.at(0).second, "classification.point_count");
  ASSERT_EQ(spec.scan_sets.size(), 1u);
  EXPECT_DOUBLE_EQ(*spec.scan_sets[0].x, 2.5);
  ASSERT_EQ(spec.sweeps.size(), 2u);
  EXPECT_EQ(spec.sweeps[0].axes[0].values, (std::vector<std::string>{"3", "4", "5"}));
  EXPECT_EQ(spec.sweeps[1].axes.size(), 2u);
}

TEST(ExperimentSpec, ErrorsNameTheFileLineAndKey) {
  TempDir dir;
  try {
    parseExperiment("chains: [{name: a}]\nscan_sets: [{name: s, path: x}]\nsweeps:\n  - {parameter: a.b, valuez: [1]}\n",
                    dir / "bad.yaml");
    FAIL() << "no error";
  } catch (const dingdent::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.yaml:4:"), std::string::npos) << what;
    EXPECT_NE(what.find("valuez"), std::string::npos) << what;
  }
  EXPECT_THROW(parseExperiment("scan_sets: [{name: s, path: x}]\n", dir / "e.yaml"), dingdent::InputError);
  EXPECT_THROW(parseExperiment("chains: [{name: a}, {name: a}]\nscan_sets: [{name: s, path: x}]\n", dir / "e.yaml"),
               dingdent::InputError);
  EXPECT_THROW(parseExperiment("chains: [{name: a}]\nscan_sets: [{name: s, path: x}]\nsweeps: [{parameter: a.b, range: [5, 1]}]\n",
                               dir / "e.yaml"),
               dingdent::InputError);
  EXPECT_THROW(parseExperiment("chains: [{name: a, set: [nodot]}]\nscan_sets: [{name: s, path: x}]\n", dir / "e.yaml"),
               dingdent::InputError);
}

TEST(RunPlan, ExpandsChainsSetsGridAndGlobs) {
  TempDir dir;
  makeScans(dir / "scans", {"p_1", "p_2", "q_1"});
  const ExperimentSpec spec = parseExperiment(R"(
chains: [{name: a}, {name: b}]
scan_sets:
  - {name: all, path: scans}
  - {name: p, path: "scans/p_*"}
sweeps:
  - grid:
      - {parameter: s.k, values: [1, 2]}
      - {parameter: s.m, values: [x, y, z]}
)", dir / "exp.yaml");
  const RunPlan plan = planExperiment(spec, dir / "out");
  ASSERT_EQ(plan.scans.size(), 2u);
  EXPECT_EQ(plan.scans[0].size(), 3u);
  ASSERT_EQ(plan.scans[1].size(), 2u);
  EXPECT_EQ(plan.scans[1][1].name, "p_2");
  EXPECT_EQ(plan.scans[1][1].scan.filename(), "p_2.ply");
  ASSERT_EQ(plan.points.size(), 6u);  // no base point without offsets
  EXPECT_EQ(plan.points[0].label, "k=1, m=x");
  EXPECT_EQ(plan.points[5].label, "k=2, m=z");
  EXPECT_FALSE(plan.points[0].x.has_value());
  EXPECT_EQ(plan.parameters, (std::vector<std::string>{"s.k", "s.m"}));
  EXPECT_EQ(plan.runs.size(), 2u * 6u * (3u + 2u));
}

TEST(RunPlan, OffsetSweepsAddTheBasePointAndLinkTheirRunsToIt) {
  TempDir dir;
  makeScans(dir / "scans", {"a", "b"});
  const ExperimentSpec spec = parseExperiment(R"(
chains: [{name: c}]
scan_sets: [{name: s, path: scans}]
sweeps:
  - {parameter: analysis.octree.threshold_bin, values: [-50, 0, 50], offset_from: "analysis.octree:threshold.bin",
     clamp: [1, 257], set: [analysis.octree.threshold=bin]}
)", dir / "exp.yaml");
  const RunPlan plan = planExperiment(spec, dir / "out");
  ASSERT_EQ(plan.points.size(), 4u);
  EXPECT_EQ(plan.points[0].label, "base");
  EXPECT_EQ(plan.points[1].label, "threshold_bin=auto-50");
  EXPECT_EQ(plan.points[2].label, "threshold_bin=auto");
  EXPECT_DOUBLE_EQ(*plan.points[3].x, 50.0);
  ASSERT_EQ(plan.runs.size(), 8u);
  for (const PlannedRun& r : plan.runs) {
    if (r.point == 0) {
      EXPECT_FALSE(r.base_run.has_value());
    } else {
      ASSERT_TRUE(r.base_run.has_value());
      EXPECT_EQ(plan.runs[*r.base_run].point, 0u);
      EXPECT_EQ(plan.runs[*r.base_run].scan.name, r.scan.name);
    }
  }
}

TEST(RunPlan, ASetMatchingNothingIsAnError) {
  TempDir dir;
  makeScans(dir / "scans", {"a"});
  const ExperimentSpec spec = parseExperiment("chains: [{name: c}]\nscan_sets: [{name: s, path: \"scans/zz*\"}]\n", dir / "e.yaml");
  EXPECT_THROW(planExperiment(spec, dir / "out"), dingdent::InputError);
}

TEST(ChainVariant, ReplacesRemovesAndDropsWriters) {
  ChainSpec c;
  c.name = "v";
  c.replace = {{"classification.weighted", "classification.point_count"}};
  c.remove = {"classification.bounds"};
  const std::string text = makeChainVariant(R"(
pipeline:
  - type: analysis.octree
    level: 5
  - {type: classification.weighted, tag: cls, noise_band: 2}
  - type: classification.bounds
  - {type: writers.ply, filename: mesh.ply}
)", "base.yaml", c);
  EXPECT_NE(text.find("analysis.octree"), std::string::npos);
  EXPECT_NE(text.find("level: 5"), std::string::npos);
  EXPECT_NE(text.find("classification.point_count"), std::string::npos);
  EXPECT_NE(text.find("tag: cls"), std::string::npos);
  EXPECT_EQ(text.find("noise_band"), std::string::npos) << text;
  EXPECT_EQ(text.find("classification.weighted"), std::string::npos);
  EXPECT_EQ(text.find("classification.bounds"), std::string::npos);
  EXPECT_EQ(text.find("writers.ply"), std::string::npos);
  c.keep_writers = true;
  EXPECT_NE(makeChainVariant("- {type: classification.weighted}\n- {type: classification.bounds}\n- {type: writers.ply}\n", "b", c)
                .find("writers.ply"),
            std::string::npos);
  c.remove = {"no.such"};
  EXPECT_THROW(makeChainVariant("- {type: classification.weighted}\n", "b", c), dingdent::InputError);
}
