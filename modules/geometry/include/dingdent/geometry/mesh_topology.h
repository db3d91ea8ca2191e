#pragma once
// Topology checks used by tests, benchmarks and the log: how closed, manifold and
// consistently oriented a mesh is.
#include "dingdent/geometry/triangle_mesh.h"

namespace dingdent::geometry {

struct MeshTopology {
  std::size_t vertices = 0;           // vertices used by at least one triangle
  std::size_t triangles = 0;
  std::size_t edges = 0;              // undirected
  std::size_t boundary_edges = 0;     // used by exactly one triangle
  std::size_t non_manifold_edges = 0; // used by three or more triangles
  std::size_t inconsistent_edges = 0; // two triangles traverse the edge in the same direction
  std::size_t degenerate_triangles = 0;  // repeated vertex index or zero area
  double area = 0.0;
  long euler_characteristic() const {
    return static_cast<long>(vertices) - static_cast<long>(edges) + static_cast<long>(triangles);
  }
};

MeshTopology analyzeTopology(const TriangleMesh& mesh);

// Sum of triangle areas (mm^2).
double totalArea(const TriangleMesh& mesh);

// The mean edge length (sqrt(2 x the mean triangle area)), 1 for an empty mesh.
double meanEdgeLength(const TriangleMesh& mesh);

// About how many vertices a disc of `diameter_mm` holds on a mesh of `mean_edge_mm` edges
// (its area over the squared edge): what "a --min-size disc's vertices" counts.
inline double verticesInDisc(double diameter_mm, double mean_edge_mm) {
  return 0.25 * 3.14159265358979323846 * diameter_mm * diameter_mm / (mean_edge_mm * mean_edge_mm);
}

// Each vertex's sum of its triangles' unnormalised face normals (faceNormalScaled: twice the
// area long), summed in float in triangle order: the area-weighted normal of the surface
// around it, on the side the winding says is outside; zero for a vertex no triangle uses.
// The one sum behind computeVertexNormalsFromFaces (pcl_conversion.h), the octree's point
// variant and the residual detector's orientation. Triangles must index existing vertices.
std::vector<Eigen::Vector3f> vertexNormalSums(const TriangleMesh& mesh);

// Fraction of triangles whose face normal agrees (positive dot product) with the mean of
// their vertices' normals; 1.0 when the mesh has no vertex normals to compare against.
double orientationAgreement(const TriangleMesh& mesh);

}  // namespace dingdent::geometry
