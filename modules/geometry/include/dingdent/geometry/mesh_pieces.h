#pragma once
// Where a mesh's triangles leave its vertices in pieces. A scanner's mesh export triangulates
// only where neighbouring samples are all present, so in a patch it sampled sparsely (dark
// paint, a glancing angle) most triangles are missing: what is left is a lace of single
// triangles and small fans among vertices no triangle uses. A deformation there is measured
// on fragments (the corpus's c0016: a 0.36 mm dent read as pieces 1.6 mm wide), while the same
// vertices meshed again hold it whole. The run reads this to decide whether a given mesh is
// kept (pipeline/scan_run.cpp, docs/design.md "A mesh input in pieces").
#include <cstddef>

#include "dingdent/geometry/triangle_mesh.h"

namespace dingdent::geometry {

struct MeshPieces {
  std::size_t pieces = 0;              // connected pieces of triangles (sharing vertices)
  std::size_t loose_vertices = 0;      // on no triangle, or in a piece of fewer than min_piece_vertices
  std::size_t densest_cell_loose = 0;  // the most loose vertices in one cube of the grid
};

// Pieces are connected through shared vertices. A vertex is loose when no triangle uses it or
// its piece has fewer than `min_piece_vertices` vertices. Loose vertices are counted per cube
// of `cell_mm` (a grid anchored at the origin). Triangles must index existing vertices.
MeshPieces findMeshPieces(const TriangleMesh& mesh, std::size_t min_piece_vertices, double cell_mm);

}  // namespace dingdent::geometry
