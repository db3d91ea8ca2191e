#include "scene_props.h"

#include <vtkPolyDataMapper2D.h>
#include <vtkProperty2D.h>
#include <vtkTextProperty.h>
#include <vtkTextRenderer.h>

#include <algorithm>

namespace dingdent::viz::detail {

vtkSmartPointer<vtkLookupTable> sLookupTable(double top) {
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  lut->SetNumberOfTableValues(256);
  lut->SetTableRange(0.0, top);
  for (int i = 0; i < 256; ++i) {
    const Rgb c = rampColor(i / 255.0);
    lut->SetTableValue(i, c[0], c[1], c[2], 1.0);
  }
  lut->SetBelowRangeColor(rampColor(0)[0], rampColor(0)[1], rampColor(0)[2], 1.0);
  lut->SetAboveRangeColor(rampColor(1)[0], rampColor(1)[1], rampColor(1)[2], 1.0);
  lut->UseAboveRangeColorOn();
  lut->Build();
  return lut;
}

vtkSmartPointer<vtkBillboardTextActor3D> label(const std::string& text, const Eigen::Vector3d& at, const Rgb& fg,
                                                const Rgb& bg, double bg_opacity, int size, bool bold) {
  auto a = vtkSmartPointer<vtkBillboardTextActor3D>::New();
  a->SetInput(text.c_str());
  a->SetPosition(at.x(), at.y(), at.z());
  auto* p = a->GetTextProperty();
  p->SetFontSize(size);
  p->SetBold(bold);
  p->SetColor(fg[0], fg[1], fg[2]);
  p->SetBackgroundColor(bg[0], bg[1], bg[2]);
  p->SetBackgroundOpacity(bg_opacity);
  p->SetFrame(true);
  p->SetFrameColor(fg[0], fg[1], fg[2]);
  p->SetJustificationToCentered();
  p->SetVerticalJustificationToBottom();
  a->SetDisplayOffset(0, std::max(4, size / 3));
  return a;
}

Eigen::Vector2d textSize(vtkTextProperty* property, const std::string& text) {
  int box[4] = {0, 0, 0, 0};
  vtkTextRenderer* renderer = vtkTextRenderer::GetInstance();
  if (!renderer || !renderer->GetBoundingBox(property, text, box, 72)) {
    // No text renderer: the usual proportions of the default font.
    std::size_t longest = 0, lines = 1, run = 0;
    for (char c : text) {
      if (c == '\n') ++lines, run = 0;
      else longest = std::max(longest, ++run);
    }
    return {0.6 * property->GetFontSize() * static_cast<double>(longest), 1.25 * property->GetFontSize() * static_cast<double>(lines)};
  }
  return {static_cast<double>(box[1] - box[0] + 1), static_cast<double>(box[3] - box[2] + 1)};
}

// A filled rectangle in pixels from the viewport's bottom-left corner.
vtkSmartPointer<vtkActor2D> rectangle2D(int x, int y, int w, int h, const Rgb& color, double opacity) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->InsertNextPoint(x, y, 0);
  points->InsertNextPoint(x + w, y, 0);
  points->InsertNextPoint(x + w, y + h, 0);
  points->InsertNextPoint(x, y + h, 0);
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  const vtkIdType ids[4] = {0, 1, 2, 3};
  polys->InsertNextCell(4, ids);
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetPolys(polys);
  auto mapper = vtkSmartPointer<vtkPolyDataMapper2D>::New();
  mapper->SetInputData(poly);
  auto actor = vtkSmartPointer<vtkActor2D>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(color[0], color[1], color[2]);
  actor->GetProperty()->SetOpacity(opacity);
  return actor;
}

}  // namespace dingdent::viz::detail
