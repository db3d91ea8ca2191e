#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "dingdent/evaluation/ground_truth.h"
#include "test_support.h"

namespace fs = std::filesystem;
using dingdent::test::runCommand;

namespace {
bool haveBinary() { return fs::exists(dingdent::test::dingdentBinary()); }
}  // namespace

TEST(SynthCommand, WritesEachScanAndItsTruth) {
  if (!haveBinary()) GTEST_SKIP() << "skipped: the dingdent binary is not built";
  dingdent::test::TempDir dir;
  dingdent::test::writeTextFile(dir / "spec.yaml", R"(
scans:
  - name: a
    panel: {size_mm: [80, 60]}
    deformations: [{type: dent, position: [0, 0], diameter_mm: 20, depth_mm: 1}]
    scanner: {viewpoint: [0, 0, 400], spacing_mm: 2, noise_sigma_mm: 0.05}
    operator: {min_size_mm: 10, max_size_mm: 30}
  - name: b
    sampling: exact
    exact: {spacing_mm: 2}
    output: {format: stl}
)");
  const auto out = dir / "out";
  const auto r = runCommand(dingdent::test::dingdentBinary().string() + " synth " + (dir / "spec.yaml").string() +
                            " --output " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "a.ply"));
  EXPECT_TRUE(fs::exists(out / "b.stl"));
  const auto truth = dingdent::evaluation::readGroundTruth((out / "a.truth.json").string());
  ASSERT_EQ(truth.deformations.size(), 1u);
  EXPECT_EQ(truth.deformations[0].type, "dent");
  EXPECT_DOUBLE_EQ(truth.min_size_mm, 10.0);
  ASSERT_TRUE(truth.viewpoint.has_value());
  EXPECT_DOUBLE_EQ(truth.viewpoint->z(), 400.0);
  EXPECT_DOUBLE_EQ(truth.noise_sigma_mm, 0.05);  // scanner.noise_sigma_mm, at the top level
  EXPECT_NE(dingdent::test::readTextFile(out / "a.truth.json").find("\n  \"noise_sigma_mm\": 0.05,\n"), std::string::npos);
  const auto exact = dingdent::evaluation::readGroundTruth((out / "b.truth.json").string());
  EXPECT_TRUE(exact.deformations.empty());
  EXPECT_EQ(exact.noise_sigma_mm, 0.0);  // exact samples have no noise
}

TEST(SynthCommand, BadSpecExitsTwoWithTheErrorLine) {
  if (!haveBinary()) GTEST_SKIP() << "skipped: the dingdent binary is not built";
  dingdent::test::TempDir dir;
  dingdent::test::writeTextFile(dir / "spec.yaml", "name: a\nscaner: {}\n");
  const auto r = runCommand(dingdent::test::dingdentBinary().string() + " synth " + (dir / "spec.yaml").string() +
                            " --output " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("dingdent: error:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("scaner"), std::string::npos) << r.err;
}

TEST(SynthCommand, ListAndOnly) {
  if (!haveBinary()) GTEST_SKIP() << "skipped: the dingdent binary is not built";
  const std::string spec = (dingdent::test::sourceDir() / "scans" / "chapter.yaml").string();
  auto r = runCommand(dingdent::test::dingdentBinary().string() + " synth " + spec + " --list");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("casing_panel_14626"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("car_door_32202"), std::string::npos) << r.out;
  dingdent::test::TempDir dir;
  r = runCommand(dingdent::test::dingdentBinary().string() + " synth " + spec + " --only casing_panel_3647 --output " +
                 dir.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("casing_panel_3647: 3647 points"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "casing_panel_3647.ply"));
  EXPECT_FALSE(fs::exists(dir / "casing_panel_14626.ply"));
  r = runCommand(dingdent::test::dingdentBinary().string() + " synth " + spec + " --only nosuch --output " + dir.path().string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nosuch"), std::string::npos) << r.err;
}

// --redraw lists a validation draw's scenes, all train, as many as --scenes asks; a split
// other than train, --scenes without --redraw, or a seed that meets the corpus's own exit 2.
TEST(SynthCommand, RedrawMakesAValidationDrawAndRefusesWhatWouldLeak) {
  if (!haveBinary()) GTEST_SKIP() << "skipped: the dingdent binary is not built";
  const std::string synth = dingdent::test::dingdentBinary().string() + " synth " +
                            (dingdent::test::sourceDir() / "tests/synth/smoke_corpus.yaml").string();
  auto r = runCommand(synth + " --redraw 5000 --scenes 4 --list");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("c0001  (scanner, train"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("c0005"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("test"), std::string::npos) << r.out;
  for (const std::string& bad : {std::string(" --redraw 5000 --split test --list"), std::string(" --scenes 4 --list"),
                                 std::string(" --redraw 900 --list")}) {
    r = runCommand(synth + bad);
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find("dingdent: error:"), std::string::npos) << bad << ": " << r.err;
  }
}

// A corpus made with several jobs is the same, file for file, as one made with one, and a
// split holds exactly its scene numbers.
TEST(SynthCommand, CorpusJobsMakeTheSameFilesAndSplitsHoldTheirScenes) {
  if (!haveBinary()) GTEST_SKIP() << "skipped: the dingdent binary is not built";
  dingdent::test::TempDir dir;
  dingdent::test::writeTextFile(dir / "corpus.yaml", R"(
distributions:
  seed: 31
  scenes: 6
  split: {train: [1, 3], test: [4, 5], sealed: [6, 6]}
  points_budget: 10000
  model_share: 0
  real_share: 0
  crop_mm: [150, 180]
)");
  const std::string synth = dingdent::test::dingdentBinary().string() + " -q synth " + (dir / "corpus.yaml").string();
  ASSERT_EQ(runCommand(synth + " --split train --jobs 1 --output " + (dir / "one").string()).exit_code, 0);
  const auto r = runCommand(synth + " --split train --jobs 3 --output " + (dir / "three").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir / "one")) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  ASSERT_EQ(names.size(), 6u) << "three scenes, each a scan and a truth";
  EXPECT_EQ(names.front().substr(0, 5), "c0001");
  EXPECT_EQ(names.back().substr(0, 5), "c0003");
  for (const auto& n : names)
    EXPECT_EQ(dingdent::test::readTextFile(dir / "one" / n), dingdent::test::readTextFile(dir / "three" / n)) << n;
  const auto sealed = runCommand(synth + " --split sealed --list");
  EXPECT_EQ(sealed.exit_code, 0) << sealed.err;
  EXPECT_NE(sealed.out.find("c0006"), std::string::npos) << sealed.out;
  EXPECT_EQ(sealed.out.find("c0005"), std::string::npos) << sealed.out;
  EXPECT_EQ(runCommand(synth + " --split validation --list").exit_code, 2);
}
