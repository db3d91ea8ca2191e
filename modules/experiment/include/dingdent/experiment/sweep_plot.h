#pragma once
// Recall and precision against a swept value, as a PNG line chart through VTK's charts
// (vtkChartXY in an offscreen vtkContextView, written with vtkPNGWriter). Rendering happens in
// a forked child process with a time limit: without a usable display VTK may abort or hang,
// and then the plot is skipped with the reason, never the experiment.
#include <filesystem>
#include <string>
#include <vector>

#include "dingdent/experiment/experiment_runner.h"
#include "dingdent/experiment/plot_outcome.h"

class vtkChartXY;

namespace dingdent::experiment {

struct PlotSeries {
  std::string name;
  std::vector<double> x, recall, precision;  // sorted by x
};

// The series of a one-parameter experiment: a single sweep with one numeric parameter
// (x = its value or offset; the base point left out), or no sweep and scan sets with `x`.
// One series per chain (per chain and set when the x is the sweep's and there are several
// sets). Empty when the experiment is not of that shape or has fewer than two x values.
std::vector<PlotSeries> plotSeries(const ExperimentResult& result);
std::string plotXLabel(const ExperimentResult& result);

class SweepPlot {
public:
  void setTitle(const std::string& title) { title_ = title; }
  void setXLabel(const std::string& label) { x_label_ = label; }
  void setSeries(const std::vector<PlotSeries>& series) { series_ = series; }
  void setSize(int width, int height) { width_ = width, height_ = height; }
  void setTimeLimit(double seconds) { time_limit_ = seconds; }

  PlotOutcome render(const std::filesystem::path& png) const;

private:
  void draw(vtkChartXY& chart) const;  // in the rendering child
  std::string title_, x_label_;
  std::vector<PlotSeries> series_;
  int width_ = 900, height_ = 520;
  double time_limit_ = 60.0;
};

}  // namespace dingdent::experiment
