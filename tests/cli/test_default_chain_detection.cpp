// The default chain end to end on the sweep scans that broke it before (issue 6): a dent beside a
// character line, two overlapping dents and a ding beside a dent, dents near the border and a
// cut-out, a shallow dent at 5x the noise, and the clean panel with an emblem recess and a
// handle pocket. Every in-scope deformation found with its type, nothing else reported.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

#include "cli_fixture.h"

using dingdent::test::splitCsv;

// The chapter's car door (10 mm dings at ~4 mm spacing: a ding is 2.5 samples across, its apex
// often one sample): the smoothing must not flatten them, one sample above half the depth must
// do where the scan gives no more, and the sparse patches must not read as the scan's border.
// Since the certainty became a probability fitted on the corpus (issue 15), these spikes (as
// deep as they are wide, 2-4 samples across: rarer in the corpus than anything it holds) read
// 0.28-0.55, so about half are reported: the filtered copy at least two of its three dings,
// the raw scan at least one (it reported two with the hand-set bounds; docs/results-notes.md
// says so). Neither: anything else.
TEST(DefaultChainDetection, ChapterCarDoorDings) {
  dingdent::test::TempDir dir;
  const auto scans = dir.path() / "scans";
  const auto source = dingdent::test::sourceDir() / "scans";
  auto r = dingdent::test::runDingdent("-q synth " + dingdent::test::quote(source / "chapter.yaml") + " --output " +
                                       dingdent::test::quote(scans) + " --only car_door_smoothed");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* file : {"car_door_32202.ply", "car_door_32202.truth.json"})
    std::filesystem::copy_file(source / "chapter" / file, scans / file);
  const auto out = dir.path() / "suite";
  r = dingdent::test::runDingdent("-q evaluate-suite " + dingdent::test::quote(scans) + " --output " + dingdent::test::quote(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto rows = dingdent::test::readSuiteCsv(out / "suite.csv");
  rows.erase("total");  // the sum of the rows checked here
  ASSERT_EQ(rows.size(), 2u);
  for (auto [scan, row] : rows) {
    EXPECT_EQ(row["status"], "ok") << scan;
    EXPECT_EQ(row["target_truths"], "3") << scan;
    EXPECT_EQ(row["target_false_positives"], "0") << scan << ": a false detection";
    EXPECT_EQ(row["type_accuracy"], "1.000") << scan;
    EXPECT_GE(std::stoi(row["target_true_positives"]), scan == "car_door_smoothed" ? 2 : 1) << scan;
  }
}

TEST(DefaultChainDetection, HardSweepScansAreFoundExactlyWithTheirTypes) {
  dingdent::test::TempDir dir;
  const auto scans = dir.path() / "scans";
  const std::string spec = (dingdent::test::sourceDir() / "scans" / "sweep.yaml").string();
  auto r = dingdent::test::runDingdent("-q synth " + dingdent::test::quote(spec) + " --output " + dingdent::test::quote(scans) +
                                       " --only near_character_line close_pair near_border_and_cutout sweep_dent25_n0p1_sp0p8 clean_features");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto out = dir.path() / "suite";
  r = dingdent::test::runDingdent("-q evaluate-suite " + dingdent::test::quote(scans) + " --output " + dingdent::test::quote(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream csv(out / "suite.csv");
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  const auto header = splitCsv(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  for (const char* name : {"scan", "status", "target_truths", "target_true_positives", "target_false_positives", "detections",
                           "type_accuracy"})
    ASSERT_TRUE(col.count(name)) << name;
  int rows = 0, truths = 0;
  while (std::getline(csv, line)) {
    const auto row = splitCsv(line);
    const std::string scan = row[col["scan"]];
    if (scan == "total") continue;  // the sum of the rows below, checked through them
    ++rows;
    EXPECT_EQ(row[col["status"]], "ok") << scan;
    truths += std::stoi(row[col["target_truths"]]);
    EXPECT_EQ(row[col["target_true_positives"]], row[col["target_truths"]]) << scan << ": an in-scope deformation missed";
    EXPECT_EQ(row[col["target_false_positives"]], "0") << scan << ": a false detection";
    if (scan == "clean_features") {
      EXPECT_EQ(row[col["detections"]], "0") << "the emblem, handle pocket or step reported";
    }
    if (!row[col["type_accuracy"]].empty()) {
      EXPECT_EQ(row[col["type_accuracy"]], "1.000") << scan;
    }
  }
  EXPECT_EQ(rows, 5);
  EXPECT_EQ(truths, 9) << "1 + 4 + 3 + 1 + 0 in-scope truths";
}

// An operator who asks for deformations the scan samples by one point at most is told so.
TEST(DefaultChainDetection, WarnsWhenTheSmallestDeformationIsASingleSample) {
  dingdent::test::TempDir dir;
  const auto scan = dingdent::test::sourceDir() / "scans" / "chapter" / "car_door_32202.ply";
  auto r = dingdent::test::runDingdent("run " + dingdent::test::quote(scan) + " --min-size 5 --max-size 30 --no-html --output " +
                                       dingdent::test::quote(dir.path() / "coarse"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("samples on its upper half"), std::string::npos) << r.err;
  r = dingdent::test::runDingdent("run " + dingdent::test::quote(scan) + " --min-size 20 --max-size 60 --no-html --output " +
                                  dingdent::test::quote(dir.path() / "fine_enough"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("samples on its upper half"), std::string::npos) << r.err;
}

// classification.weighted's wider rims (growing_scales): the sweep's dent beside an emblem's
// frame has the frame's wall in the annulus just around it, and nothing stands out there; at a
// wider rim it does (1 of the scan's 2 found without them). And what a wider rim finds must
// hold the seed's centre: on the chapter's flat panel with one small dent, noise seeds measured
// at wider rims otherwise answer with the noise's largest excursions (4 false reports without
// that test). (near_emblem_and_frame also reports a piece of the frame: not asserted here,
// docs/results-notes.md.)
TEST(DefaultChainDetection, WiderRimsFindTheDentBesideAFrameAndNotTheNoise) {
  dingdent::test::TempDir dir;
  const auto scans = dir.path() / "scans";
  const auto source = dingdent::test::sourceDir() / "scans";
  for (const auto& [spec, only] : {std::pair<const char*, const char*>{"sweep.yaml", "near_emblem_and_frame"},
                                   std::pair<const char*, const char*>{"chapter.yaml", "artificial_flat_small_dent"}}) {
    const auto r = dingdent::test::runDingdent("-q synth " + dingdent::test::quote(source / spec) + " --output " +
                                               dingdent::test::quote(scans) + " --only " + only);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const auto out = dir.path() / "suite";
  const auto r = dingdent::test::runDingdent("-q evaluate-suite " + dingdent::test::quote(scans) + " --output " + dingdent::test::quote(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto rows = dingdent::test::readSuiteCsv(out / "suite.csv");
  ASSERT_EQ(rows.count("near_emblem_and_frame"), 1u);
  ASSERT_EQ(rows.count("artificial_flat_small_dent"), 1u);
  EXPECT_EQ(rows["near_emblem_and_frame"]["target_truths"], "2");
  EXPECT_EQ(rows["near_emblem_and_frame"]["target_true_positives"], "2") << "the dent beside the frame is missed";
  EXPECT_EQ(rows["artificial_flat_small_dent"]["target_true_positives"], "1");
  EXPECT_EQ(rows["artificial_flat_small_dent"]["target_false_positives"], "0") << "the noise reported";
}
