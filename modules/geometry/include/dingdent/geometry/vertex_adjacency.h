#pragma once
// Undirected edge neighbours of every vertex of a triangle mesh, in compressed rows (CSR),
// and which vertices lie on a boundary edge (an edge used by one triangle only). Shared by
// the smoothing (surface) and the height field of the classifier.
#include <cstdint>
#include <memory>
#include <vector>

#include "dingdent/geometry/triangle_mesh.h"

namespace dingdent::geometry {

struct VertexAdjacency {
  std::vector<std::uint32_t> start;   // vertexCount() + 1 offsets into nbr
  std::vector<std::uint32_t> nbr;     // neighbours of v: nbr[start[v] .. start[v+1]), ascending
  std::vector<std::uint8_t> boundary; // 1 when v lies on a boundary edge

  std::size_t degree(std::size_t v) const { return start[v + 1] - start[v]; }
};

// One mesh's adjacency shared between the stages that need it (the smoothing, the residual
// detector's segments, the classifier): built once per set of triangles (RunContext).
using VertexAdjacencyPtr = std::shared_ptr<const VertexAdjacency>;

// Degenerate triangles (a repeated index) never make a vertex its own neighbour. Runs in
// parallel (OpenMP); the result does not depend on the thread count.
VertexAdjacency buildVertexAdjacency(const TriangleMesh& mesh);

}  // namespace dingdent::geometry
