#include "dingdent/surface/greedy_projection.h"

#include <pcl/PolygonMesh.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/surface/gp3.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "dingdent/common/error.h"
#include "dingdent/filters/point_spacing.h"

namespace dingdent::surface {

void GreedyProjection::reconstruct(geometry::TriangleMesh& mesh) {
  if (!cloud_) throw InputError("greedy projection", "no input cloud was set");
  if (!(mu_ > 0.0) || max_neighbors_ < 3 || !(search_radius_ >= 0.0) || !(search_radius_factor_ > 0.0))
    throw InputError("greedy projection", "mu, the neighbour count and the search radius must be positive");
  const Cloud& cloud = *cloud_;
  // Finite points with normals go to PCL; indices map its vertices back to the input.
  auto valid = std::make_shared<Cloud>();
  std::vector<int> source;
  valid->reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    const double l = std::sqrt(double(p.normal_x) * p.normal_x + double(p.normal_y) * p.normal_y +
                               double(p.normal_z) * p.normal_z);
    if (!std::isfinite(l) || l < 1e-6)
      throw InputError("greedy projection", "point " + std::to_string(i) +
                                                " has no normal (zero or not finite); estimate oriented normals first");
    valid->push_back(p);
    source.push_back(static_cast<int>(i));
  }
  mesh = geometry::TriangleMesh{};
  for (const auto& p : cloud) {
    mesh.vertices.emplace_back(p.x, p.y, p.z);
    mesh.vertex_normals.emplace_back(p.normal_x, p.normal_y, p.normal_z);
  }
  used_radius_ = search_radius_ > 0.0 ? search_radius_ : search_radius_factor_ * filters::meanPointSpacing(*valid, filters::kSurfaceSpacing);
  if (valid->size() < 3 || !(used_radius_ > 0.0)) return;

  auto tree = std::make_shared<pcl::search::KdTree<pcl::PointNormal>>();
  tree->setInputCloud(valid);
  pcl::GreedyProjectionTriangulation<pcl::PointNormal> gp3;
  gp3.setSearchRadius(used_radius_);
  gp3.setMu(mu_);
  gp3.setMaximumNearestNeighbors(max_neighbors_);
  gp3.setMaximumSurfaceAngle(max_surface_angle_deg_ * M_PI / 180.0);
  gp3.setMinimumAngle(min_angle_deg_ * M_PI / 180.0);
  gp3.setMaximumAngle(max_angle_deg_ * M_PI / 180.0);
  gp3.setNormalConsistency(true);
  gp3.setInputCloud(valid);
  gp3.setSearchMethod(tree);
  std::vector<pcl::Vertices> polygons;
  gp3.reconstruct(polygons);

  mesh.triangles.reserve(polygons.size());
  for (const auto& poly : polygons) {
    if (poly.vertices.size() != 3) continue;
    Eigen::Vector3i f(source[poly.vertices[0]], source[poly.vertices[1]], source[poly.vertices[2]]);
    const Eigen::Vector3f n = (mesh.vertices[f[1]] - mesh.vertices[f[0]]).cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]);
    const Eigen::Vector3f vn = mesh.vertex_normals[f[0]] + mesh.vertex_normals[f[1]] + mesh.vertex_normals[f[2]];
    // GP3 can connect three collinear border points: drop such slivers (no area, no normal).
    const float longest2 = std::max({(mesh.vertices[f[1]] - mesh.vertices[f[0]]).squaredNorm(),
                                     (mesh.vertices[f[2]] - mesh.vertices[f[1]]).squaredNorm(),
                                     (mesh.vertices[f[0]] - mesh.vertices[f[2]]).squaredNorm()});
    if (!(n.norm() > 1e-6f * longest2) || n.dot(vn) == 0.0f) continue;
    if (n.dot(vn) < 0.0f) std::swap(f[1], f[2]);
    mesh.triangles.push_back(f);
  }
}

}  // namespace dingdent::surface
