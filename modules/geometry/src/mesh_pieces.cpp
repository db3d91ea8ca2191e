#include "dingdent/geometry/mesh_pieces.h"

#include "dingdent/geometry/disjoint_sets.h"

#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace dingdent::geometry {
namespace {

std::int64_t cellKey(const Eigen::Vector3f& p, double cell_mm) {
  // 21 bits a coordinate: +-1e6 cells, far beyond a scan at a deformation's size.
  const auto axis = [&](float c) { return (static_cast<std::int64_t>(std::floor(c / cell_mm)) + (1 << 20)) & 0x1FFFFF; };
  return axis(p.x()) | (axis(p.y()) << 21) | (axis(p.z()) << 42);
}

}  // namespace

MeshPieces findMeshPieces(const TriangleMesh& mesh, std::size_t min_piece_vertices, double cell_mm) {
  const std::size_t n = mesh.vertices.size();
  DisjointSets sets(n);
  std::vector<std::uint8_t> used(n, 0);
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) used[static_cast<std::size_t>(t[k])] = 1;
    sets.unite(static_cast<std::uint32_t>(t[0]), static_cast<std::uint32_t>(t[1]));
    sets.unite(static_cast<std::uint32_t>(t[0]), static_cast<std::uint32_t>(t[2]));
  }
  std::vector<std::uint32_t> piece_size(n, 0);
  for (std::size_t v = 0; v < n; ++v)
    if (used[v]) ++piece_size[sets.find(static_cast<std::uint32_t>(v))];
  MeshPieces out;
  std::unordered_map<std::int64_t, std::size_t> loose_in_cell;
  for (std::size_t v = 0; v < n; ++v) {
    const std::uint32_t r = sets.find(static_cast<std::uint32_t>(v));
    if (used[v] && r == v) ++out.pieces;
    if (used[v] && piece_size[r] >= min_piece_vertices) continue;
    ++out.loose_vertices;
    const std::size_t in_cell = ++loose_in_cell[cellKey(mesh.vertices[v], cell_mm)];
    if (in_cell > out.densest_cell_loose) out.densest_cell_loose = in_cell;
  }
  return out;
}

}  // namespace dingdent::geometry
