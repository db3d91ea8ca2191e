// dingdent/common/format.h: the one home of fixed() and of CSV cells.
#include <gtest/gtest.h>

#include <cmath>

#include "dingdent/common/format.h"

TEST(Format, FixedAndFixedOrEmpty) {
  EXPECT_EQ(dingdent::fixed(2.0 / 3.0, 3), "0.667");
  EXPECT_EQ(dingdent::fixed(-1.5, 0), "-2");
  EXPECT_EQ(dingdent::fixedOrEmpty(2.0 / 3.0, 2), "0.67");
  EXPECT_EQ(dingdent::fixedOrEmpty(std::nan(""), 2), "");
  EXPECT_EQ(dingdent::fixedOrEmpty(INFINITY, 2), "");
}

TEST(Format, CsvCellKeepsLineBreaksInQuotesOrMakesThemSpaces) {
  using dingdent::CsvNewlines;
  using dingdent::csvCell;
  EXPECT_EQ(csvCell("plain"), "plain");
  EXPECT_EQ(csvCell("a,b"), "\"a,b\"");
  EXPECT_EQ(csvCell("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csvCell("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csvCell("cr\ronly"), "cr\ronly") << "RFC 4180 cells quote for \\n; a lone \\r is kept as it is";
  EXPECT_EQ(csvCell("plain", CsvNewlines::AsSpaces), "plain");
  EXPECT_EQ(csvCell("two\nlines", CsvNewlines::AsSpaces), "\"two lines\"");
  EXPECT_EQ(csvCell("cr\r\nlf, \"q\"", CsvNewlines::AsSpaces), "\"cr  lf, \"\"q\"\"\"");
}
