#pragma once
// The one grid triangulation of the tests' meshes (makeGridMesh, synthetic_panels.h's panels);
// header-only, so bench programs use it without the test library.
#include <algorithm>
#include <cstddef>

#include "dingdent/geometry/triangle_mesh.h"

namespace dingdent::test {

// The triangles of a grid of nx x ny vertices numbered row by row (vertex j nx + i at column
// i, row j): two per cell, counter-clockwise seen from +z when rows run along +y.
inline void addGridTriangles(geometry::TriangleMesh& mesh, int nx, int ny) {
  mesh.triangles.reserve(mesh.triangles.size() + 2 * static_cast<std::size_t>(std::max(0, nx - 1)) * std::max(0, ny - 1));
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const int a = j * nx + i, b = a + 1, c = a + nx, d = c + 1;
      mesh.triangles.emplace_back(a, b, d);
      mesh.triangles.emplace_back(a, d, c);
    }
}

}  // namespace dingdent::test
