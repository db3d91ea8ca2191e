#include "dingdent/segmentation/vertex_clusters.h"

#include "dingdent/geometry/vertex_adjacency.h"
#include "dingdent/geometry/disjoint_sets.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

namespace dingdent::segmentation {

namespace {

// FLANN's L2_Simple in float, in its order: ((dx dx) + dy dy) + dz dz, d = query - point.
inline float flannDist2(const Eigen::Vector3f& q, const Eigen::Vector3f& p) {
  const float dx = q.x() - p.x(), dy = q.y() - p.y(), dz = q.z() - p.z();
  float r = dx * dx;
  r += dy * dy;
  r += dz * dz;
  return r;
}


// What pcl::EuclideanClusterExtraction (sorted k-d tree) makes of the points, as sets: each
// radius search's first result is skipped as the query point itself, so when every point is
// the only one at float distance 0 from itself its clusters are the connected components of
// "float d2 < float(tol^2)" (FLANN's strict radius test, tol as the float PCL passes on). A
// grid of cells no smaller than the radius finds the pairs. False when some other point is at
// distance 0 (a duplicate), or a coordinate is not finite: PCL's own search order then decides.
bool gridComponents(const geometry::TriangleMesh& mesh, const std::vector<std::uint32_t>& flagged, double tolerance_mm,
                    std::vector<std::uint32_t>& component) {
  const std::size_t n = flagged.size();
  const float tol = static_cast<float>(tolerance_mm);
  const float r2 = static_cast<float>(static_cast<double>(tol) * static_cast<double>(tol));
  if (!(r2 > 0.0f) || !std::isfinite(r2) || n >= (std::size_t(1) << 31)) return false;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  for (std::uint32_t v : flagged) {
    const Eigen::Vector3f& p = mesh.vertices[v];
    if (!p.allFinite()) return false;
    lo = lo.cwiseMin(p.cast<double>());
  }
  // Every pair with float d2 < r2 lies within one cell edge along each axis (the float
  // distance is within a few ulps of the exact one; the cell comes from rounded doubles).
  const double cell = static_cast<double>(std::sqrt(r2)) * (1.0 + 1e-5) + 1e-9 * (lo.cwiseAbs().maxCoeff() + 1.0);
  constexpr int kBits = 21;
  constexpr std::int64_t kMax = (std::int64_t(1) << kBits) - 1;
  auto coord = [&](float v, int a) {
    const double c = std::floor((static_cast<double>(v) - lo[a]) / cell);
    return static_cast<std::int64_t>(c);
  };
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& p = mesh.vertices[flagged[i]];
    std::int64_t c[3];
    for (int a = 0; a < 3; ++a) {
      c[a] = coord(p[a], a);
      if (c[a] < 0 || c[a] >= kMax) return false;  // beyond the key's range: leave it to PCL
    }
    keyed[i] = {(std::uint64_t(c[0]) << (2 * kBits)) | (std::uint64_t(c[1]) << kBits) | std::uint64_t(c[2]),
                static_cast<std::uint32_t>(i)};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::uint64_t> cell_key;
  std::vector<std::uint32_t> cell_start;
  for (std::size_t s = 0; s < n; ++s)
    if (s == 0 || keyed[s].first != keyed[s - 1].first) {
      cell_key.push_back(keyed[s].first);
      cell_start.push_back(static_cast<std::uint32_t>(s));
    }
  cell_start.push_back(static_cast<std::uint32_t>(n));
  std::vector<Eigen::Vector3f> pos(n);
  for (std::size_t s = 0; s < n; ++s) pos[s] = mesh.vertices[flagged[keyed[s].second]];

  geometry::DisjointSets sets(n);
  // The 13 neighbour cells after a cell in key order, and the cell itself.
  for (std::size_t c = 0; c < cell_key.size(); ++c) {
    const std::int64_t ci = std::int64_t(cell_key[c] >> (2 * kBits)), cj = std::int64_t((cell_key[c] >> kBits) & kMax),
                       ck = std::int64_t(cell_key[c] & kMax);
    for (std::uint32_t s = cell_start[c]; s < cell_start[c + 1]; ++s)
      for (std::uint32_t t = s + 1; t < cell_start[c + 1]; ++t) {
        const float d2 = flannDist2(pos[s], pos[t]);
        if (!(d2 > 0.0f)) return false;
        if (d2 < r2) sets.unite(s, t);
      }
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj)
        for (int dk = -1; dk <= 1; ++dk) {
          if (di < 0 || (di == 0 && (dj < 0 || (dj == 0 && dk <= 0)))) continue;  // each pair of cells once
          const std::int64_t i = ci + di, j = cj + dj, k = ck + dk;
          if (j < 0 || k < 0 || j > kMax || k > kMax) continue;
          const std::uint64_t key = (std::uint64_t(i) << (2 * kBits)) | (std::uint64_t(j) << kBits) | std::uint64_t(k);
          const auto it = std::lower_bound(cell_key.begin() + static_cast<std::ptrdiff_t>(c) + 1, cell_key.end(), key);
          if (it == cell_key.end() || *it != key) continue;
          const std::size_t d = static_cast<std::size_t>(it - cell_key.begin());
          for (std::uint32_t s = cell_start[c]; s < cell_start[c + 1]; ++s)
            for (std::uint32_t t = cell_start[d]; t < cell_start[d + 1]; ++t) {
              const float d2 = flannDist2(pos[s], pos[t]);
              if (!(d2 > 0.0f)) return false;
              if (d2 < r2) sets.unite(s, t);
            }
        }
  }
  // Components by their point's index in `flagged`.
  component.assign(n, 0);
  std::vector<std::uint32_t> smallest(n, std::numeric_limits<std::uint32_t>::max());
  for (std::size_t s = 0; s < n; ++s) {
    const std::uint32_t r = sets.find(static_cast<std::uint32_t>(s));
    smallest[r] = std::min(smallest[r], keyed[s].second);
  }
  for (std::size_t s = 0; s < n; ++s) component[keyed[s].second] = smallest[sets.find(static_cast<std::uint32_t>(s))];
  return true;
}

}  // namespace

std::vector<std::vector<std::uint32_t>> clusterVertices(const geometry::TriangleMesh& mesh, const std::vector<std::uint32_t>& flagged,
                                                        double tolerance_mm, std::size_t min_points) {
  std::vector<std::vector<std::uint32_t>> out;
  if (flagged.empty()) return out;
  const std::size_t min_size = std::max<std::size_t>(1, min_points);
  std::vector<std::uint32_t> component;
  if (gridComponents(mesh, flagged, tolerance_mm, component)) {
    // Clusters in order of their first point; members as the vertex indices.
    std::vector<std::uint32_t> count(flagged.size(), 0), slot(flagged.size(), 0);
    for (std::uint32_t c : component) ++count[c];
    for (std::size_t i = 0; i < flagged.size(); ++i)
      if (component[i] == i && count[i] >= min_size) {
        slot[i] = static_cast<std::uint32_t>(out.size()) + 1;
        out.emplace_back();
        out.back().reserve(count[i]);
      }
    for (std::size_t i = 0; i < flagged.size(); ++i)
      if (const std::uint32_t s = slot[component[i]]) out[s - 1].push_back(flagged[i]);
    for (auto& members : out) std::sort(members.begin(), members.end());
  } else {
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    cloud->reserve(flagged.size());
    for (std::uint32_t v : flagged) cloud->push_back(pcl::PointXYZ(mesh.vertices[v].x(), mesh.vertices[v].y(), mesh.vertices[v].z()));
    pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
    tree->setInputCloud(cloud);
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
    ec.setClusterTolerance(tolerance_mm);
    ec.setMinClusterSize(static_cast<pcl::uindex_t>(min_size));
    ec.setMaxClusterSize(static_cast<pcl::uindex_t>(flagged.size()));
    ec.setSearchMethod(tree);
    ec.setInputCloud(cloud);
    std::vector<pcl::PointIndices> clusters;
    ec.extract(clusters);  // largest first
    for (const pcl::PointIndices& c : clusters) {
      std::vector<std::uint32_t> members;
      members.reserve(c.indices.size());
      for (int i : c.indices) members.push_back(flagged[static_cast<std::size_t>(i)]);
      std::sort(members.begin(), members.end());
      out.push_back(std::move(members));
    }
  }
  // Equal sizes: order by the smallest vertex index, so the order never depends on PCL's.
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.size() != b.size() ? a.size() > b.size() : a.front() < b.front();
  });
  return out;
}

std::vector<std::vector<std::uint32_t>> clusterVertexSets(const geometry::TriangleMesh& mesh,
                                                          const std::vector<std::vector<std::uint32_t>>& sets,
                                                          double tolerance_mm, std::size_t min_points) {
  std::vector<std::vector<std::uint32_t>> clusters;
  for (const auto& flagged : sets) {
    auto some = clusterVertices(mesh, flagged, tolerance_mm, min_points);
    clusters.insert(clusters.end(), some.begin(), some.end());
  }
  std::stable_sort(clusters.begin(), clusters.end(), [](const auto& a, const auto& b) {
    return a.size() != b.size() ? a.size() > b.size() : a.front() < b.front();
  });
  return clusters;
}

SegmentSet segmentsFromClusters(const geometry::TriangleMesh& mesh,
                                              const std::vector<std::vector<std::uint32_t>>& clusters, int ring_steps,
                                              const geometry::VertexAdjacency* shared_adjacency) {
  SegmentSet set;
  const std::size_t nv = mesh.vertices.size(), nt = mesh.triangles.size();
  set.triangle_segment.assign(nt, 0);
  std::vector<int> vertex_cluster(nv, 0);
  for (std::size_t c = 0; c < clusters.size(); ++c)
    for (std::uint32_t v : clusters[c]) vertex_cluster[v] = static_cast<int>(c) + 1;
  // Vertex adjacency through triangle edges, and which vertices lie on the mesh's border (a
  // map of every edge's use cost an eighth of the whole stage on a 1 M-point mesh).
  geometry::VertexAdjacency built;
  const bool shared = shared_adjacency && shared_adjacency->start.size() == nv + 1;
  if (!shared) built = geometry::buildVertexAdjacency(mesh);
  const geometry::VertexAdjacency& adjacency = shared ? *shared_adjacency : built;

  std::vector<std::vector<std::uint32_t>> triangles(clusters.size());
  for (std::size_t t = 0; t < nt; ++t) {
    const Eigen::Vector3i& f = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const int c = vertex_cluster[static_cast<std::size_t>(f[k])];
      if (c == 0) continue;
      int count = 0;
      for (int j = 0; j < 3; ++j) count += vertex_cluster[static_cast<std::size_t>(f[j])] == c;
      if (count >= 2) {
        triangles[static_cast<std::size_t>(c - 1)].push_back(static_cast<std::uint32_t>(t));
        break;
      }
    }
  }
  std::vector<int> mark(nv, 0);  // last segment id that visited the vertex
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    if (triangles[c].empty()) continue;
    Segment s;
    s.id = static_cast<int>(set.segments.size()) + 1;
    s.triangles = triangles[c];
    for (std::uint32_t t : s.triangles) {
      set.triangle_segment[t] = s.id;
      const Eigen::Vector3i& f = mesh.triangles[t];
      for (int k = 0; k < 3; ++k) s.vertices.push_back(static_cast<std::uint32_t>(f[k]));
      for (int k = 0; k < 3 && !s.touches_mesh_border; ++k)
        if (adjacency.boundary[static_cast<std::size_t>(f[k])]) s.touches_mesh_border = true;
    }
    std::sort(s.vertices.begin(), s.vertices.end());
    s.vertices.erase(std::unique(s.vertices.begin(), s.vertices.end()), s.vertices.end());
    // The ring: breadth-first ring_steps edges outward from the segment's vertices.
    std::vector<std::uint32_t> frontier = s.vertices;
    for (std::uint32_t v : s.vertices) mark[v] = s.id;
    for (int step = 0; step < ring_steps; ++step) {
      std::vector<std::uint32_t> next;
      for (std::uint32_t v : frontier)
        for (std::uint32_t k = adjacency.start[v]; k < adjacency.start[v + 1]; ++k)
          if (const std::uint32_t w = adjacency.nbr[k]; mark[w] != s.id) {
            mark[w] = s.id;
            next.push_back(w);
            s.boundary_vertices.push_back(w);
          }
      frontier.swap(next);
    }
    std::sort(s.boundary_vertices.begin(), s.boundary_vertices.end());
    set.segments.push_back(std::move(s));
  }
  return set;
}

}  // namespace dingdent::segmentation
