#pragma once
// A display level of detail: a mesh too big to turn smoothly on screen (a 10 M-triangle scan)
// clustered (VTK's quadric clustering) down to a triangle budget, for drawing only. Each display
// vertex keeps the index of the nearest full-mesh vertex, so per-vertex values (s, deviation,
// segment) colour it without being recomputed; what is measured is always the full mesh's.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dingdent/geometry/triangle_mesh.h"

namespace dingdent::viz {

struct DisplayLevel {
  bool reduced = false;                      // false: the mesh is within the budget, draw it as it is
  geometry::TriangleMesh mesh;               // when reduced: the display mesh (with vertex normals
                                             // when the full one has them)
  std::vector<std::uint32_t> source_vertex;  // when reduced: per display vertex, its full-mesh vertex
};

// Empty (reduced = false) when the mesh has at most max_triangles; otherwise at most about
// max_triangles (never more than the full mesh's), spread evenly over the surface.
DisplayLevel makeDisplayLevel(const geometry::TriangleMesh& mesh, std::size_t max_triangles);

}  // namespace dingdent::viz
