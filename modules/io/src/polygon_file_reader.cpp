// .obj and .stl through PCL's VTK-based readers, after a cheap check of our own: VTK's
// readers accept nearly anything (random bytes read as a "binary STL" give random
// triangles), so the file must first look like what its extension says.
#include <pcl/PolygonMesh.h>
#include <pcl/io/vtk_lib_io.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <string_view>

#include "blob_fields.h"
#include "dingdent/common/error.h"
#include "dingdent/common/printable.h"
#include "file_checks.h"
#include "format_readers.h"
#include "polygon_faces.h"
#include "dingdent/io/quiet_libraries.h"
#include "scan_limits.h"
#include "text_tokens.h"

namespace dingdent::io::detail {
namespace {

// OBJ must be text, and its faces must be what VTK's reader copes with: it crashes on a
// texture or normal reference that does not exist (e.g. "f 1//1 2//1 3//1" without any "vn"
// line) and silently drops faces when some corners carry normal or texture references and
// others do not. So: every corner is "v", "v/vt", "v//vn" or "v/vt/vn", every reference is
// in range (negative ones count back from the end of the list so far), and all faces use the
// same form. And there must not be fewer normals than vertices unless the faces pair them.
void checkObjText(const std::string& path) {
  const std::string all = readFileBytes(path);
  if (!looksLikeText(all)) throw InputError(path, "not an OBJ file (it contains binary bytes)");
  std::int64_t counts[3] = {0, 0, 0};  // v, vt, vn lines
  struct Ref { std::int64_t index; int kind; std::size_t line; };
  std::vector<Ref> refs;
  int form = -1;  // bit 1: texture references, bit 2: normal references
  bool normals_follow_vertices = true;  // no face pairs vertex i with a normal other than i
  std::size_t form_line = 0;
  TextLines lines(all);
  std::string_view line;
  static const char* const kKindName[3] = {"vertex", "texture coordinate", "normal"};
  while (lines.next(line)) {
    const std::size_t line_no = lines.number();
    const auto words = splitWords(line);
    if (words.empty()) continue;
    const std::string where = path + ":" + std::to_string(line_no);
    if (words[0] == "v" || words[0] == "vn") {
      // VTK's parser garbles what it cannot read as a number ("nan", "inf", "0x10"): it
      // shifts the following values or leaves zeros, silently. So vertices and normals must
      // be finite numbers; a non-finite one cannot be dropped here, it is an error.
      if (words.size() < 4) throw InputError(where, quotedToken(words[0]) + " needs 3 numbers");
      for (std::size_t k = 1; k < words.size(); ++k) {
        double value = 0;
        if (!parseDouble(words[k], value))
          throw InputError(where, quotedToken(words[k]) + " is not a number");
        if (!std::isfinite(value))
          throw InputError(where, quotedToken(words[k]) + " is not a finite number (VTK's OBJ reader cannot read it)");
        if (k <= 3 && words[0] == "v" && std::fabs(value) > kMaxCoordinate)
          throw InputError(where, "coordinates out of range (" + std::string(words[k]) + ")");
      }
      ++counts[words[0] == "v" ? 0 : 2];
    } else if (words[0] == "vt") {
      ++counts[1];
    } else if (words[0] == "f") {
      if (words.size() < 4) throw InputError(where, "a face needs at least 3 vertices");
      for (std::size_t k = 1; k < words.size(); ++k) {
        const std::string_view w = words[k];
        std::string_view part[3];
        int parts = 0;
        std::size_t at = 0;
        while (parts < 3) {
          const std::size_t slash = w.find('/', at);
          part[parts++] = w.substr(at, slash == std::string_view::npos ? std::string_view::npos : slash - at);
          if (slash == std::string_view::npos) break;
          at = slash + 1;
          if (parts == 3) throw InputError(where, quotedToken(w) + " is not a vertex reference");
        }
        int this_form = 0;
        std::int64_t resolved[3] = {0, 0, 0};
        for (int p = 0; p < parts; ++p) {
          if (p > 0 && part[p].empty()) continue;  // "v//vn" or a trailing "/"
          std::int64_t idx = 0;
          if (!parseSigned(part[p], idx) || idx == 0)
            throw InputError(where, quotedToken(w) + " is not a vertex reference");
          this_form |= (p == 0 ? 0 : (1 << (p - 1)));
          resolved[p] = idx < 0 ? counts[p] + 1 + idx : idx;
          refs.push_back({resolved[p], p, line_no});
        }
        if ((this_form & 2) && resolved[2] != resolved[0]) normals_follow_vertices = false;
        if (form < 0) {
          form = this_form;
          form_line = line_no;
        } else if (this_form != form) {
          throw InputError(where, "faces mix corners with and without texture/normal references (unlike line " +
                                      std::to_string(form_line) + "); the OBJ reader cannot handle that");
        }
      }
    }
  }
  // When the normals are not paired with vertices by the faces (no normal references, or
  // each vertex i with normal i), VTK takes the normal list as one normal per vertex, and
  // PCL's conversion then reads past its end if the list is shorter (a heap overflow).
  if (counts[2] > 0 && counts[2] < counts[0] && normals_follow_vertices)
    throw InputError(path, "has " + std::to_string(counts[2]) + " normals ('vn') for " + std::to_string(counts[0]) +
                               " vertices, and its faces do not say which normal belongs to which vertex");
  for (const auto& r : refs)
    if (r.index < 1 || r.index > counts[r.kind])
      throw InputError(path + ":" + std::to_string(r.line), std::string("face refers to ") + kKindName[r.kind] + " " +
                                                               std::to_string(r.index) + " but the file has " +
                                                               std::to_string(counts[r.kind]));
}

// ASCII STL: every "vertex" line holds three numbers (VTK's parser would take a bad token
// for something else without saying so), and the vertices come in threes.
void checkAsciiStlVertices(const std::string& path, const std::string& all) {
  std::size_t vertices = 0;
  TextLines lines(all);
  std::string_view line;
  while (lines.next(line)) {
    const std::size_t line_no = lines.number();
    const auto words = splitWords(line);
    if (words.empty() || words[0] != "vertex") continue;
    const std::string where = path + ":" + std::to_string(line_no);
    if (words.size() != 4) throw InputError(where, "a vertex line needs 3 numbers");
    for (std::size_t k = 1; k < 4; ++k) {
      double v = 0;
      if (!parseDouble(words[k], v)) throw InputError(where, quotedToken(words[k]) + " is not a number");
    }
    ++vertices;
  }
  if (vertices % 3 != 0)
    throw InputError(path, "ASCII STL has " + std::to_string(vertices) + " vertex lines, not a multiple of 3");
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
  if (start != std::string::npos && head.compare(start, 5, "solid") == 0) {
    const std::string all = readFileBytes(path);
    // VTK decides ASCII or binary by itself (vtksys DetectFileType): 5% or more of the first
    // 256 bytes outside printable ASCII, tab, CR and LF means binary, and it then allocates the
    // triangle count found at byte 80 (gigabytes for text). Such a file is not ASCII STL here
    // either (found by fuzzing: tests/fuzz/regressions/stl/).
    const std::size_t probe = std::min<std::size_t>(all.size(), 256);
    std::size_t non_text = 0;
    for (std::size_t i = 0; i < probe; ++i) {
      const auto c = static_cast<unsigned char>(all[i]);
      if ((c < 0x20 || c > 0x7f) && c != '\n' && c != '\r' && c != '\t') ++non_text;
    }
    if (looksLikeText(all) && non_text * 20 < probe) {
      checkAsciiStlVertices(path, all);
      return;
    }
  }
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
