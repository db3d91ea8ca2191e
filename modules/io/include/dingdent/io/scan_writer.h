#pragma once
// Writing clouds and meshes. Format follows the extension. Binary where the format has it.
// Throws dingdent::InputError naming the path when the file cannot be written.
#include <array>
#include <string>
#include <vector>

#include "dingdent/geometry/cloud_fwd.h"
#include "dingdent/geometry/triangle_mesh.h"

namespace dingdent::io {

// .ply (binary), .pcd (binary), .xyz (ASCII "x y z[ nx ny nz]").
void writeCloud(const std::string& path, const Cloud& cloud, bool with_normals);

// A per-vertex property written into a PLY mesh beside x y z (e.g. the analysis's s, or a
// segment label), and per-vertex colours.
struct VertexScalar {
  std::string name;            // PLY property name, e.g. "s" or "segment"
  std::vector<float> values;   // one per vertex
  bool integer = false;        // written as "property int" (values rounded), for labels; else float
};
struct MeshExtras {
  std::vector<VertexScalar> scalars;
  std::vector<std::array<unsigned char, 3>> colors;  // empty, or one RGB per vertex
};

// .ply (binary, with vertex normals when present and the extras), .obj, .stl (binary).
void writeMesh(const std::string& path, const geometry::TriangleMesh& mesh, const MeshExtras& extras = {});

}  // namespace dingdent::io
