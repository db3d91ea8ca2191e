#include "dingdent/geometry/vertex_adjacency.h"

#include <algorithm>
#include <cstddef>

namespace dingdent::geometry {

// Each triangle gives each of its corners its two other corners; a vertex's list then holds
// every edge neighbour twice for an interior edge and once for a boundary edge. Sorting each
// short list gives both the neighbours and the border, without a global sort.
VertexAdjacency buildVertexAdjacency(const TriangleMesh& mesh) {
  const std::size_t n = mesh.vertices.size();
  std::vector<std::uint32_t> raw_start(n + 1, 0);
  for (const auto& f : mesh.triangles)
    for (int k = 0; k < 3; ++k) raw_start[static_cast<std::size_t>(f[k]) + 1] += 2;
  for (std::size_t v = 0; v < n; ++v) raw_start[v + 1] += raw_start[v];
  std::vector<std::uint32_t> raw(raw_start[n]);
  {
    std::vector<std::uint32_t> fill(raw_start.begin(), raw_start.end() - 1);
    for (const auto& f : mesh.triangles)
      for (int k = 0; k < 3; ++k) {
        const auto v = static_cast<std::size_t>(f[k]);
        raw[fill[v]++] = static_cast<std::uint32_t>(f[(k + 1) % 3]);
        raw[fill[v]++] = static_cast<std::uint32_t>(f[(k + 2) % 3]);
      }
  }
  VertexAdjacency adj;
  adj.boundary.assign(n, 0);
  std::vector<std::uint32_t> unique_count(n, 0);
  const auto count = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static, 4096)
  for (std::ptrdiff_t iv = 0; iv < count; ++iv) {
    const auto v = static_cast<std::uint32_t>(iv);
    auto* b = raw.data() + raw_start[v];
    auto* e = raw.data() + raw_start[v + 1];
    std::sort(b, e);
    std::uint32_t unique = 0;
    for (auto* it = b; it != e;) {
      auto* run = it;
      while (run != e && *run == *it) ++run;
      if (*it != v) {
        b[unique++] = *it;
        if (run - it == 1) adj.boundary[v] = 1;
      }
      it = run;
    }
    unique_count[v] = unique;
  }
  adj.start.assign(n + 1, 0);
  for (std::size_t v = 0; v < n; ++v) adj.start[v + 1] = adj.start[v] + unique_count[v];
  adj.nbr.resize(adj.start[n]);
#pragma omp parallel for schedule(static, 8192)
  for (std::ptrdiff_t iv = 0; iv < count; ++iv) {
    const auto v = static_cast<std::size_t>(iv);
    std::copy(raw.begin() + raw_start[v], raw.begin() + raw_start[v] + unique_count[v], adj.nbr.begin() + adj.start[v]);
  }
  return adj;
}

}  // namespace dingdent::geometry
