#include "dingdent/viz/display_level.h"

#include <vtkCellArray.h>
#include <vtkIdList.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkQuadricClustering.h>
#include <vtkSmartPointer.h>
#include <vtkStaticPointLocator.h>

#include <algorithm>
#include <cmath>

namespace dingdent::viz {

DisplayLevel makeDisplayLevel(const geometry::TriangleMesh& mesh, std::size_t max_triangles) {
  DisplayLevel level;
  if (mesh.triangles.size() <= max_triangles || max_triangles == 0) return level;
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(static_cast<vtkIdType>(mesh.vertices.size()));
  Eigen::Vector3f lo = mesh.vertices.front(), hi = lo;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const auto& v = mesh.vertices[i];
    points->SetPoint(static_cast<vtkIdType>(i), v.x(), v.y(), v.z());
    lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  }
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  polys->AllocateExact(static_cast<vtkIdType>(mesh.triangles.size()), 3 * static_cast<vtkIdType>(mesh.triangles.size()));
  double area = 0.0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const vtkIdType ids[3] = {tri[0], tri[1], tri[2]};
    polys->InsertNextCell(3, ids);
    area += 0.5 * mesh.faceNormalScaled(t).cast<double>().norm();
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetPolys(polys);
  // A surface of area A clustered into cubes of edge c keeps about 2 A / c^2 triangles: the
  // cube edge that meets the budget, with a margin for the cubes a curved panel cuts twice.
  const double cell = std::sqrt(2.4 * std::max(area, 1e-9) / static_cast<double>(max_triangles));
  auto clustering = vtkSmartPointer<vtkQuadricClustering>::New();
  clustering->SetInputData(poly);
  int divisions[3];
  for (int k = 0; k < 3; ++k) divisions[k] = std::clamp(static_cast<int>(std::ceil((hi[k] - lo[k]) / cell)), 1, 1 << 14);
  clustering->SetNumberOfDivisions(divisions);
  clustering->AutoAdjustNumberOfDivisionsOff();
  clustering->UseInputPointsOn();  // display vertices are scan vertices: values map exactly
  clustering->Update();
  vtkPolyData* out = clustering->GetOutput();

  auto locator = vtkSmartPointer<vtkStaticPointLocator>::New();
  locator->SetDataSet(poly);
  locator->BuildLocator();
  const vtkIdType n = out->GetNumberOfPoints();
  level.mesh.vertices.resize(static_cast<std::size_t>(n));
  level.source_vertex.resize(static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    out->GetPoint(i, p);
    const vtkIdType src = locator->FindClosestPoint(p);
    level.source_vertex[static_cast<std::size_t>(i)] = static_cast<std::uint32_t>(std::max<vtkIdType>(0, src));
    level.mesh.vertices[static_cast<std::size_t>(i)] = Eigen::Vector3f(static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2]));
  }
  if (mesh.hasVertexNormals()) {
    level.mesh.vertex_normals.resize(static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < level.source_vertex.size(); ++i) level.mesh.vertex_normals[i] = mesh.vertex_normals[level.source_vertex[i]];
  }
  auto ids = vtkSmartPointer<vtkIdList>::New();
  vtkCellArray* cells = out->GetPolys();
  cells->InitTraversal();
  while (cells->GetNextCell(ids))
    if (ids->GetNumberOfIds() == 3)
      level.mesh.triangles.emplace_back(static_cast<int>(ids->GetId(0)), static_cast<int>(ids->GetId(1)), static_cast<int>(ids->GetId(2)));
  level.reduced = true;
  return level;
}

}  // namespace dingdent::viz
