#include "dingdent/geometry/mesh_stray_vertices.h"

#include <cstdint>

namespace dingdent::geometry {

VertexRemoval withoutVertices(const TriangleMesh& mesh, const std::vector<int>& removed) {
  constexpr int kGone = -1;
  const bool normals = mesh.hasVertexNormals();
  std::vector<int> new_index(mesh.vertices.size(), kGone);
  VertexRemoval out;
  out.mesh.vertices.reserve(mesh.vertices.size());
  std::size_t next = 0;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (next < removed.size() && static_cast<std::size_t>(removed[next]) == v) {
      ++next;
      continue;
    }
    new_index[v] = static_cast<int>(out.mesh.vertices.size());
    out.mesh.vertices.push_back(mesh.vertices[v]);
    if (normals) out.mesh.vertex_normals.push_back(mesh.vertex_normals[v]);
  }
  out.mesh.triangles.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3i renumbered(new_index[static_cast<std::size_t>(t[0])], new_index[static_cast<std::size_t>(t[1])],
                                     new_index[static_cast<std::size_t>(t[2])]);
    if (renumbered.minCoeff() == kGone) {
      ++out.removed_triangles;
      continue;
    }
    out.mesh.triangles.push_back(renumbered);
  }
  return out;
}

StrayVertexRepair repairStrayVertices(const TriangleMesh& mesh, const VertexAdjacency& adjacency,
                                      const std::vector<int>& stray) {
  StrayVertexRepair out;
  if (stray.empty()) {
    out.mesh = mesh;
    return out;
  }
  std::vector<char> is_stray(mesh.vertices.size(), 0);
  for (int v : stray) is_stray[static_cast<std::size_t>(v)] = 1;
  TriangleMesh moved = mesh;
  std::vector<int> unplaced;
  for (int v : stray) {
    const auto at = static_cast<std::size_t>(v);
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    int count = 0;
    for (std::uint32_t k = adjacency.start[at]; k < adjacency.start[at + 1]; ++k) {
      const std::uint32_t n = adjacency.nbr[k];
      if (is_stray[n]) continue;
      sum += mesh.vertices[n];
      ++count;
    }
    if (count == 0) {
      unplaced.push_back(v);
      continue;
    }
    moved.vertices[at] = sum / static_cast<float>(count);
    ++out.moved;
  }
  VertexRemoval removal = withoutVertices(moved, unplaced);
  out.mesh = std::move(removal.mesh);
  out.removed = unplaced.size();
  out.removed_triangles = removal.removed_triangles;
  return out;
}

}  // namespace dingdent::geometry
