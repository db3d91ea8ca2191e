// The default chain end to end on the sweep scans that broke it before (issue 6): a dent beside a
// character line, two overlapping dents and a ding beside a dent, dents near the border and a
// cut-out, a shallow dent at 5x the noise, and the clean panel with an emblem recess and a
// handle pocket. Every in-scope deformation found with its type, nothing else reported.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "cli_fixture.h"

namespace {
std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}
}  // namespace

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
    if (scan == "clean_features") EXPECT_EQ(row[col["detections"]], "0") << "the emblem, handle pocket or step reported";
    if (!row[col["type_accuracy"]].empty()) EXPECT_EQ(row[col["type_accuracy"]], "1.000") << scan;
  }
  EXPECT_EQ(rows, 5);
  EXPECT_EQ(truths, 9) << "1 + 4 + 3 + 1 + 0 in-scope truths";
}
