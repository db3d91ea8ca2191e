#include "dingdent/viz/profile_plot.h"

#include <vtkChartLegend.h>
#include <vtkDoubleArray.h>
#include <vtkPen.h>
#include <vtkPlotLine.h>
#include <vtkPlotPoints.h>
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
vtkPlotLine* addLine(detail::Chart& chart, const std::vector<std::pair<double, double>>& xy, const std::string& name,
                     const Rgb& color, double width, int line_type) {
  auto table = vtkSmartPointer<vtkTable>::New();
  auto x = vtkSmartPointer<vtkDoubleArray>::New();
  x->SetName(("t " + name).c_str());
  auto y = vtkSmartPointer<vtkDoubleArray>::New();
  y->SetName(name.c_str());
  for (const auto& [a, b] : xy) x->InsertNextValue(a), y->InsertNextValue(b);
  table->AddColumn(x);
  table->AddColumn(y);
  auto* line = vtkPlotLine::SafeDownCast(chart.chart->AddPlot(vtkChart::LINE));
  line->SetInputData(table, x->GetName(), y->GetName());
  const auto c = toBytes(color);
  line->SetColor(c[0], c[1], c[2], 255);
  line->SetWidth(static_cast<float>(width * chart.font_scale));
  line->GetPen()->SetLineType(line_type);
  line->SetLabel(name);
  return line;
}
}  // namespace

std::string ProfilePlot::renderPng() const {
  requireDisplay("profile plot");
  const auto& d = deformation_;
  const auto& p = profile_;
  detail::Chart chart(width_, height_);
  const double L = p.half_length > 0 ? p.half_length : 1.0;
  addLine(chart, {{-L, 0.0}, {L, 0.0}}, "reference plane (fitted around it)", {0.45, 0.45, 0.48}, 1.5, vtkPen::DASH_LINE);
  const double side = d.type == report::DeformationType::Ding ? 1.0 : -1.0;
  if (d.depth_mm > 0)
    addLine(chart, {{-L, side * d.depth_mm}, {L, side * d.depth_mm}}, "reported depth " + fixed(d.depth_mm, 2) + " mm",
            thresholdColor(), 1.5, vtkPen::DOT_LINE);
  std::vector<std::pair<double, double>> xy;
  double lo = 0.0, hi = 0.0;
  for (const auto& s : p.samples) {
    xy.emplace_back(s.t, s.height);
    lo = std::min(lo, s.height), hi = std::max(hi, s.height);
  }
  lo = std::min(lo, side * d.depth_mm), hi = std::max(hi, side * d.depth_mm);
  if (xy.size() >= 2) addLine(chart, xy, "surface height", {0.10, 0.20, 0.55}, 2.5, vtkPen::SOLID_LINE);
  chart.legend();
  chart.borders();
  chart.chart->GetLegend()->SetHorizontalAlignment(d.type == report::DeformationType::Ding ? vtkChartLegend::RIGHT
                                                                                          : vtkChartLegend::RIGHT);
  chart.chart->GetLegend()->SetVerticalAlignment(d.type == report::DeformationType::Ding ? vtkChartLegend::BOTTOM
                                                                                        : vtkChartLegend::TOP);
  chart.chart->SetTitle("#" + std::to_string(d.id) + " " + report::toString(d.type) + ": height across its width (" +
                        fixed(d.width_mm, 1) + " mm wide, depth " + fixed(d.depth_mm, 2) + " mm)");
  vtkAxis* bottom = chart.chart->GetAxis(vtkAxis::BOTTOM);
  bottom->SetTitle("position along the width direction, mm (0: the centroid)");
  bottom->SetBehavior(vtkAxis::FIXED);
  bottom->SetRange(-L, L);
  vtkAxis* left = chart.chart->GetAxis(vtkAxis::LEFT);
  left->SetTitle("height above the plane, mm");
  left->SetBehavior(vtkAxis::FIXED);
  const double pad = 0.15 * std::max(hi - lo, 0.1);
  left->SetRange(lo - pad, hi + pad);
  return detail::windowToPng(chart.view->GetRenderWindow());
}

void ProfilePlot::render(const std::filesystem::path& png) const { detail::writeBinaryFile(png, renderPng()); }

}  // namespace dingdent::viz
