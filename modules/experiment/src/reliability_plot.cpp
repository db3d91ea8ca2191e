#include "dingdent/experiment/reliability_plot.h"

#include <vtkAxis.h>
#include <vtkChartXY.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotPoints.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "chart_png.h"

namespace dingdent::experiment {
namespace fs = std::filesystem;

namespace {

bool inUnit(double v) { return std::isfinite(v) && v >= 0.0 && v <= 1.0; }

void checkCalibration(const CalibrationSeries& s) {
  for (std::size_t k = 0; k < s.calibration.bins.size(); ++k) {
    const evaluation::ReliabilityBin& b = s.calibration.bins[k];
    const std::string where = "reliability plot: series \"" + s.name + "\", bin " + std::to_string(k);
    if (!inUnit(b.low) || !inUnit(b.high) || b.low >= b.high)
      throw std::invalid_argument(where + ": its range is not an interval inside [0, 1]");
    if (b.count > 0 && (!inUnit(b.mean_certainty) || !inUnit(b.observed_rate)))
      throw std::invalid_argument(where + ": mean certainty and observed rate must be in [0, 1]");
  }
}

// A two-column table (x, y) for one plot.
void fillTable(vtkTable& table, const std::string& y_name, const std::vector<double>& x, const std::vector<double>& y) {
  vtkNew<vtkDoubleArray> xs, ys;
  xs->SetName("certainty");
  ys->SetName(y_name.c_str());
  table.AddColumn(xs);
  table.AddColumn(ys);
  table.SetNumberOfRows(static_cast<vtkIdType>(x.size()));
  for (std::size_t k = 0; k < x.size(); ++k) {
    table.SetValue(static_cast<vtkIdType>(k), 0, x[k]);
    table.SetValue(static_cast<vtkIdType>(k), 1, y[k]);
  }
}

}  // namespace

void ReliabilityPlot::setCalibration(const evaluation::Calibration& calibration) {
  setSeries({CalibrationSeries{"detections", calibration}});
}

void ReliabilityPlot::setSeries(const std::vector<CalibrationSeries>& series) {
  for (const CalibrationSeries& s : series) checkCalibration(s);
  series_ = series;
}

void ReliabilityPlot::setSize(int width, int height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("reliability plot: the size must be positive");
  width_ = width, height_ = height;
}

void ReliabilityPlot::setTimeLimit(double seconds) {
  if (!(seconds > 0.0)) throw std::invalid_argument("reliability plot: the time limit must be positive");
  time_limit_ = seconds;
}

void ReliabilityPlot::draw(vtkChartXY& chart) const {
  chart.SetTitle(title_);
  chart.GetTitleProperties()->SetFontSize(16);
  for (int axis : {vtkAxis::BOTTOM, vtkAxis::LEFT}) {
    chart.GetAxis(axis)->SetBehavior(vtkAxis::FIXED);
    chart.GetAxis(axis)->SetRange(0.0, 1.0);
  }
  chart.GetAxis(vtkAxis::BOTTOM)->SetTitle("certainty");
  chart.GetAxis(vtkAxis::LEFT)->SetTitle("share of detections that are true");
  chart.SetShowLegend(true);

  vtkNew<vtkTable> diagonal;
  fillTable(*diagonal, "perfect calibration", {0.0, 1.0}, {0.0, 1.0});
  vtkPlot* ideal = chart.AddPlot(vtkChart::LINE);
  ideal->SetInputData(diagonal, 0, 1);
  ideal->SetColor(128, 128, 128, 255);
  ideal->SetWidth(1.5f);
  ideal->GetPen()->SetLineType(vtkPen::DASH_LINE);

  std::size_t largest = 1;
  for (const CalibrationSeries& s : series_)
    for (const evaluation::ReliabilityBin& b : s.calibration.bins) largest = std::max(largest, b.count);
  static const unsigned char colors[][3] = {{31, 119, 180}, {214, 39, 40}, {44, 160, 44}, {148, 103, 189},
                                            {255, 127, 14}, {23, 190, 207}, {140, 86, 75}, {127, 127, 127}};
  for (std::size_t i = 0; i < series_.size(); ++i) {
    const CalibrationSeries& s = series_[i];
    std::vector<double> x, y;
    std::vector<std::size_t> counts;
    for (const evaluation::ReliabilityBin& b : s.calibration.bins)
      if (b.count > 0) x.push_back(b.mean_certainty), y.push_back(b.observed_rate), counts.push_back(b.count);
    if (x.empty()) continue;
    const unsigned char* c = colors[i % 8];
    char ece[48];
    std::snprintf(ece, sizeof ece, " (ECE %.3f)", s.calibration.expected_calibration_error);
    vtkNew<vtkTable> table;
    fillTable(*table, s.name + ece, x, y);
    vtkPlot* line = chart.AddPlot(vtkChart::LINE);
    line->SetInputData(table, 0, 1);
    line->SetColor(c[0], c[1], c[2], 255);
    line->SetWidth(2.0f);
    // One marker per bin, its size from the bin's count (a plot's markers share one size).
    for (std::size_t k = 0; k < x.size(); ++k) {
      vtkNew<vtkTable> point;
      fillTable(*point, s.name + " bin", {x[k]}, {y[k]});
      auto* marker = vtkPlotPoints::SafeDownCast(chart.AddPlot(vtkChart::POINTS));
      marker->SetInputData(point, 0, 1);
      marker->SetColor(c[0], c[1], c[2], 255);
      marker->SetMarkerStyle(vtkPlotPoints::CIRCLE);
      marker->SetMarkerSize(static_cast<float>(5.0 + 17.0 * std::sqrt(static_cast<double>(counts[k]) / largest)));
      marker->SetLegendVisibility(false);
    }
  }
}

PlotOutcome ReliabilityPlot::render(const fs::path& png) const {
  bool any = false;
  for (const CalibrationSeries& s : series_)
    for (const evaluation::ReliabilityBin& b : s.calibration.bins) any = any || b.count > 0;
  if (!any) return PlotOutcome{false, "nothing to plot"};
  return renderChartPng(png, width_, height_, time_limit_, [this](vtkChartXY& chart) { draw(chart); });
}

}  // namespace dingdent::experiment
