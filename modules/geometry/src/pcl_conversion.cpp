#include "dingdent/geometry/pcl_conversion.h"

#include <pcl/PolygonMesh.h>
#include <pcl/conversions.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <stdexcept>
#include <string>
#include <type_traits>

#include "dingdent/geometry/mesh_topology.h"

namespace dingdent::geometry {
namespace {
bool hasField(const pcl::PCLPointCloud2& blob, const std::string& name) {
  for (const auto& f : blob.fields)
    if (f.name == name) return true;
  return false;
}
}  // namespace

TriangleMesh fromPolygonMesh(const pcl::PolygonMesh& polygon_mesh) {
  TriangleMesh mesh;
  pcl::PointCloud<pcl::PointNormal> points;
  pcl::fromPCLPointCloud2(polygon_mesh.cloud, points);
  const bool normals = hasField(polygon_mesh.cloud, "normal_x");
  mesh.vertices.reserve(points.size());
  for (const auto& p : points) mesh.vertices.emplace_back(p.x, p.y, p.z);
  if (normals) {
    mesh.vertex_normals.reserve(points.size());
    for (const auto& p : points) mesh.vertex_normals.emplace_back(p.normal_x, p.normal_y, p.normal_z);
  }
  const auto n = static_cast<std::uint32_t>(points.size());
  mesh.triangles.reserve(polygon_mesh.polygons.size());
  for (std::size_t i = 0; i < polygon_mesh.polygons.size(); ++i) {
    const auto& v = polygon_mesh.polygons[i].vertices;
    for (std::uint32_t idx : v)
      if (idx >= n)
        throw std::out_of_range("face " + std::to_string(i) + " uses vertex " + std::to_string(idx) +
                                " but there are only " + std::to_string(n) + " vertices");
    for (std::size_t k = 2; k < v.size(); ++k)
      mesh.triangles.emplace_back(static_cast<int>(v[0]), static_cast<int>(v[k - 1]), static_cast<int>(v[k]));
  }
  return mesh;
}

void toPolygonMesh(const TriangleMesh& mesh, pcl::PolygonMesh& polygon_mesh) {
  polygon_mesh.polygons.clear();
  if (mesh.hasVertexNormals()) {
    pcl::PointCloud<pcl::PointNormal> points;
    points.resize(mesh.vertices.size());
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      auto& p = points[i];
      p.x = mesh.vertices[i].x(); p.y = mesh.vertices[i].y(); p.z = mesh.vertices[i].z();
      p.normal_x = mesh.vertex_normals[i].x(); p.normal_y = mesh.vertex_normals[i].y();
      p.normal_z = mesh.vertex_normals[i].z(); p.curvature = 0.0f;
    }
    pcl::toPCLPointCloud2(points, polygon_mesh.cloud);
  } else {
    pcl::PointCloud<pcl::PointXYZ> points;
    points.resize(mesh.vertices.size());
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
      points[i] = pcl::PointXYZ(mesh.vertices[i].x(), mesh.vertices[i].y(), mesh.vertices[i].z());
    pcl::toPCLPointCloud2(points, polygon_mesh.cloud);
  }
  polygon_mesh.polygons.resize(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    auto& v = polygon_mesh.polygons[t].vertices;
    using Index = std::decay_t<decltype(v)>::value_type;  // int or uint32_t, as PCL was built
    v = {static_cast<Index>(mesh.triangles[t][0]), static_cast<Index>(mesh.triangles[t][1]),
         static_cast<Index>(mesh.triangles[t][2])};
  }
}

TriangleMesh meshVerticesFromCloud(const Cloud& cloud, bool has_normals) {
  TriangleMesh mesh;
  mesh.vertices.reserve(cloud.size());
  for (const auto& p : cloud) mesh.vertices.emplace_back(p.x, p.y, p.z);
  if (has_normals) {
    mesh.vertex_normals.reserve(cloud.size());
    for (const auto& p : cloud) mesh.vertex_normals.emplace_back(p.normal_x, p.normal_y, p.normal_z);
  }
  return mesh;
}

CloudPtr cloudFromMeshVertices(const TriangleMesh& mesh) {
  auto cloud = std::make_shared<Cloud>();
  cloud->resize(mesh.vertices.size());
  const bool normals = mesh.hasVertexNormals();
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    auto& p = (*cloud)[i];
    p.x = mesh.vertices[i].x(); p.y = mesh.vertices[i].y(); p.z = mesh.vertices[i].z();
    const Eigen::Vector3f n = normals ? mesh.vertex_normals[i] : Eigen::Vector3f::Zero();
    p.normal_x = n.x(); p.normal_y = n.y(); p.normal_z = n.z(); p.curvature = 0.0f;
  }
  return cloud;
}

void computeVertexNormalsFromFaces(TriangleMesh& mesh) {
  mesh.vertex_normals = vertexNormalSums(mesh);  // each face's is 2 area long: area weighting for free
  for (auto& n : mesh.vertex_normals) {
    const float len = n.norm();
    if (len > 0.0f) n /= len;
  }
}

}  // namespace dingdent::geometry
