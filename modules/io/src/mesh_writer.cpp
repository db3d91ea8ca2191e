// writeMesh: .ply by our own writer (ply_mesh_writer.cpp), .obj and .stl through PCL.
#include <pcl/PolygonMesh.h>
#include <pcl/io/obj_io.h>
#include <pcl/io/vtk_lib_io.h>

#include <cmath>
#include <exception>

#include "dingdent/common/error.h"
#include "dingdent/geometry/pcl_conversion.h"
#include "dingdent/io/scan_writer.h"
#include "file_checks.h"
#include "ply_mesh_writer.h"
#include "dingdent/io/quiet_libraries.h"
#include "write_support.h"

namespace dingdent::io {
namespace {

bool validPropertyName(const std::string& name) {
  if (name.empty()) return false;
  for (const char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  static const char* reserved[] = {"x", "y", "z", "nx", "ny", "nz", "red", "green", "blue"};
  for (const char* r : reserved)
    if (name == r) return false;
  return true;
}

void checkMesh(const std::string& path, const geometry::TriangleMesh& mesh, const MeshExtras& extras) {
  const std::size_t n = mesh.vertices.size();
  if (n == 0) throw InputError(path, "cannot write a mesh without vertices");
  if (!mesh.vertex_normals.empty() && mesh.vertex_normals.size() != n)
    throw InputError(path, "cannot write: " + std::to_string(mesh.vertex_normals.size()) + " vertex normals for " +
                               std::to_string(n) + " vertices");
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (mesh.triangles[t][k] < 0 || static_cast<std::size_t>(mesh.triangles[t][k]) >= n)
        throw InputError(path, "cannot write: triangle " + std::to_string(t) + " uses vertex " +
                                   std::to_string(mesh.triangles[t][k]) + " but there are only " + std::to_string(n) +
                                   " vertices");
  if (!extras.colors.empty() && extras.colors.size() != n)
    throw InputError(path, "cannot write: " + std::to_string(extras.colors.size()) + " colours for " + std::to_string(n) +
                               " vertices");
  for (std::size_t i = 0; i < extras.scalars.size(); ++i) {
    const auto& s = extras.scalars[i];
    if (!validPropertyName(s.name))
      throw InputError(path, "cannot write: '" + s.name + "' is not a usable PLY property name");
    for (std::size_t j = 0; j < i; ++j)
      if (extras.scalars[j].name == s.name) throw InputError(path, "cannot write: two vertex scalars named '" + s.name + "'");
    if (s.values.size() != n)
      throw InputError(path, "cannot write: vertex scalar '" + s.name + "' has " + std::to_string(s.values.size()) +
                                 " values for " + std::to_string(n) + " vertices");
  }
}

}  // namespace

void writeMesh(const std::string& path, const geometry::TriangleMesh& mesh, const MeshExtras& extras) {
  const std::string ext = detail::lowerExtension(path);
  if (ext != ".ply" && ext != ".obj" && ext != ".stl")
    throw InputError(path, "unknown mesh format '" + ext + "' (supported: .ply, .obj, .stl)");
  checkMesh(path, mesh, extras);
  if (ext == ".stl" && mesh.triangles.empty()) throw InputError(path, "cannot write an STL file without triangles");
  detail::checkWritable(path);
  if (ext == ".ply") {
    detail::writePlyMesh(path, mesh, extras);
    return;
  }
  // OBJ and STL cannot carry the extras; they are silently left out.
  pcl::PolygonMesh polygon_mesh;
  geometry::toPolygonMesh(mesh, polygon_mesh);
  bool ok = false;
  try {
    QuietLibraries quiet;
    if (ext == ".obj")
      ok = pcl::io::saveOBJFile(path, polygon_mesh, 9) == 0;  // 9 digits: floats round-trip exactly
    else
      ok = pcl::io::savePolygonFileSTL(path, polygon_mesh, true);
  } catch (const std::exception& e) {
    throw InputError(path, std::string("writing failed: ") + e.what());
  }
  if (!ok) throw InputError(path, "writing failed (PCL's writer reported an error)");
  if (ext == ".stl")
    detail::checkWritten(path, 0, 84 + 50 * static_cast<std::uintmax_t>(mesh.triangles.size()));
  else
    detail::checkWritten(path, 1);
}

}  // namespace dingdent::io
