// Threshold methods on hand-made 256-bin histograms.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "dingdent/analysis/threshold_selection.h"

using namespace dingdent::analysis;

namespace {
// Bins of width 1 between 0 and 256: bin b holds [b - 1, b).
Histogram unitHistogram() {
  Histogram h;
  h.min = 0.0;
  h.max = 256.0;
  return h;
}
void set(Histogram& h, int bin, std::uint64_t count) { h.counts[static_cast<std::size_t>(bin - 1)] = count; }
}  // namespace

TEST(Histogram, BinsAreEquallyWideBetweenMinAndMax) {
  const Histogram h = unitHistogram();
  EXPECT_EQ(h.binOf(0.0), 1);
  EXPECT_EQ(h.binOf(0.99), 1);
  EXPECT_EQ(h.binOf(1.0), 2);
  EXPECT_EQ(h.binOf(255.5), 256);
  EXPECT_EQ(h.binOf(256.0), 256);  // the maximum belongs to the last bin
  EXPECT_EQ(h.binOf(-3.0), 1);
  EXPECT_DOUBLE_EQ(h.lowerEdge(1), 0.0);
  EXPECT_DOUBLE_EQ(h.lowerEdge(163), 162.0);
  EXPECT_DOUBLE_EQ(h.lowerEdge(257), 256.0);

  const Histogram v = Histogram::of({0.1, 0.2, 0.2, 0.35});
  EXPECT_DOUBLE_EQ(v.min, 0.1);
  EXPECT_DOUBLE_EQ(v.max, 0.35);
  EXPECT_EQ(v.total(), 4u);
  EXPECT_EQ(v.count(1), 1u);
  EXPECT_EQ(v.count(256), 1u);
  EXPECT_EQ(v.count(v.binOf(0.2)), 2u);
  EXPECT_EQ(v.binOf(0.2), 103);  // (0.2 - 0.1) / 0.25 * 256 = 102.4

  const Histogram flat = Histogram::of({0.3, 0.3});
  EXPECT_EQ(flat.count(1), 2u);
}

TEST(ThresholdSelection, PercentileKeepsTheTopOfTheNodes) {
  Histogram h = unitHistogram();
  set(h, 1, 50);
  set(h, 2, 30);
  set(h, 3, 20);
  EXPECT_EQ(percentileBin(h, 0), 1);
  EXPECT_EQ(percentileBin(h, 50), 2);   // bin 1 holds 50 %
  EXPECT_EQ(percentileBin(h, 51), 3);
  EXPECT_EQ(percentileBin(h, 80), 3);
  EXPECT_EQ(percentileBin(h, 100), 4);  // nothing above
}

TEST(ThresholdSelection, OtsuSplitsTwoModes) {
  Histogram h = unitHistogram();
  set(h, 10, 100);
  set(h, 200, 20);
  EXPECT_EQ(otsuBin(h), 11);  // every split between the spikes is as good; the first wins
  Histogram g = unitHistogram();
  for (int b = 1; b <= 256; ++b) {
    const double a = std::exp(-0.5 * std::pow((b - 60) / 25.0, 2)), c = std::exp(-0.5 * std::pow((b - 180) / 25.0, 2));
    set(g, b, static_cast<std::uint64_t>(std::lround(1000 * (a + c))));
  }
  EXPECT_GE(otsuBin(g), 110);
  EXPECT_LE(otsuBin(g), 130);
  Histogram one = unitHistogram();
  set(one, 7, 5);
  EXPECT_EQ(otsuBin(one), 257);
}

TEST(ThresholdSelection, TriangleFindsTheEndOfTheBulk) {
  // Peak at bin 3, straight fall to bin 22, empty to the tail (bins 100 and 256).
  Histogram h = unitHistogram();
  for (int b = 3; b <= 22; ++b) set(h, b, static_cast<std::uint64_t>(1000 - 50 * (b - 3)));
  set(h, 1, 200);
  set(h, 100, 1);
  set(h, 256, 1);
  // The line (3, 1000)-(257, 0) lies furthest above the histogram at bin 23: threshold 24.
  EXPECT_EQ(triangleBin(h), 24);
  Histogram top = unitHistogram();
  set(top, 1, 3);
  set(top, 256, 10);
  EXPECT_EQ(triangleBin(top), 257);  // peak is the last bin: nothing above it
}

TEST(ThresholdSelection, NoiseFloorIsMedianPlusKMad) {
  Histogram h = unitHistogram();
  set(h, 100, 50);
  set(h, 101, 100);
  set(h, 102, 50);
  set(h, 256, 1);
  // Mass spread evenly in each bin: median 100 + 50.5 / 100 = 100.505. Half of the 201
  // nodes (100.5) lie within +-d of it: 100 * (0.495 + d) + 50 * (d - 0.495) = 100.5 with
  // densities 100 and 50 per unit in bins 101 and 102, so d = MAD = 0.505.
  const double median = 100.505, mad = 0.505;
  double value = 0;
  const int bin = noiseFloorBin(h, 3.0, &value);
  EXPECT_NEAR(value, median + 3 * 1.4826 * mad, 1e-3);
  EXPECT_EQ(bin, 103);
  EXPECT_EQ(noiseFloorBin(h, 0.0), 101);
  EXPECT_EQ(noiseFloorBin(h, 300.0), 257);  // above the maximum
}

TEST(ThresholdSelection, AutoMethodsByName) {
  Histogram h = unitHistogram();
  for (int b = 3; b <= 22; ++b) set(h, b, static_cast<std::uint64_t>(1000 - 50 * (b - 3)));
  set(h, 1, 200);
  set(h, 100, 1);
  set(h, 256, 1);
  EXPECT_EQ(autoThresholdBin(h, "otsu"), otsuBin(h));
  EXPECT_EQ(autoThresholdBin(h, "triangle"), triangleBin(h));
  EXPECT_EQ(autoThresholdBin(h, "noise_floor"), noiseFloorBin(h, 2.5));
  EXPECT_EQ(autoThresholdBin(h, "triangle_floor"), std::max(triangleBin(h), noiseFloorBin(h, 2.5)));
  EXPECT_EQ(std::string(kDefaultAutoMethod), "triangle_floor");
  // Peak in the last bin: no knee, the noise floor decides alone.
  Histogram top = unitHistogram();
  set(top, 100, 300);
  set(top, 101, 300);
  set(top, 256, 350);
  ASSERT_EQ(triangleBin(top), 257);
  EXPECT_EQ(autoThresholdBin(top, "triangle_floor"), noiseFloorBin(top, 2.5));
  EXPECT_LT(autoThresholdBin(top, "triangle_floor"), 257);
  EXPECT_THROW(autoThresholdBin(h, "magic"), std::invalid_argument);
  bool has_default = false;
  for (const auto& m : autoThresholdMethods()) has_default |= m == kDefaultAutoMethod;
  EXPECT_TRUE(has_default);
}
