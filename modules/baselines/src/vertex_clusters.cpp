#include "dingdent/baselines/vertex_clusters.h"

#include "dingdent/geometry/vertex_adjacency.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace dingdent::baselines {

double meanEdgeLength(const geometry::TriangleMesh& mesh) {
  if (mesh.triangles.empty()) return 1.0;
  double area = 0.0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) area += mesh.triangleArea(t);
  const double edge = std::sqrt(2.0 * area / static_cast<double>(mesh.triangles.size()));
  return edge > 0.0 ? edge : 1.0;
}

std::vector<std::vector<std::uint32_t>> clusterVertices(const geometry::TriangleMesh& mesh, const std::vector<std::uint32_t>& flagged,
                                                        double tolerance_mm, std::size_t min_points) {
  std::vector<std::vector<std::uint32_t>> out;
  if (flagged.empty()) return out;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->reserve(flagged.size());
  for (std::uint32_t v : flagged) cloud->push_back(pcl::PointXYZ(mesh.vertices[v].x(), mesh.vertices[v].y(), mesh.vertices[v].z()));
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(cloud);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(tolerance_mm);
  ec.setMinClusterSize(static_cast<pcl::uindex_t>(std::max<std::size_t>(1, min_points)));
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
  // Equal sizes: order by the smallest vertex index, so the order never depends on PCL's.
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.size() != b.size() ? a.size() > b.size() : a.front() < b.front();
  });
  return out;
}

segmentation::SegmentSet segmentsFromClusters(const geometry::TriangleMesh& mesh,
                                              const std::vector<std::vector<std::uint32_t>>& clusters, int ring_steps,
                                              const geometry::VertexAdjacency* shared_adjacency) {
  segmentation::SegmentSet set;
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
    segmentation::Segment s;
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

}  // namespace dingdent::baselines
