#include "dingdent/viz/histogram_plot.h"

#include <vtkChartLegend.h>
#include <vtkColorSeries.h>
#include <vtkDoubleArray.h>
#include <vtkPen.h>
#include <vtkPlotBar.h>
#include <vtkPlotLine.h>
#include <vtkStringArray.h>
#include <vtkTable.h>

#include <cmath>
#include <cstdio>

#include "chart_support.h"
#include "dingdent/common/error.h"
#include "dingdent/common/format.h"
#include "dingdent/viz/colors.h"
#include "dingdent/viz/display.h"
#include "vtk_png.h"

namespace dingdent::viz {
namespace {
vtkSmartPointer<vtkDoubleArray> column(const char* name, vtkIdType n) {
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfValues(n);
  return a;
}
}  // namespace

std::string HistogramPlot::renderPng() const {
  requireDisplay("histogram plot");
  const auto& a = analysis_;
  const std::size_t bins = a.histogram_counts.size();
  if (bins == 0) throw InputError("histogram plot", "the run's analysis.octree entry has no histogram");
  const double lo = a.histogram_min, hi = a.histogram_max > a.histogram_min ? a.histogram_max : a.histogram_min + 1.0;
  const double width = (hi - lo) / static_cast<double>(bins);

  auto table = vtkSmartPointer<vtkTable>::New();
  auto x = column(a.metric.c_str(), static_cast<vtkIdType>(bins));
  auto below = column("below", static_cast<vtkIdType>(bins));
  auto above = column("above", static_cast<vtkIdType>(bins));
  double peak = 0.0, total = 0.0, feature = 0.0;
  for (std::size_t i = 0; i < bins; ++i) {
    const double centre = lo + (static_cast<double>(i) + 0.5) * width;
    const double c = a.histogram_counts[i];
    // Bins are numbered 1..256; bins >= the threshold's bin hold feature nodes.
    const bool is_feature = static_cast<int>(i) + 1 >= a.threshold_bin;
    x->SetValue(static_cast<vtkIdType>(i), centre);
    below->SetValue(static_cast<vtkIdType>(i), is_feature ? 0.0 : c);
    above->SetValue(static_cast<vtkIdType>(i), is_feature ? c : 0.0);
    peak = std::max(peak, c);
    total += c;
    feature += is_feature ? c : 0.0;
  }
  table->AddColumn(x);
  table->AddColumn(below);
  table->AddColumn(above);

  detail::Chart chart(width_, height_);
  auto* bar = vtkPlotBar::SafeDownCast(chart.chart->AddPlot(vtkChart::BAR));
  bar->SetInputData(table, a.metric.c_str(), "below");
  bar->SetInputArray(2, "above");
  bar->SetWidth(static_cast<float>(width * 0.92));
  auto colors = vtkSmartPointer<vtkColorSeries>::New();
  colors->ClearColors();
  const auto blue = toBytes(rampColor(0.0)), red = toBytes(thresholdColor());
  colors->AddColor(vtkColor3ub(blue[0], blue[1], blue[2]));
  colors->AddColor(vtkColor3ub(red[0], red[1], red[2]));
  bar->SetColorSeries(colors);
  auto labels = vtkSmartPointer<vtkStringArray>::New();
  labels->InsertNextValue("nodes below the threshold (" + std::to_string(static_cast<long>(total - feature)) + ")");
  labels->InsertNextValue("feature nodes (" + std::to_string(static_cast<long>(feature)) + ")");
  bar->SetLabels(labels);

  if (a.threshold_bin <= static_cast<int>(bins)) {
    auto line_table = vtkSmartPointer<vtkTable>::New();
    auto lx = column("threshold_x", 2), ly = column("threshold", 2);
    lx->SetValue(0, a.threshold);
    lx->SetValue(1, a.threshold);
    ly->SetValue(0, 0.0);
    ly->SetValue(1, peak * 1.08 + 1.0);
    line_table->AddColumn(lx);
    line_table->AddColumn(ly);
    auto* line = vtkPlotLine::SafeDownCast(chart.chart->AddPlot(vtkChart::LINE));
    line->SetInputData(line_table, "threshold_x", "threshold");
    const auto t = toBytes(thresholdColor());
    line->SetColor(t[0], t[1], t[2], 255);
    line->SetWidth(static_cast<float>(2.5 * chart.font_scale));
    line->GetPen()->SetLineType(vtkPen::DASH_LINE);
    line->SetLabel("threshold " + a.metric + " = " + fixed(a.threshold, 4) +
                   (a.threshold_method.empty() ? "" : " (" + a.threshold_method + ", bin " + std::to_string(a.threshold_bin) + ")"));
  }
  chart.legend();
  chart.borders();
  chart.chart->SetTitle("Histogram of " + a.metric + " at octree level " + std::to_string(a.level) + " (cell " +
                        fixed(a.cell_size_mm, 2) + " mm), " + std::to_string(static_cast<long>(total)) +
                        " nodes; dashed: threshold " + a.metric + " = " + fixed(a.threshold, 4) +
                        (a.threshold_method.empty() ? "" : " (" + a.threshold_method + ", bin " + std::to_string(a.threshold_bin) + ")"));
  vtkAxis* bottom = chart.chart->GetAxis(vtkAxis::BOTTOM);
  bottom->SetTitle(a.metric == "s" ? "s  (mean spread of triangle normals over parent, node and children)" : a.metric);
  bottom->SetBehavior(vtkAxis::FIXED);
  bottom->SetRange(lo, hi);
  vtkAxis* left = chart.chart->GetAxis(vtkAxis::LEFT);
  left->SetTitle(log_ ? "nodes (log scale)" : "nodes");
  left->SetBehavior(vtkAxis::FIXED);
  if (log_) {
    left->SetLogScale(true);
    left->SetRange(0.8, peak * 1.5 + 1.0);
  } else {
    left->SetRange(0.0, peak * 1.08 + 1.0);
  }
  return detail::windowToPng(chart.view->GetRenderWindow());
}

void HistogramPlot::render(const std::filesystem::path& png) const { detail::writeBinaryFile(png, renderPng()); }

}  // namespace dingdent::viz
