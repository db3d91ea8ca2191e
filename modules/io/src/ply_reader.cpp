// .ply (points only, or a mesh) through PCL's reader, after our own header and data check
// (ply_header.cpp).
#include <pcl/PolygonMesh.h>
#include <pcl/io/ply_io.h>

#include <exception>

#include "blob_fields.h"
#include "dingdent/common/error.h"
#include "format_readers.h"
#include "ply_header.h"
#include "polygon_faces.h"
#include "dingdent/io/quiet_libraries.h"

namespace dingdent::io::detail {

RawScan readPly(const std::string& path, std::uintmax_t file_size) {
  const PlyHeader header = checkPlyFile(path, file_size);
  RawScan raw;
  raw.format = "ply";
  const std::uint64_t vertices = header.find("vertex")->count;
  if (vertices == 0) return raw;  // "no finite points" follows
  pcl::PolygonMesh mesh;
  int status = -1;
  try {
    QuietLibraries quiet;
    status = pcl::io::loadPLYFile(path, mesh);
  } catch (const std::exception& e) {
    throw InputError(path, std::string("cannot parse PLY: ") + e.what());
  }
  if (status < 0) throw InputError(path, "cannot parse PLY (PCL's reader failed with code " + std::to_string(status) + ")");
  pointsFromBlob(mesh.cloud, path, raw);
  if (raw.points.size() != vertices)
    throw InputError(path, "PLY data holds " + std::to_string(raw.points.size()) + " vertices, the header declares " +
                               std::to_string(vertices));
  // An organised PLY (PCL's range_grid extension) is still read as a list of points.
  raw.organized = false;
  const PlyElement* face = header.find("face");
  if (face && face->count > 0 && mesh.polygons.size() != face->count)
    throw InputError(path, "PLY data holds " + std::to_string(mesh.polygons.size()) + " faces, the header declares " +
                               std::to_string(face->count));
  facesFromPolygons(mesh.polygons, raw);
  return raw;
}

}  // namespace dingdent::io::detail
