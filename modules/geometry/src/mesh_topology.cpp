#include "dingdent/geometry/mesh_topology.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace dingdent::geometry {

MeshTopology analyzeTopology(const TriangleMesh& mesh) {
  MeshTopology topo;
  topo.triangles = mesh.triangles.size();
  // Directed half-edges sorted by their undirected key: counting runs gives edge use.
  struct HalfEdge {
    std::uint64_t key;
    bool forward;  // true when traversed low -> high
  };
  std::vector<HalfEdge> half_edges;
  half_edges.reserve(mesh.triangles.size() * 3);
  std::vector<char> used(mesh.vertices.size(), 0);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& f = mesh.triangles[t];
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2] || mesh.triangleArea(t) <= 0.0f) ++topo.degenerate_triangles;
    topo.area += mesh.triangleArea(t);
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = static_cast<std::uint32_t>(f[k]);
      const std::uint32_t b = static_cast<std::uint32_t>(f[(k + 1) % 3]);
      used[a] = 1;
      const std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
      half_edges.push_back({(static_cast<std::uint64_t>(lo) << 32) | hi, a < b});
    }
  }
  topo.vertices = static_cast<std::size_t>(std::count(used.begin(), used.end(), 1));
  std::sort(half_edges.begin(), half_edges.end(),
            [](const HalfEdge& x, const HalfEdge& y) { return x.key < y.key; });
  for (std::size_t i = 0; i < half_edges.size();) {
    std::size_t j = i;
    int forward = 0;
    while (j < half_edges.size() && half_edges[j].key == half_edges[i].key) {
      forward += half_edges[j].forward ? 1 : 0;
      ++j;
    }
    const std::size_t uses = j - i;
    ++topo.edges;
    if (uses == 1) ++topo.boundary_edges;
    else if (uses >= 3) ++topo.non_manifold_edges;
    else if (forward != 1) ++topo.inconsistent_edges;
    i = j;
  }
  return topo;
}

double totalArea(const TriangleMesh& mesh) {
  double area = 0.0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) area += mesh.triangleArea(t);
  return area;
}

double orientationAgreement(const TriangleMesh& mesh) {
  if (!mesh.hasVertexNormals() || mesh.triangles.empty()) return 1.0;
  std::size_t agree = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& f = mesh.triangles[t];
    const Eigen::Vector3f n = mesh.vertex_normals[f[0]] + mesh.vertex_normals[f[1]] + mesh.vertex_normals[f[2]];
    if (mesh.faceNormalScaled(t).dot(n) > 0.0f) ++agree;
  }
  return static_cast<double>(agree) / static_cast<double>(mesh.triangles.size());
}

}  // namespace dingdent::geometry
