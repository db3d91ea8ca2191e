#pragma once
// The mesh as report.html's 3D view carries it: small enough for a browser and for one
// offline file. A mesh over max_triangles is reduced by VTK's quadric clustering (vertex
// clustering on a grid, coarsened until it fits); positions are quantised to 16 bits over
// the bounds and the per-vertex scalar (deviation or s) to 16 bits over its range.
#include <cstdint>
#include <vector>

#include "dingdent/geometry/triangle_mesh.h"

namespace dingdent::viz {

struct DisplayMesh {
  Eigen::Vector3f min = Eigen::Vector3f::Zero(), max = Eigen::Vector3f::Zero();  // bounds of the positions
  std::vector<std::uint16_t> positions;  // x y z per vertex, 0..65535 over [min, max]
  std::vector<std::uint16_t> scalar;     // one per vertex over [scalar_min, scalar_max]; empty without one
  float scalar_min = 0.0f, scalar_max = 0.0f;
  std::vector<std::uint32_t> triangles;  // three vertex indices per triangle
  std::size_t source_triangles = 0;      // triangles of the run's mesh
  bool reduced = false;                  // clustered (source_triangles > max_triangles)

  std::size_t vertexCount() const { return positions.size() / 3; }
  std::size_t triangleCount() const { return triangles.size() / 3; }
  Eigen::Vector3f position(std::size_t v) const;  // dequantised, mm
  float scalarAt(std::size_t v) const;            // dequantised
};

class DisplayMeshBuilder {
 public:
  void setInputMesh(const geometry::TriangleMesh::ConstPtr& mesh) { mesh_ = mesh; }
  // One value per vertex of the mesh (NaN allowed, shown as the low end); empty: none.
  void setVertexScalar(const std::vector<float>& values) { scalar_ = values; }
  void setMaxTriangles(std::size_t n) { max_triangles_ = n; }
  // Throws std::invalid_argument without a mesh or with a scalar of the wrong length.
  void compute(DisplayMesh& out) const;

 private:
  geometry::TriangleMesh::ConstPtr mesh_;
  std::vector<float> scalar_;
  std::size_t max_triangles_ = 300000;
};

}  // namespace dingdent::viz
