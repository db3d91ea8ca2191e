#include "dingdent/geometry/mesh_topology.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace dingdent::geometry {

std::vector<Eigen::Vector3f> vertexNormalSums(const TriangleMesh& mesh) {
  std::vector<Eigen::Vector3f> sum(mesh.vertices.size(), Eigen::Vector3f::Zero());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3f n = mesh.faceNormalScaled(t);
    for (int k = 0; k < 3; ++k) sum[static_cast<std::size_t>(mesh.triangles[t][k])] += n;
  }
  return sum;
}

MeshTopology analyzeTopology(const TriangleMesh& mesh) {
  MeshTopology topo;
  topo.triangles = mesh.triangles.size();
  // Directed half-edges grouped by their lower vertex (a counting sort, linear in the mesh),
  // then by the higher one within each small group: counting runs gives edge use.
  const std::size_t nv = mesh.vertices.size();
  std::vector<std::uint32_t> start(nv + 1, 0);
  std::vector<char> used(nv, 0);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& f = mesh.triangles[t];
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2] || mesh.triangleArea(t) <= 0.0f) ++topo.degenerate_triangles;
    topo.area += mesh.triangleArea(t);
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint32_t>(f[k]), b = static_cast<std::uint32_t>(f[(k + 1) % 3]);
      used[a] = 1;
      ++start[std::min(a, b) + 1];
    }
  }
  topo.vertices = static_cast<std::size_t>(std::count(used.begin(), used.end(), 1));
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  // Per half-edge: the higher vertex, shifted left by one, with the low bit set when the
  // triangle traverses it low -> high.
  std::vector<std::uint64_t> other(start[nv]);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (const Eigen::Vector3i& f : mesh.triangles)
      for (int k = 0; k < 3; ++k) {
        const auto a = static_cast<std::uint32_t>(f[k]), b = static_cast<std::uint32_t>(f[(k + 1) % 3]);
        other[fill[std::min(a, b)]++] = (static_cast<std::uint64_t>(std::max(a, b)) << 1) | (a < b ? 1u : 0u);
      }
  }
  for (std::size_t v = 0; v < nv; ++v) {
    const auto first = other.begin() + start[v], last = other.begin() + start[v + 1];
    std::sort(first, last);
    for (auto i = first; i != last;) {
      auto j = i;
      int forward = 0;
      while (j != last && (*j >> 1) == (*i >> 1)) {
        forward += static_cast<int>(*j & 1u);
        ++j;
      }
      const auto uses = static_cast<std::size_t>(j - i);
      ++topo.edges;
      if (uses == 1) ++topo.boundary_edges;
      else if (uses >= 3) ++topo.non_manifold_edges;
      else if (forward != 1) ++topo.inconsistent_edges;
      i = j;
    }
  }
  return topo;
}

double totalArea(const TriangleMesh& mesh) {
  double area = 0.0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) area += mesh.triangleArea(t);
  return area;
}

double meanEdgeLength(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) return 1.0;
  const double edge = std::sqrt(2.0 * totalArea(mesh) / static_cast<double>(mesh.triangles.size()));
  return edge > 0.0 ? edge : 1.0;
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
