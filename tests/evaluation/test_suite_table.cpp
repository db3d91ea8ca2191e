#include <gtest/gtest.h>

#include "dingdent/evaluation/suite_table.h"

using namespace dingdent::evaluation;

namespace {
SuiteRow row(const std::string& name, std::size_t truths, std::size_t dets, std::size_t tp) {
  SuiteRow r;
  r.scan = name;
  r.ran = true;
  r.metrics.truths = truths;
  r.metrics.detections = dets;
  r.metrics.true_positives = tp;
  r.metrics.type_correct = tp;
  r.metrics.localization_error_sum = static_cast<double>(tp);
  return r;
}
}  // namespace

TEST(SuiteTable, TotalRowSumsTheScansThatRan) {
  SuiteTable t;
  t.add(row("a", 3, 3, 3));
  t.add(row("b", 0, 2, 0));
  SuiteRow failed;
  failed.scan = "c";
  failed.error = "chain failed";
  failed.metrics.truths = 1;
  t.add(failed);
  const EvaluationMetrics total = t.total();
  EXPECT_EQ(total.truths, 4u);  // the failed scan's truth counts as missed
  EXPECT_EQ(total.detections, 5u);
  EXPECT_DOUBLE_EQ(total.precision(), 0.6);
  EXPECT_DOUBLE_EQ(total.recall(), 0.75);

  const std::string csv = t.csv();
  EXPECT_NE(csv.find("scan,status,truths,detections,true_positives"), std::string::npos);
  EXPECT_NE(csv.find("\na,ok,3,3,3,0,0,1.000,1.000,1.000,1.000,1.000,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nb,ok,0,2,0,2,0,1.000,0.000,0.000,,,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nc,failed: chain failed,1,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\ntotal,ok,4,5,3,2,1,0.750,0.600,0.667,"), std::string::npos) << csv;
  // One line per scan, a header and the total.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);

  const std::string md = t.markdown();
  EXPECT_NE(md.find("| a | 3 | 3 | 3 | 0 | 0 | 1.000 |"), std::string::npos) << md;
  EXPECT_NE(md.find("**total** (2 scans, 1 failed)"), std::string::npos) << md;
  EXPECT_NE(md.find("| c | 1 | failed: chain failed | | | | | | | | | 0.0 |"), std::string::npos) << md;
}

TEST(SuiteTable, FormatRatioMarksUndefinedValues) {
  EXPECT_EQ(formatRatio(0.66666), "0.667");
  EXPECT_EQ(formatRatio(std::nan("")), "-");
  EXPECT_EQ(formatRatio(std::nan(""), true), "");
}
