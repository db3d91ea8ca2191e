#include "polygon_faces.h"

#include <pcl/Vertices.h>

namespace dingdent::io::detail {

void facesFromPolygons(const std::vector<pcl::Vertices>& polygons, RawScan& raw) {
  raw.has_faces = !polygons.empty();
  raw.face_sizes.clear();
  raw.face_indices.clear();
  raw.face_sizes.reserve(polygons.size());
  std::size_t total = 0;
  for (const auto& p : polygons) total += p.vertices.size();
  raw.face_indices.reserve(total);
  for (const auto& p : polygons) {
    raw.face_sizes.push_back(static_cast<std::uint32_t>(p.vertices.size()));
    for (const auto idx : p.vertices) raw.face_indices.push_back(static_cast<std::int64_t>(idx));
  }
}

}  // namespace dingdent::io::detail
