#pragma once
// Our own binary PLY mesh writer, so that per-vertex scalars and colours can go in.
// Internal to the io module.
#include <string>

#include "dingdent/io/scan_writer.h"

namespace dingdent::io::detail {

// vertex: float x y z [float nx ny nz] [uchar red green blue] [float <scalar>...];
// face: list uchar int vertex_indices. Little-endian. Inputs must already be checked.
void writePlyMesh(const std::string& path, const geometry::TriangleMesh& mesh, const MeshExtras& extras);

}  // namespace dingdent::io::detail
