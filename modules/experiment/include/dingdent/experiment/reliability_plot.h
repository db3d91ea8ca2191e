#pragma once
// A reliability diagram (DeGroot & Fienberg 1983; as drawn by Niculescu-Mizil & Caruana 2005,
// ICML, and Guo et al. 2017, ICML) as a PNG through VTK's charts, rendered the way SweepPlot
// is (vtkChartXY offscreen, vtkPNGWriter, in a forked child with a time limit; chart_png.h).
//
// Drawn: the diagonal (perfect calibration, dashed grey); for each series, its non-empty bins'
// observed rate against their mean certainty as a line through points, each point's size
// growing with the square root of its bin's count (area ~ count, scaled to the largest bin of
// all series); axes fixed to [0, 1], "certainty" (x) and "share of detections that are true"
// (y); a legend naming the series with their ECE. Empty bins are left out.
#include <filesystem>
#include <string>
#include <vector>

#include "dingdent/evaluation/score_statistics.h"
#include "dingdent/experiment/plot_outcome.h"

class vtkChartXY;

namespace dingdent::experiment {

struct CalibrationSeries {
  std::string name;  // e.g. "train", "test"
  evaluation::Calibration calibration;
};

class ReliabilityPlot {
public:
  void setTitle(const std::string& title) { title_ = title; }
  // One series named "detections". Both setters replace what was set before and throw
  // std::invalid_argument on a malformed calibration: a bin outside [0, 1] or with low >= high,
  // or a non-empty bin whose mean certainty or observed rate is not in [0, 1].
  void setCalibration(const evaluation::Calibration& calibration);
  void setSeries(const std::vector<CalibrationSeries>& series);
  // Pixels; throws std::invalid_argument when not positive.
  void setSize(int width, int height);
  // Seconds the rendering child may take; throws std::invalid_argument when not positive.
  void setTimeLimit(double seconds);

  // written, or why not: "nothing to plot" when no series has a non-empty bin, no display,
  // or a rendering failure (see chart_png.h).
  PlotOutcome render(const std::filesystem::path& png) const;

private:
  void draw(vtkChartXY& chart) const;  // in the rendering child
  std::string title_ = "reliability";
  std::vector<CalibrationSeries> series_;
  int width_ = 700, height_ = 640;
  double time_limit_ = 60.0;
};

}  // namespace dingdent::experiment
