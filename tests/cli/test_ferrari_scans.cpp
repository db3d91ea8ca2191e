// Panels of a real car (scans/ferrari.yaml: ../shared/data/ferrari_parts.npz) through the default
// chain: what docs/results-notes.md reports must keep holding. Skipped, visibly, without the data.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "cli_fixture.h"

namespace {
using Row = dingdent::test::SuiteRow;
using dingdent::test::readSuiteCsv;

std::string withDataDir(const std::filesystem::path& dir) {
  return "DINGDENT_DATA_DIR=" + dingdent::test::quote(dir) + " ";
}

// scans/ferrari.yaml's scenes `only` (space separated) synthesized into dir and scored by the
// default chain: suite.csv's rows by scan; empty after a failure the test has reported.
std::map<std::string, Row> scoreFerrariScenes(const std::filesystem::path& dir, const std::string& only) {
  const auto scans = dir / "scans";
  const auto spec = dingdent::test::sourceDir() / "scans" / "ferrari.yaml";
  auto r = dingdent::test::runCommand(withDataDir(dingdent::test::sharedDataDir()) +
                                      dingdent::test::quote(dingdent::test::dingdentBinary()) + " -q synth " +
                                      dingdent::test::quote(spec) + " --output " + dingdent::test::quote(scans) +
                                      " --only " + only);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return {};
  const auto out = dir / "suite";
  r = dingdent::test::runDingdent("-q evaluate-suite " + dingdent::test::quote(scans) + " --output " + dingdent::test::quote(out));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return {};
  return readSuiteCsv(out / "suite.csv");
}
}  // namespace

TEST(FerrariScans, AMissingModelFileIsOneLineNamingIt) {
  dingdent::test::TempDir dir;
  dingdent::test::writeTextFile(dir / "spec.yaml", R"(
name: door
panel: {shape: model, size_mm: [100, 80], model: {file: no_such_car.npz, center_mm: [0, -1000, 600]}}
)");
  auto r = dingdent::test::runCommand(withDataDir(dir.path()) + dingdent::test::quote(dingdent::test::dingdentBinary()) +
                                      " synth " + dingdent::test::quote(dir / "spec.yaml") + " --output " +
                                      dingdent::test::quote(dir / "out"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(dingdent::test::lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("dingdent: error: " + (dir / "no_such_car.npz").string() + ": model file does not exist"),
            std::string::npos)
      << r.err;

  dingdent::test::writeTextFile(dir / "no_such_car.npz", "PK garbage");
  r = dingdent::test::runCommand(withDataDir(dir.path()) + dingdent::test::quote(dingdent::test::dingdentBinary()) +
                                 " synth " + dingdent::test::quote(dir / "spec.yaml") + " --output " +
                                 dingdent::test::quote(dir / "out"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(dingdent::test::lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("no_such_car.npz: not a zip"), std::string::npos) << r.err;
}

// The door with its handle pod, lock, shoulder and cut lines, and the bonnet with its side line
// (scans/ferrari.yaml), as measured on 2026-12-14 (docs/results-notes.md): nothing reported on a
// design surface; on the bonnet every deformation found; on the door the dent beside the cut
// line and the hammer dent found, while the 0.4 mm ding under the handle and the 0.35 mm dent
// on the shoulder line stay below the residual detector's threshold (4 x a panel-wide sigma
// that the door's design features raise to 0.13 mm). Should they be found one day, raise 2 here.
TEST(FerrariScans, DesignSurfacesReportNothingAndTheDentsOnThemAreFound) {
  DINGDENT_REQUIRE_SHARED_DATA("ferrari_parts.npz");
  dingdent::test::TempDir dir;
  auto rows = scoreFerrariScenes(dir.path(), "ferrari_door_dented ferrari_bonnet_dented");
  ASSERT_EQ(rows.count("ferrari_door_dented"), 1u);
  ASSERT_EQ(rows.count("ferrari_bonnet_dented"), 1u);
  for (const char* scan : {"ferrari_door_dented", "ferrari_bonnet_dented"}) {
    Row& row = rows[scan];
    EXPECT_EQ(row["status"], "ok") << scan;
    EXPECT_EQ(row["target_truths"], "4") << scan;
    EXPECT_EQ(row["target_false_positives"], "0") << scan << ": a design surface reported";
    EXPECT_EQ(row["type_accuracy"], "1.000") << scan;
  }
  EXPECT_EQ(rows["ferrari_bonnet_dented"]["target_true_positives"], "4");
  EXPECT_GE(std::stoi(rows["ferrari_door_dented"]["target_true_positives"]), 2);
}

// The sill under the door: its 16 mm dent lies beside a strip seen near grazing incidence, and
// just around the dent that strip gives a band of 0.6 mm, as deep as the dent; measured again
// at growing scales (classification.weighted growing_scales) the dent stands out, and the
// design surface reports nothing. Without growing_scales it is 2 of 3 found.
TEST(FerrariScans, TheSillsDentBesideAGrazingStripIsFoundAtAWiderScale) {
  DINGDENT_REQUIRE_SHARED_DATA("ferrari_parts.npz");
  dingdent::test::TempDir dir;
  auto rows = scoreFerrariScenes(dir.path(), "ferrari_sill_dented");
  ASSERT_EQ(rows.count("ferrari_sill_dented"), 1u);
  Row& row = rows["ferrari_sill_dented"];
  EXPECT_EQ(row["target_truths"], "3");
  EXPECT_EQ(row["target_true_positives"], "3");
  EXPECT_EQ(row["target_false_positives"], "0");
  EXPECT_EQ(row["type_accuracy"], "1.000");
}
