#include "dingdent/viz/display_mesh.h"

#include <vtkCellArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkQuadricClustering.h>
#include <vtkStaticPointLocator.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace dingdent::viz {
namespace {

vtkSmartPointer<vtkPolyData> toPolyData(const geometry::TriangleMesh& mesh) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(static_cast<vtkIdType>(mesh.vertices.size()));
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    points->SetPoint(static_cast<vtkIdType>(i), mesh.vertices[i].x(), mesh.vertices[i].y(), mesh.vertices[i].z());
  vtkNew<vtkCellArray> cells;
  cells->AllocateExact(static_cast<vtkIdType>(mesh.triangles.size()), static_cast<vtkIdType>(3 * mesh.triangles.size()));
  for (const auto& t : mesh.triangles) {
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    cells->InsertNextCell(3, ids);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetPolys(cells);
  return poly;
}

double surfaceArea(const geometry::TriangleMesh& mesh) {
  double area = 0.0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) area += mesh.triangleArea(t);
  return area;
}

// Quadric clustering with grid cells of `cell` mm over the mesh's bounds.
vtkSmartPointer<vtkPolyData> cluster(vtkPolyData* input, double cell) {
  double b[6];
  input->GetBounds(b);
  int divisions[3];
  for (int k = 0; k < 3; ++k)
    divisions[k] = std::clamp(static_cast<int>(std::ceil((b[2 * k + 1] - b[2 * k]) / cell)), 1, 1 << 15);
  vtkNew<vtkQuadricClustering> clustering;
  clustering->SetInputData(input);
  clustering->SetNumberOfDivisions(divisions);
  clustering->AutoAdjustNumberOfDivisionsOff();
  clustering->UseInputPointsOn();  // output vertices are real scan vertices: their scalar is known
  clustering->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->ShallowCopy(clustering->GetOutput());
  return out;
}

// The reduced mesh (positions in mm, triangles) and, per output vertex, the input vertex it is.
void reduce(const geometry::TriangleMesh& mesh, std::size_t max_triangles, std::vector<Eigen::Vector3f>& vertices,
            std::vector<std::uint32_t>& triangles, std::vector<std::size_t>& source_vertex) {
  vtkSmartPointer<vtkPolyData> input = toPolyData(mesh);
  // About two triangles per occupied cell: start from the cell that gives max_triangles on
  // this area and coarsen until the result fits.
  double cell = std::sqrt(2.0 * surfaceArea(mesh) / static_cast<double>(std::max<std::size_t>(max_triangles, 2)));
  cell = std::max(cell, 1e-6);
  vtkSmartPointer<vtkPolyData> out;
  for (int attempt = 0; attempt < 40; ++attempt, cell *= 1.15) {
    out = cluster(input, cell);
    if (static_cast<std::size_t>(out->GetNumberOfPolys()) <= max_triangles) break;
  }
  vtkNew<vtkStaticPointLocator> locator;
  locator->SetDataSet(input);
  locator->BuildLocator();
  const vtkIdType n = out->GetNumberOfPoints();
  vertices.resize(static_cast<std::size_t>(n));
  source_vertex.resize(static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    out->GetPoint(i, p);
    vertices[i] = Eigen::Vector3d(p[0], p[1], p[2]).cast<float>();
    source_vertex[i] = static_cast<std::size_t>(locator->FindClosestPoint(p));
  }
  triangles.clear();
  vtkCellArray* polys = out->GetPolys();
  vtkNew<vtkIdList> ids;
  for (polys->InitTraversal(); polys->GetNextCell(ids);)
    if (ids->GetNumberOfIds() == 3)
      for (int k = 0; k < 3; ++k) triangles.push_back(static_cast<std::uint32_t>(ids->GetId(k)));
}

std::uint16_t quantise(float v, float lo, float hi) {
  if (!std::isfinite(v) || hi <= lo) return 0;
  return static_cast<std::uint16_t>(std::lround(std::clamp((v - lo) / (hi - lo), 0.0f, 1.0f) * 65535.0f));
}

}  // namespace

Eigen::Vector3f DisplayMesh::position(std::size_t v) const {
  Eigen::Vector3f p;
  for (int k = 0; k < 3; ++k) p[k] = min[k] + (max[k] - min[k]) * static_cast<float>(positions[3 * v + k]) / 65535.0f;
  return p;
}

float DisplayMesh::scalarAt(std::size_t v) const {
  return scalar_min + (scalar_max - scalar_min) * static_cast<float>(scalar[v]) / 65535.0f;
}

void DisplayMeshBuilder::compute(DisplayMesh& out) const {
  if (!mesh_ || mesh_->triangles.empty()) throw std::invalid_argument("DisplayMeshBuilder: no mesh");
  if (!scalar_.empty() && scalar_.size() != mesh_->vertices.size())
    throw std::invalid_argument("DisplayMeshBuilder: the scalar has not one value per vertex");
  out = DisplayMesh();
  out.source_triangles = mesh_->triangles.size();
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::size_t> source_vertex;
  if (mesh_->triangles.size() > max_triangles_) {
    reduce(*mesh_, max_triangles_, vertices, out.triangles, source_vertex);
    out.reduced = true;
  } else {
    vertices = mesh_->vertices;
    source_vertex.resize(vertices.size());
    for (std::size_t i = 0; i < vertices.size(); ++i) source_vertex[i] = i;
    out.triangles.reserve(3 * mesh_->triangles.size());
    for (const auto& t : mesh_->triangles)
      for (int k = 0; k < 3; ++k) out.triangles.push_back(static_cast<std::uint32_t>(t[k]));
  }
  out.min = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  out.max = Eigen::Vector3f::Constant(std::numeric_limits<float>::lowest());
  for (const auto& v : vertices) out.min = out.min.cwiseMin(v), out.max = out.max.cwiseMax(v);
  out.positions.resize(3 * vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) out.positions[3 * i + k] = quantise(vertices[i][k], out.min[k], out.max[k]);
  if (scalar_.empty()) return;
  out.scalar_min = std::numeric_limits<float>::max();
  out.scalar_max = std::numeric_limits<float>::lowest();
  for (std::size_t i : source_vertex)
    if (std::isfinite(scalar_[i])) out.scalar_min = std::min(out.scalar_min, scalar_[i]), out.scalar_max = std::max(out.scalar_max, scalar_[i]);
  if (out.scalar_min > out.scalar_max) out.scalar_min = out.scalar_max = 0.0f;
  out.scalar.resize(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i)
    out.scalar[i] = quantise(scalar_[source_vertex[i]], out.scalar_min, out.scalar_max);
}

}  // namespace dingdent::viz
