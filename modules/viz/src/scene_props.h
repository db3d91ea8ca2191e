#pragma once
// The VTK props the inspection scene is drawn with (internal to modules/viz): the colour ramp of
// s, line sets, billboard labels, 2D rectangles.
#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkBillboardTextActor3D.h>
#include <vtkCellArray.h>
#include <vtkLookupTable.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkSmartPointer.h>
#include <vtkTextProperty.h>
#include <Eigen/Core>

#include <string>
#include <vector>

#include "dingdent/viz/colors.h"
#include "dingdent/viz/run_folder.h"

namespace dingdent::viz::detail {

// The colour ramp of s from 0 to top (above it: the ramp's top colour).
vtkSmartPointer<vtkLookupTable> sLookupTable(double top);

// The deviation map's diverging ramp over [-range, range] mm (surface_colouring.cpp), its
// automatic range, and the point arrays of every colouring ("s", "deviation", "segments")
// for the drawn vertices (source: each one's full-mesh vertex; null: the same vertices).
vtkSmartPointer<vtkLookupTable> deviationLookupTable(double range);
double autoDeviationRange(const RunFolder& run);
void addColourArrays(vtkPolyData* poly, const RunFolder& run, const std::vector<std::uint32_t>* source);

// Lines between pairs of points, as one polydata.
struct LineSet {
  vtkSmartPointer<vtkPoints> points = vtkSmartPointer<vtkPoints>::New();
  vtkSmartPointer<vtkCellArray> lines = vtkSmartPointer<vtkCellArray>::New();
  void add(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const vtkIdType ia = points->InsertNextPoint(a.x(), a.y(), a.z());
    const vtkIdType ib = points->InsertNextPoint(b.x(), b.y(), b.z());
    const vtkIdType ids[2] = {ia, ib};
    lines->InsertNextCell(2, ids);
  }
  void addBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    auto corner = [&](int k) {
      return Eigen::Vector3d(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
    };
    for (int k = 0; k < 8; ++k)
      for (int bit : {1, 2, 4})
        if (!(k & bit)) add(corner(k), corner(k | bit));
  }
  void addPolyline(const std::vector<Eigen::Vector3d>& pts) {
    if (pts.size() < 2) return;
    std::vector<vtkIdType> ids;
    for (const auto& p : pts) ids.push_back(points->InsertNextPoint(p.x(), p.y(), p.z()));
    lines->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
  }
  vtkSmartPointer<vtkActor> actor(const Rgb& color, double width, double opacity = 1.0) const {
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetPoints(points);
    poly->SetLines(lines);
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputData(poly);
    auto a = vtkSmartPointer<vtkActor>::New();
    a->SetMapper(mapper);
    a->GetProperty()->SetColor(color[0], color[1], color[2]);
    a->GetProperty()->SetLineWidth(static_cast<float>(width));
    a->GetProperty()->SetOpacity(opacity);
    a->GetProperty()->LightingOff();
    return a;
  }
};

// A billboard label at `at`, centred above it.
vtkSmartPointer<vtkBillboardTextActor3D> label(const std::string& text, const Eigen::Vector3d& at, const Rgb& fg,
                                                const Rgb& bg, double bg_opacity, int size, bool bold);

// The pixel size (width, height) of this text drawn with this property.
Eigen::Vector2d textSize(vtkTextProperty* property, const std::string& text);

// A filled rectangle in pixels from the viewport's bottom-left corner.
vtkSmartPointer<vtkActor2D> rectangle2D(int x, int y, int w, int h, const Rgb& color, double opacity);

}  // namespace dingdent::viz::detail
