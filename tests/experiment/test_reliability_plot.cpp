#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "dingdent/evaluation/score_statistics.h"
#include "dingdent/experiment/reliability_plot.h"
#include "dingdent/experiment/sweep_plot.h"
#include "display_support.h"
#include "test_support.h"

namespace dingdent::test {
namespace {
namespace fs = std::filesystem;
using evaluation::Calibration;
using experiment::CalibrationSeries;
using experiment::PlotOutcome;
using experiment::ReliabilityPlot;

// Over-confident detections: certainty c is right about c * c of the time.
Calibration overConfident(int n) {
  std::vector<double> certainty;
  std::vector<bool> correct;
  for (int i = 0; i < n; ++i) {
    const double c = (i + 0.5) / n;
    certainty.push_back(c);
    correct.push_back(std::fmod(i * 0.618033988749895, 1.0) < c * c);
  }
  return evaluation::calibration(certainty, correct);
}

TEST(ReliabilityPlot, RendersBothSeriesAndTheDiagonal) {
  DINGDENT_REQUIRE_DISPLAY();
  TempDir dir;
  ReliabilityPlot plot;
  plot.setTitle("dent certainty");
  plot.setSeries({CalibrationSeries{"train", overConfident(400)}, CalibrationSeries{"test", overConfident(120)}});
  plot.setSize(640, 600);
  plot.setTimeLimit(60);
  const fs::path png_path = dir / "reliability.png";
  const PlotOutcome outcome = plot.render(png_path);
  ASSERT_TRUE(outcome.written) << outcome.problem;
  const Png png = readPng(png_path);
  ASSERT_EQ(png.width, 640);
  ASSERT_EQ(png.height, 600);
  const int total = png.width * png.height;
  const int white = png.countNear({255, 255, 255}, 3);
  EXPECT_LT(white, total - 2000) << "hardly anything drawn on the white background";
  EXPECT_GT(png.countNear({31, 119, 180}, 40), 200) << "the first series (blue) is missing";
  EXPECT_GT(png.countNear({214, 39, 40}, 40), 200) << "the second series (red) is missing";
  EXPECT_GT(png.countNear({128, 128, 128}, 20), 100) << "the diagonal (grey) is missing";
}

TEST(ReliabilityPlot, OneCalibrationRenders) {
  DINGDENT_REQUIRE_DISPLAY();
  TempDir dir;
  ReliabilityPlot plot;
  plot.setCalibration(overConfident(50));
  const PlotOutcome outcome = plot.render(dir / "one.png");
  ASSERT_TRUE(outcome.written) << outcome.problem;
  const Png png = readPng(dir / "one.png");
  EXPECT_GT(png.countNear({31, 119, 180}, 40), 100);
}

TEST(ReliabilityPlot, NothingToPlotWithoutNonEmptyBins) {
  TempDir dir;
  ReliabilityPlot plot;
  EXPECT_EQ(plot.render(dir / "none.png").problem, "nothing to plot");
  plot.setCalibration(evaluation::calibration({}, {}));
  const PlotOutcome outcome = plot.render(dir / "none.png");
  EXPECT_FALSE(outcome.written);
  EXPECT_EQ(outcome.problem, "nothing to plot");
  EXPECT_FALSE(fs::exists(dir / "none.png"));
}

TEST(ReliabilityPlot, RejectsInvalidInput) {
  ReliabilityPlot plot;
  Calibration bad = overConfident(20);
  bad.bins[3].observed_rate = 1.5;
  EXPECT_THROW(plot.setCalibration(bad), std::invalid_argument);
  Calibration reversed = overConfident(20);
  std::swap(reversed.bins[0].low, reversed.bins[0].high);
  EXPECT_THROW(plot.setSeries({CalibrationSeries{"reversed", reversed}}), std::invalid_argument);
  Calibration nan_mean = overConfident(20);
  nan_mean.bins[5].mean_certainty = std::nan("");
  try {
    plot.setSeries({CalibrationSeries{"test", nan_mean}});
    ADD_FAILURE() << "a NaN mean certainty in a non-empty bin was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("series \"test\", bin 5"), std::string::npos) << e.what();
  }
  EXPECT_THROW(plot.setSize(0, 400), std::invalid_argument);
  EXPECT_THROW(plot.setTimeLimit(0.0), std::invalid_argument);
  // Empty bins keep their NaN means: valid.
  EXPECT_NO_THROW(plot.setCalibration(evaluation::calibration({0.95}, {true})));
}

// SweepPlot renders through the same chart_png helper: still writes, still says why not.
TEST(SweepPlot, RendersAndSaysWhyNot) {
  TempDir dir;
  experiment::SweepPlot empty;
  EXPECT_EQ(empty.render(dir / "empty.png").problem, "nothing to plot");
  DINGDENT_REQUIRE_DISPLAY();
  experiment::SweepPlot plot;
  plot.setTitle("sweep");
  plot.setXLabel("threshold");
  plot.setSeries({experiment::PlotSeries{"chain", {0.1, 0.2, 0.3}, {0.5, 0.7, 0.9}, {0.9, 0.8, 0.6}}});
  plot.setSize(500, 300);
  const PlotOutcome outcome = plot.render(dir / "sweep.png");
  ASSERT_TRUE(outcome.written) << outcome.problem;
  const Png png = readPng(dir / "sweep.png");
  EXPECT_EQ(png.width, 500);
  EXPECT_EQ(png.height, 300);
  EXPECT_GT(png.countNear({31, 119, 180}, 40), 100);
}

}  // namespace
}  // namespace dingdent::test
