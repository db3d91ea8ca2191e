#pragma once
// Shared set-up of VTK charts (internal).
#include <vtkAxis.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkRenderWindow.h>
#include <vtkRect.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <string>

namespace dingdent::viz::detail {

struct Chart {
  vtkSmartPointer<vtkContextView> view = vtkSmartPointer<vtkContextView>::New();
  vtkSmartPointer<vtkChartXY> chart = vtkSmartPointer<vtkChartXY>::New();
  double font_scale = 1.0;

  Chart(int width, int height) {
    font_scale = std::max(0.8, height / 500.0);
    view->GetRenderWindow()->SetOffScreenRendering(1);
    view->GetRenderWindow()->SetSize(width, height);
    view->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
    view->GetScene()->AddItem(chart);
    // A margin round the chart so large tick labels and axis titles are not cut at the edges.
    const float m = static_cast<float>(std::max(12.0, 0.03 * height));
    chart->SetAutoSize(false);
    chart->SetSize(vtkRectf(m, m, static_cast<float>(width) - 2 * m, static_cast<float>(height) - 2 * m));
    chart->GetTitleProperties()->SetFontSize(font(16));
    chart->GetTitleProperties()->SetBold(true);
    chart->GetTitleProperties()->SetColor(0.05, 0.05, 0.08);
    for (int a : {vtkAxis::LEFT, vtkAxis::BOTTOM}) {
      vtkAxis* axis = chart->GetAxis(a);
      axis->GetTitleProperties()->SetFontSize(font(14));
      axis->GetTitleProperties()->SetColor(0.1, 0.1, 0.12);
      axis->GetTitleProperties()->SetBold(false);
      axis->GetLabelProperties()->SetFontSize(font(12));
      axis->GetLabelProperties()->SetJustificationToRight();
      axis->GetLabelProperties()->SetColor(0.1, 0.1, 0.12);
      axis->GetGridPen()->SetColorF(0.88, 0.88, 0.9);
    }
  }
  int font(int base) const { return static_cast<int>(base * font_scale + 0.5); }
  // Room for the tick labels and axis titles (VTK's automatic layout cuts large labels).
  void borders() { chart->SetBorders(font(70), font(62), font(24), font(40)); }
  void legend() {
    chart->SetShowLegend(true);
    chart->GetLegend()->SetLabelSize(font(13));
  }
};

}  // namespace dingdent::viz::detail
