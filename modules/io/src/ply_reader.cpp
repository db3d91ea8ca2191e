// .ply (points only, or a mesh) through PCL's reader, after our own header and data check
// (ply_header.cpp).
#include <pcl/PolygonMesh.h>
#include <pcl/io/ply_io.h>

#include <cstring>
#include <exception>
#include <fstream>

#include "blob_fields.h"
#include "dingdent/common/error.h"
#include "format_readers.h"
#include "ply_header.h"
#include "polygon_faces.h"
#include "dingdent/io/quiet_libraries.h"

namespace dingdent::io::detail {
namespace {

std::uint8_t pclType(const PlyProperty& p) {
  if (!p.value_integer) return p.value_size == 8 ? pcl::PCLPointField::FLOAT64 : pcl::PCLPointField::FLOAT32;
  switch (p.value_size) {
    case 1: return p.value_signed ? pcl::PCLPointField::INT8 : pcl::PCLPointField::UINT8;
    case 2: return p.value_signed ? pcl::PCLPointField::INT16 : pcl::PCLPointField::UINT16;
    default: return p.value_signed ? pcl::PCLPointField::INT32 : pcl::PCLPointField::UINT32;
  }
}

bool hostIsLittleEndian() {
  const std::uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

// A binary little-endian PLY of points alone (its vertex element first, of scalar properties;
// no faces), what a scanner and PCL's writer write: the vertex records go into the blob as
// they are, in one read, the fields named and typed as PCL's reader names and types them.
// Why not PCL's reader here: it parses value by value through an istream, about 1 s for 10 M
// points (and 2 s for 20 M), as long as the whole outlier filter on them. checkPlyFile has
// already walked the data, so the sizes hold. False (nothing read) for any other layout.
bool readPointRecords(const std::string& path, const PlyHeader& header, pcl::PCLPointCloud2& blob) {
  if (header.format != "binary_little_endian" || !hostIsLittleEndian() || header.elements.empty()) return false;
  const PlyElement& vertex = header.elements.front();
  if (vertex.name != "vertex" || vertex.count > 0xffffffffu) return false;
  // PCL's writer adds its "camera" element (the sensor pose), which its reader does not put
  // into the mesh either.
  for (std::size_t e = 1; e < header.elements.size(); ++e)
    if (header.elements[e].count > 0 && header.elements[e].name != "camera") return false;
  std::uint32_t offset = 0;
  for (const PlyProperty& p : vertex.properties) {
    if (p.is_list) return false;
    pcl::PCLPointField field;
    field.name = p.name;
    field.offset = offset;
    field.datatype = pclType(p);
    field.count = 1;
    blob.fields.push_back(field);
    offset += static_cast<std::uint32_t>(p.value_size);
  }
  blob.point_step = offset;
  blob.width = static_cast<std::uint32_t>(vertex.count);
  blob.height = 1;
  blob.row_step = blob.point_step * blob.width;
  blob.is_bigendian = 0;
  blob.is_dense = false;
  blob.data.resize(static_cast<std::size_t>(vertex.count) * offset);
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(header.data_offset));
  in.read(reinterpret_cast<char*>(blob.data.data()), static_cast<std::streamsize>(blob.data.size()));
  if (!in || static_cast<std::size_t>(in.gcount()) != blob.data.size())
    throw InputError(path, "cannot read the PLY's vertex data");
  return true;
}

}  // namespace

RawScan readPly(const std::string& path, std::uintmax_t file_size) {
  const PlyHeader header = checkPlyFile(path, file_size);
  RawScan raw;
  raw.format = "ply";
  const std::uint64_t vertices = header.find("vertex")->count;
  if (vertices == 0) return raw;  // "no finite points" follows
  pcl::PolygonMesh mesh;
  if (readPointRecords(path, header, mesh.cloud)) {
    pointsFromBlob(mesh.cloud, path, raw);
    raw.organized = false;
    return raw;
  }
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
