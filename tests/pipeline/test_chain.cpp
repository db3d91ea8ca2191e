#include <gtest/gtest.h>

#include "dingdent/common/error.h"
#include "dingdent/pipeline/chain.h"
#include "fake_stages.h"
#include "test_support.h"

using namespace dingdent;
using namespace dingdent::pipeline;

namespace {
const StageRegistry& reg() {
  static const StageRegistry r = test::fakeRegistry();
  return r;
}
Chain load(const std::string& text) { return loadChainText(text, "chain.yaml", reg()); }

// The message of the InputError the loader throws for `text`.
std::string errorOf(const std::string& text) {
  try {
    load(text);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return "";
}
}  // namespace

TEST(ChainLoading, ReadsStagesTagsAndParameters) {
  const Chain chain = load(
      "name: demo\n"
      "pipeline:\n"
      "  - type: filters.fake\n"
      "    drop: 3\n"
      "    mode: b\n"
      "    list: [1, 2.5]\n"
      "  - type: filters.fake_normals\n"
      "    tag: normals\n"
      "    radius: auto\n"
      "    point: [1, 2, 3]\n");
  ASSERT_EQ(chain.stages.size(), 2u);
  EXPECT_EQ(chain.name, "demo");
  EXPECT_EQ(chain.stages[0].params.getInt("drop"), 3);
  EXPECT_EQ(chain.stages[0].params.getString("mode"), "b");
  EXPECT_EQ(chain.stages[0].params.getDoubleList("list"), (std::vector<double>{1.0, 2.5}));
  EXPECT_TRUE(chain.stages[0].params.isAuto("radius")) << "defaults are filled in";
  EXPECT_FALSE(chain.stages[0].params.getBool("flag"));
  EXPECT_EQ(chain.stages[1].name(), "normals");
  EXPECT_EQ(chain.stages[1].params.getVector3("point"), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(chain.stages[1].mark.line, 7);
}

TEST(ChainLoading, AcceptsAPlainListAtTheTop) {
  EXPECT_EQ(load("- type: filters.fake\n- type: filters.fake\n").stages.size(), 2u);
}

TEST(ChainLoading, UnknownStageNamesFileLineColumnAndValidTypes) {
  const std::string e = errorOf("pipeline:\n  - type: filters.fake\n  - type: filters.voxelgrid\n");
  EXPECT_NE(e.find("chain.yaml:3:11"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown stage type 'filters.voxelgrid'"), std::string::npos) << e;
  EXPECT_NE(e.find("filters.fake_normals"), std::string::npos) << "lists valid types: " << e;
}

TEST(ChainLoading, UnknownParameterListsValidOnes) {
  const std::string e = errorOf("- type: filters.fake\n  dorp: 3\n");
  EXPECT_NE(e.find("chain.yaml:2:3"), std::string::npos) << e;
  EXPECT_NE(e.find("no parameter 'dorp'"), std::string::npos) << e;
  EXPECT_NE(e.find("drop"), std::string::npos) << e;
}

TEST(ChainLoading, WrongTypesAndRangesAreErrors) {
  EXPECT_NE(errorOf("- type: filters.fake\n  drop: many\n").find("'drop' must be a finite number"), std::string::npos);
  EXPECT_NE(errorOf("- type: filters.fake\n  drop: 2.5\n").find("whole number"), std::string::npos);
  EXPECT_NE(errorOf("- type: filters.fake\n  drop: 5000\n").find("out of range"), std::string::npos);
  EXPECT_NE(errorOf("- type: filters.fake\n  mode: c\n").find("not one of: a, b"), std::string::npos);
  EXPECT_NE(errorOf("- type: filters.fake\n  flag: maybe\n").find("true or false"), std::string::npos);
  EXPECT_NE(errorOf("- type: filters.fake\n  point: [1, 2]\n").find("three numbers"), std::string::npos);
  EXPECT_NE(errorOf("- type: filters.fake\n  list: [1, 20]\n").find("out of range"), std::string::npos);
  EXPECT_NE(errorOf("- type: filters.fake\n  drop: auto\n").find("cannot be auto"), std::string::npos);
  EXPECT_NE(errorOf("- type: filters.fake\n  radius: .nan\n").find("finite"), std::string::npos);
}

TEST(ChainLoading, StructuralErrors) {
  EXPECT_NE(errorOf("pipeline: []\n").find("no stages"), std::string::npos);
  EXPECT_NE(errorOf("- drop: 3\n").find("no 'type'"), std::string::npos);
  EXPECT_NE(errorOf("- filters.fake\n").find("mapping"), std::string::npos);
  EXPECT_NE(errorOf("stages:\n  - type: filters.fake\n").find("unknown key 'stages'"), std::string::npos);
  EXPECT_NE(errorOf("- type: filters.fake\n  drop: 1\n  drop: 2\n").find("given twice"), std::string::npos);
}

TEST(ChainLoading, YamlSyntaxErrorNamesThePosition) {
  const std::string e = errorOf("pipeline:\n  - type: filters.fake\n    drop: [1, 2\n");
  EXPECT_NE(e.find("chain.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
}

TEST(ChainLoading, NeedsMustBeProducedEarlier) {
  // A mesher needs normals; nothing produces them before it.
  const std::string e = errorOf("- type: filters.fake\n- type: surface.fake_mesher\n");
  EXPECT_NE(e.find("chain.yaml:2:3"), std::string::npos) << e;
  EXPECT_NE(e.find("needs normals"), std::string::npos) << e;
  EXPECT_NO_THROW(load("- type: filters.fake_normals\n- type: surface.fake_mesher\n- type: analysis.fake\n"));
}

TEST(ChainLoading, AMeshOnlyChainIsAcceptedAndCheckedAgainstTheInput) {
  const Chain chain = load("- type: analysis.fake\n");
  EXPECT_THROW(validateChain(chain, bits(DataKind::Points)), InputError);
  EXPECT_NO_THROW(validateChain(chain, DataKind::Points | DataKind::Mesh));
}

TEST(ChainLoading, InputsMustNameEarlierTags) {
  EXPECT_NE(errorOf("- type: filters.fake\n  inputs: later\n- type: filters.fake\n  tag: later\n").find("not the tag of an earlier"),
            std::string::npos);
  EXPECT_NE(errorOf("- type: filters.fake\n  tag: a\n- type: filters.fake\n  tag: a\n").find("used twice"), std::string::npos);
  // The input of a stage is the data after its named input, not after the stage before it.
  const std::string e = errorOf(
      "- type: filters.fake\n  tag: raw\n- type: filters.fake_normals\n- type: surface.fake_mesher\n  inputs: raw\n");
  EXPECT_NE(e.find("needs normals"), std::string::npos) << e;
}

TEST(ChainOverrides, ByTagOrTypeWithCheckedValues) {
  Chain chain = load("- type: filters.fake\n  tag: first\n- type: filters.fake\n");
  applyOverride(chain, "first.drop=7");
  EXPECT_EQ(chain.stages[0].params.getInt("drop"), 7);
  EXPECT_EQ(chain.stages[1].params.getInt("drop"), 0);
  applyOverride(chain, "filters.fake.drop=4");  // no tag of that name: every stage of the type
  EXPECT_EQ(chain.stages[0].params.getInt("drop"), 4);
  EXPECT_EQ(chain.stages[1].params.getInt("drop"), 4);
  applyOverride(chain, "first.list=[2,3]");
  EXPECT_EQ(chain.stages[0].params.getDoubleList("list"), (std::vector<double>{2, 3}));
  applyOverride(chain, "first.point=1,2,3");
  EXPECT_EQ(chain.stages[0].params.getVector3("point"), Eigen::Vector3d(1, 2, 3));

  auto message = [&](const std::string& a) {
    try {
      applyOverride(chain, a);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("nostage.drop=1").find("no stage 'nostage'"), std::string::npos);
  EXPECT_NE(message("first.nokey=1").find("no parameter 'nokey'"), std::string::npos);
  EXPECT_NE(message("first.drop=x").find("--set first.drop=x"), std::string::npos);
  EXPECT_NE(message("nodot").find("stage.key=value"), std::string::npos);
}

TEST(ChainLoading, MissingOrUnreadableFiles) {
  test::TempDir dir;
  try {
    loadChainFile((dir / "none.yaml").string(), reg());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("none.yaml: no such file"), std::string::npos);
  }
  EXPECT_THROW(loadChainFile(dir.path().string(), reg()), InputError);
  test::writeTextFile(dir / "bin.yaml", std::string("\0\1\2", 3));
  EXPECT_THROW(loadChainFile((dir / "bin.yaml").string(), reg()), InputError);
}
