#include "scan_validation.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <sstream>

#include "dingdent/common/error.h"
#include "scan_limits.h"

namespace dingdent::io::detail {
namespace {

bool finite(const Eigen::Vector3f& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

// A normal that cannot be used: non-finite, or (near) zero length.
bool badNormal(const Eigen::Vector3f& n) { return !finite(n) || n.squaredNorm() < 1e-12f; }

std::string describe(const Eigen::Vector3f& p) {
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

// Gives each vertex whose normal is unusable the area-weighted mean of the normals of the
// faces around it (faces with an index out of range or a non-finite corner are skipped here;
// the range check comes later). A vertex without usable faces keeps its bad normal.
void repairNormalsFromFaces(RawScan& raw, const std::vector<char>& keep) {
  const std::size_t n = raw.points.size();
  std::vector<char> needs(n, 0);
  for (std::size_t i = 0; i < n; ++i) needs[i] = keep[i] && badNormal(raw.normals[i]);
  std::vector<Eigen::Vector3f> sum(n, Eigen::Vector3f::Zero());
  std::size_t at = 0;
  for (const std::uint32_t corners : raw.face_sizes) {
    const std::int64_t* idx = raw.face_indices.data() + at;
    at += corners;
    bool usable = corners >= 3;
    bool touches = false;
    for (std::size_t k = 0; k < corners && usable; ++k) {
      usable = idx[k] >= 0 && static_cast<std::uint64_t>(idx[k]) < n && keep[static_cast<std::size_t>(idx[k])];
      touches = touches || (usable && needs[static_cast<std::size_t>(idx[k])]);
    }
    if (!usable || !touches) continue;
    for (std::size_t k = 2; k < corners; ++k) {
      const Eigen::Vector3f& a = raw.points[idx[0]];
      const Eigen::Vector3f face = (raw.points[idx[k - 1]] - a).cross(raw.points[idx[k]] - a);  // 2 x area
      for (const std::int64_t v : {idx[0], idx[k - 1], idx[k]})
        if (needs[static_cast<std::size_t>(v)]) sum[static_cast<std::size_t>(v)] += face;
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (needs[i] && finite(sum[i]) && sum[i].squaredNorm() > 0.0f) raw.normals[i] = sum[i].normalized();
}

// 1. Points: non-finite ones are dropped (keep: 0), absurd ones reject the file. Returns the
// number kept.
std::size_t keepFinitePoints(const std::string& path, const RawScan& raw, std::vector<char>& keep) {
  const std::size_t n = raw.points.size();
  keep.assign(n, 1);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& p = raw.points[i];
    if (!finite(p)) {
      keep[i] = 0;
      continue;
    }
    if (std::fabs(p.x()) > kMaxCoordinate || std::fabs(p.y()) > kMaxCoordinate || std::fabs(p.z()) > kMaxCoordinate)
      throw InputError(path, "coordinates out of range: point " + std::to_string(i) + " is " + describe(p) +
                                 " (more than 1e15 in magnitude)");
    ++kept;
  }
  return kept;
}

// 2. Normals policy. A file's normals are all-or-nothing for the scan. When only a few of
//    the kept points (at most 1 in 100) have an unusable normal (non-finite or zero), the
//    scan keeps its normals: in a mesh, such a vertex gets the area-weighted normal of its
//    faces; a point without faces to take one from is dropped like a non-finite one
//    (counted in dropped_nonfinite). When more are bad, the normals are not trusted at
//    all: has_normals is false and every point is kept (with a zero normal). Returns
//    has_normals; updates keep and kept.
bool applyNormalsPolicy(RawScan& raw, std::vector<char>& keep, std::size_t& kept) {
  const std::size_t n = raw.points.size();
  bool has_normals = !raw.normals.empty() && raw.normals.size() == n;
  if (!has_normals) return false;
  std::size_t bad = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (keep[i] && badNormal(raw.normals[i])) ++bad;
  if (bad > 0 && bad * 100 <= kept) {
    if (raw.has_faces) repairNormalsFromFaces(raw, keep);
    for (std::size_t i = 0; i < n; ++i)
      if (keep[i] && badNormal(raw.normals[i])) {
        keep[i] = 0;
        --kept;
      }
  } else if (bad > 0) {
    has_normals = false;
  }
  return has_normals;
}

// 3. Faces: range check against the file's vertex list, then fan triangulation remapped past
//    the dropped points. Faces on a dropped point, with fewer than 3 corners, and degenerate
//    triangles are counted in dropped_faces.
std::vector<Eigen::Vector3i> triangulateFaces(const std::string& path, const RawScan& raw, const std::vector<char>& keep,
                                              std::size_t& dropped_faces) {
  const std::size_t n = raw.points.size();
  std::vector<std::int64_t> remap(n, -1);
  {
    std::int64_t next = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (keep[i]) remap[i] = next++;
  }
  std::vector<Eigen::Vector3i> triangles;
  triangles.reserve(raw.face_sizes.size());
  std::size_t at = 0;
  for (std::size_t f = 0; f < raw.face_sizes.size(); ++f) {
    const std::size_t corners = raw.face_sizes[f];
    const std::int64_t* idx = raw.face_indices.data() + at;
    at += corners;
    bool uses_dropped = false;
    for (std::size_t k = 0; k < corners; ++k) {
      if (idx[k] < 0 || static_cast<std::uint64_t>(idx[k]) >= n)
        throw InputError(path, "face " + std::to_string(f) + " uses vertex " + std::to_string(idx[k]) +
                                   " but there are only " + std::to_string(n) + " vertices");
      if (!keep[static_cast<std::size_t>(idx[k])]) uses_dropped = true;
    }
    if (uses_dropped || corners < 3) {
      ++dropped_faces;
      continue;
    }
    // Fan triangulation; a triangle with a repeated vertex is degenerate and dropped.
    for (std::size_t k = 2; k < corners; ++k) {
      const Eigen::Vector3i t(static_cast<int>(remap[idx[0]]), static_cast<int>(remap[idx[k - 1]]),
                              static_cast<int>(remap[idx[k]]));
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
        ++dropped_faces;
        continue;
      }
      triangles.push_back(t);
    }
  }
  return triangles;
}

// 4. The cloud: the kept points scaled by s (unorganised, finite only), their normals when
//    the scan has them (zero otherwise).
std::shared_ptr<Cloud> buildCloud(const RawScan& raw, const std::vector<char>& keep, std::size_t kept, bool has_normals,
                                  double s) {
  auto cloud = std::make_shared<Cloud>();
  cloud->resize(kept);
  std::size_t j = 0;
  for (std::size_t i = 0; i < raw.points.size(); ++i) {
    if (!keep[i]) continue;
    auto& p = (*cloud)[j++];
    p.x = static_cast<float>(raw.points[i].x() * s);
    p.y = static_cast<float>(raw.points[i].y() * s);
    p.z = static_cast<float>(raw.points[i].z() * s);
    const Eigen::Vector3f nn = has_normals ? raw.normals[i] : Eigen::Vector3f::Zero();
    p.normal_x = nn.x(); p.normal_y = nn.y(); p.normal_z = nn.z();
    p.curvature = 0.0f;
  }
  cloud->width = static_cast<std::uint32_t>(kept);
  cloud->height = 1;
  cloud->is_dense = true;
  return cloud;
}

// 4. The mesh: the cloud's points (and normals) as its vertices, with the triangles.
std::shared_ptr<geometry::TriangleMesh> buildMesh(const Cloud& cloud, bool has_normals,
                                                  std::vector<Eigen::Vector3i> triangles) {
  auto mesh = std::make_shared<geometry::TriangleMesh>();
  mesh->vertices.reserve(cloud.size());
  for (const auto& p : cloud) mesh->vertices.emplace_back(p.x, p.y, p.z);
  if (has_normals) {
    mesh->vertex_normals.reserve(cloud.size());
    for (const auto& p : cloud) mesh->vertex_normals.emplace_back(p.normal_x, p.normal_y, p.normal_z);
  }
  mesh->triangles = std::move(triangles);
  return mesh;
}

}  // namespace

Scan finalizeScan(const std::string& path, RawScan raw, const ScanReadOptions& options) {
  if (!std::isfinite(options.unit_scale) || options.unit_scale <= 0.0)
    throw InputError(path, "unit scale must be a positive number, got " + std::to_string(options.unit_scale));
  Scan scan;
  scan.path = path;
  scan.format = raw.format;
  scan.organized = raw.organized;
  const std::size_t n = raw.points.size();
  scan.source_width = raw.width ? raw.width : static_cast<std::uint32_t>(n);
  scan.source_height = raw.height ? raw.height : 1;

  std::vector<char> keep;
  std::size_t kept = keepFinitePoints(path, raw, keep);
  const bool has_normals = applyNormalsPolicy(raw, keep, kept);
  scan.has_normals = has_normals;
  scan.dropped_nonfinite = n - kept;
  if (kept == 0) {
    if (n == 0) throw InputError(path, "no finite points (the file holds no points)");
    throw InputError(path, "no finite points (all " + std::to_string(n) + " points have NaN or infinite coordinates)");
  }
  std::vector<Eigen::Vector3i> triangles;
  if (raw.has_faces) triangles = triangulateFaces(path, raw, keep, scan.dropped_faces);

  const double s = options.unit_scale;
  const auto cloud = buildCloud(raw, keep, kept, has_normals, s);
  scan.cloud = cloud;
  if (raw.has_faces) scan.mesh = buildMesh(*cloud, has_normals, std::move(triangles));
  if (raw.viewpoint) scan.viewpoint = Eigen::Vector3f((raw.viewpoint->cast<double>() * s).cast<float>());
  scan.viewpoint_default = raw.viewpoint_default;
  return scan;
}

}  // namespace dingdent::io::detail
