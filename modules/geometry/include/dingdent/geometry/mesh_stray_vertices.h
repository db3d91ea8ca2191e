#pragma once
// A mesh's stray vertices (samples a test judged off the surface: a scanner's mesh export holds
// its stray range samples as spikes, triangulated with their grid neighbours) put back on the
// surface or removed.
//
// A stray vertex joined by an edge to vertices that are not stray is moved to their mean: the
// triangulation is the scanner's and stays whole, only the sample was wrong, and its neighbours
// say where the surface is. Removing it instead leaves a hole, and on a dense noisy mesh (0.1 mm
// spacing, noise as large) the test flags a vertex in every few hundred: the holes broke the
// surface into fragments and a 1 mm dent read as pieces a millimetre wide (test c0103). A
// stray vertex with no such neighbour (no triangle, or among strays only) is removed with its
// triangles.
#include <cstddef>
#include <vector>

#include "dingdent/geometry/triangle_mesh.h"
#include "dingdent/geometry/vertex_adjacency.h"

namespace dingdent::geometry {

struct StrayVertexRepair {
  TriangleMesh mesh;
  std::size_t moved = 0, removed = 0, removed_triangles = 0;
};

// `adjacency`: the mesh's (buildVertexAdjacency); `stray`: vertex indices, ascending, each at
// most once. Vertex normals (when the mesh has them) are kept as they were; recompute them from
// the faces where that matters.
StrayVertexRepair repairStrayVertices(const TriangleMesh& mesh, const VertexAdjacency& adjacency,
                                      const std::vector<int>& stray);

struct VertexRemoval {
  TriangleMesh mesh;
  std::size_t removed_triangles = 0;
};

// The mesh without the vertices `removed` (ascending, each at most once): each takes the
// triangles that use it along; the rest keep their order, renumbered.
VertexRemoval withoutVertices(const TriangleMesh& mesh, const std::vector<int>& removed);

}  // namespace dingdent::geometry
