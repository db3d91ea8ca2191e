#include <gtest/gtest.h>

#include <filesystem>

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
