#include "ply_mesh_writer.h"

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <utility>
#include <vector>

#include "dingdent/common/error.h"

namespace dingdent::io::detail {
namespace {

bool hostIsLittleEndian() {
  const std::uint16_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

// The body, written into place: sized once, each value copied at the cursor (byte-swapped on
// a big-endian host), no per-value growth of the vector. writeMesh has checked the extras'
// sizes against the vertices, so the size is exact.
class Buffer {
public:
  Buffer(bool swap, std::size_t size) : swap_(swap), bytes_(size), at_(bytes_.data()) {}
  template <typename T>
  void put(T v) {
    std::memcpy(at_, &v, sizeof(T));
    if (swap_)
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(at_[i], at_[sizeof(T) - 1 - i]);
    at_ += sizeof(T);
  }
  std::vector<unsigned char>& bytes() { return bytes_; }

private:
  bool swap_;
  std::vector<unsigned char> bytes_;
  unsigned char* at_;
};

}  // namespace

void writePlyMesh(const std::string& path, const geometry::TriangleMesh& mesh, const MeshExtras& extras) {
  const bool normals = mesh.hasVertexNormals();
  const bool colors = !extras.colors.empty();
  std::string header = "ply\nformat binary_little_endian 1.0\ncomment written by dingdent\n";
  header += "element vertex " + std::to_string(mesh.vertices.size()) + "\n";
  header += "property float x\nproperty float y\nproperty float z\n";
  if (normals) header += "property float nx\nproperty float ny\nproperty float nz\n";
  if (colors) header += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  for (const auto& s : extras.scalars) header += (s.integer ? "property int " : "property float ") + s.name + "\n";
  header += "element face " + std::to_string(mesh.triangles.size()) + "\n";
  header += "property list uchar int vertex_indices\nend_header\n";

  const std::size_t vertex_bytes = 12 + (normals ? 12 : 0) + (colors ? 3 : 0) + 4 * extras.scalars.size();
  Buffer body(!hostIsLittleEndian(), mesh.vertices.size() * vertex_bytes + mesh.triangles.size() * 13);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) body.put<float>(mesh.vertices[i][k]);
    if (normals)
      for (int k = 0; k < 3; ++k) body.put<float>(mesh.vertex_normals[i][k]);
    if (colors)
      for (int k = 0; k < 3; ++k) body.put<std::uint8_t>(extras.colors[i][k]);
    for (const auto& s : extras.scalars) {
      if (s.integer)
        body.put<std::int32_t>(static_cast<std::int32_t>(std::lround(s.values[i])));
      else
        body.put<float>(s.values[i]);
    }
  }
  for (const auto& t : mesh.triangles) {
    body.put<std::uint8_t>(3);
    for (int k = 0; k < 3; ++k) body.put<std::int32_t>(t[k]);
  }

  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw InputError(path, std::string("cannot open for writing: ") + std::strerror(errno));
  bool ok = std::fwrite(header.data(), 1, header.size(), f) == header.size();
  ok = ok && std::fwrite(body.bytes().data(), 1, body.bytes().size(), f) == body.bytes().size();
  const int err = errno;
  if (std::fclose(f) != 0) ok = false;
  if (!ok) throw InputError(path, std::string("writing failed: ") + std::strerror(err));
}

}  // namespace dingdent::io::detail
