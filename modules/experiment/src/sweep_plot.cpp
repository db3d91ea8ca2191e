#include "dingdent/experiment/sweep_plot.h"

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <map>

#include "chart_png.h"
#include "dingdent/experiment/result_table.h"

namespace dingdent::experiment {
namespace fs = std::filesystem;

std::vector<PlotSeries> plotSeries(const ExperimentResult& result) {
  const ExperimentSpec& spec = result.spec;
  const RunPlan& plan = result.plan;
  bool by_point = false;
  if (spec.sweeps.size() == 1 && spec.sweeps[0].axes.size() == 1) {
    by_point = true;
    for (const SweepPoint& p : plan.points)
      if (!p.sweep.empty() && !p.x) return {};
  } else if (spec.sweeps.empty()) {
    for (const ScanSetSpec& s : spec.scan_sets)
      if (!s.x) return {};
  } else {
    return {};
  }
  std::map<std::string, std::map<double, std::pair<double, double>>> points;
  std::vector<std::string> order;
  for (const SummaryRow& r : summarize(result)) {
    if (by_point && r.point == "base") continue;
    if (!r.x) continue;
    const std::string name = by_point && spec.scan_sets.size() > 1 ? r.chain + " / " + r.scan_set : r.chain;
    if (!points.count(name)) order.push_back(name);
    points[name][*r.x] = {r.metrics.recall(), r.metrics.precision()};
  }
  std::vector<PlotSeries> series;
  for (const std::string& name : order) {
    PlotSeries s;
    s.name = name;
    for (const auto& [x, rp] : points[name]) s.x.push_back(x), s.recall.push_back(rp.first), s.precision.push_back(rp.second);
    if (s.x.size() >= 2) series.push_back(s);
  }
  return series;
}

std::string plotXLabel(const ExperimentResult& result) {
  if (!result.spec.plot_x_label.empty()) return result.spec.plot_x_label;
  if (result.spec.sweeps.size() == 1 && result.spec.sweeps[0].axes.size() == 1) {
    const SweepAxis& a = result.spec.sweeps[0].axes[0];
    return a.offset_from.empty() ? a.parameter : a.parameter + " (offset from the base run's value)";
  }
  return "scan set x";
}

void SweepPlot::draw(vtkChartXY& chart) const {
  chart.SetTitle(title_);
  chart.GetTitleProperties()->SetFontSize(16);
  chart.GetAxis(vtkAxis::BOTTOM)->SetTitle(x_label_);
  chart.GetAxis(vtkAxis::LEFT)->SetTitle("recall (solid), precision (dashed)");
  chart.GetAxis(vtkAxis::LEFT)->SetBehavior(vtkAxis::FIXED);
  chart.GetAxis(vtkAxis::LEFT)->SetRange(0.0, 1.05);
  chart.SetShowLegend(true);
  static const unsigned char colors[][3] = {{31, 119, 180}, {214, 39, 40}, {44, 160, 44}, {148, 103, 189},
                                            {255, 127, 14}, {23, 190, 207}, {140, 86, 75}, {127, 127, 127}};
  for (std::size_t i = 0; i < series_.size(); ++i) {
    const PlotSeries& s = series_[i];
    vtkNew<vtkTable> table;
    vtkNew<vtkDoubleArray> x, recall, precision;
    x->SetName("x");
    recall->SetName((s.name + " recall").c_str());
    precision->SetName((s.name + " precision").c_str());
    table->AddColumn(x);
    table->AddColumn(recall);
    table->AddColumn(precision);
    table->SetNumberOfRows(static_cast<vtkIdType>(s.x.size()));
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      table->SetValue(static_cast<vtkIdType>(k), 0, s.x[k]);
      table->SetValue(static_cast<vtkIdType>(k), 1, s.recall[k]);
      table->SetValue(static_cast<vtkIdType>(k), 2, s.precision[k]);
    }
    const unsigned char* c = colors[i % 8];
    for (int column = 1; column <= 2; ++column) {
      vtkPlot* line = chart.AddPlot(vtkChart::LINE);
      line->SetInputData(table, 0, column);
      line->SetColor(c[0], c[1], c[2], 255);
      line->SetWidth(2.5f);
      if (column == 2) line->GetPen()->SetLineType(vtkPen::DASH_LINE);
    }
  }
}

PlotOutcome SweepPlot::render(const fs::path& png) const {
  if (series_.empty()) return PlotOutcome{false, "nothing to plot"};
  return renderChartPng(png, width_, height_, time_limit_, [this](vtkChartXY& chart) { draw(chart); });
}

}  // namespace dingdent::experiment
