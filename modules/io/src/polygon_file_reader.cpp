// .obj and .stl through PCL's VTK-based readers, after a cheap check of our own: VTK's
// readers accept nearly anything (random bytes read as a "binary STL" give random
// triangles), so the file must first look like what its extension says.
#include <pcl/PolygonMesh.h>
#include <pcl/io/vtk_lib_io.h>

#include <exception>
#include <string_view>

#include "blob_fields.h"
#include "dingdent/common/error.h"
#include "file_checks.h"
#include "format_readers.h"
#include "polygon_faces.h"
#include "quiet_libraries.h"
#include "text_tokens.h"

namespace dingdent::io::detail {
namespace {

// OBJ must be text, and its faces must refer to vertices that exist ("f 1 2 3", "f 1/1 2/2
// 3/3", "f 1//1 ...", negative indices count back from the latest vertex).
void checkObjText(const std::string& path) {
  const std::string all = readFileBytes(path);
  if (!looksLikeText(all)) throw InputError(path, "not an OBJ file (it contains binary bytes)");
  std::int64_t vertices = 0;
  std::size_t pos = 0, line_no = 0;
  struct Ref { std::int64_t index; std::size_t line; };
  std::vector<Ref> refs;
  while (pos < all.size()) {
    std::size_t end = all.find('\n', pos);
    if (end == std::string::npos) end = all.size();
    const auto words = splitWords(std::string_view(all.data() + pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (words.empty()) continue;
    if (words[0] == "v") {
      ++vertices;
    } else if (words[0] == "f") {
      if (words.size() < 4) throw InputError(path + ":" + std::to_string(line_no), "a face needs at least 3 vertices");
      for (std::size_t k = 1; k < words.size(); ++k) {
        const std::string_view w = words[k].substr(0, words[k].find('/'));
        std::int64_t idx = 0;
        if (!parseSigned(w, idx) || idx == 0)
          throw InputError(path + ":" + std::to_string(line_no), "'" + std::string(words[k]) + "' is not a vertex reference");
        refs.push_back({idx < 0 ? vertices + 1 + idx : idx, line_no});
      }
    }
  }
  for (const auto& r : refs)
    if (r.index < 1 || r.index > vertices)
      throw InputError(path + ":" + std::to_string(r.line), "face refers to vertex " + std::to_string(r.index) +
                                                               " but the file has " + std::to_string(vertices) + " vertices");
}

// STL: binary when the size is exactly 84 + 50 n for the n in the header, ASCII when the
// file is text starting with "solid". Anything else is rejected.
void checkStl(const std::string& path, std::uintmax_t file_size) {
  const std::string head = readFileBytes(path, 84);
  if (file_size >= 84) {
    std::uint32_t n = 0;
    for (int i = 3; i >= 0; --i) n = (n << 8) | static_cast<unsigned char>(head[80 + i]);
    if (file_size == 84 + 50 * static_cast<std::uintmax_t>(n)) return;
  }
  const std::size_t start = head.find_first_not_of(" \t\r\n");
  if (start != std::string::npos && head.compare(start, 5, "solid") == 0 && looksLikeText(readFileBytes(path))) return;
  if (file_size >= 84) {
    std::uint32_t n = 0;
    for (int i = 3; i >= 0; --i) n = (n << 8) | static_cast<unsigned char>(head[80 + i]);
    throw InputError(path, "not an STL file: as binary STL its header declares " + std::to_string(n) + " triangles (" +
                               std::to_string(84 + 50 * static_cast<std::uintmax_t>(n)) + " bytes) but the file has " +
                               std::to_string(file_size) + " bytes, and it is not ASCII STL ('solid ...') either");
  }
  throw InputError(path, "not an STL file (too short for binary STL and not ASCII STL)");
}

RawScan readPolygonFile(const std::string& path, const std::string& format) {
  pcl::PolygonMesh mesh;
  try {
    QuietLibraries quiet;
    if (format == "obj")
      pcl::io::loadPolygonFileOBJ(path, mesh);
    else
      pcl::io::loadPolygonFileSTL(path, mesh);
  } catch (const std::exception& e) {
    throw InputError(path, "cannot parse " + format + ": " + e.what());
  }
  RawScan raw;
  raw.format = format;
  if (mesh.cloud.width * mesh.cloud.height == 0) return raw;  // "no finite points" follows
  pointsFromBlob(mesh.cloud, path, raw);
  raw.organized = false;
  facesFromPolygons(mesh.polygons, raw);
  return raw;
}

}  // namespace

RawScan readObj(const std::string& path, std::uintmax_t) {
  checkObjText(path);
  return readPolygonFile(path, "obj");
}

RawScan readStl(const std::string& path, std::uintmax_t file_size) {
  checkStl(path, file_size);
  return readPolygonFile(path, "stl");
}

}  // namespace dingdent::io::detail
