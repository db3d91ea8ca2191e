#pragma once
// The mesh every analysis stage works on: plain arrays, no PCL headers, so it can be
// included everywhere without cost. Vertices are millimetres. Triangles are wound
// counter-clockwise seen from the panel's outside (the scanner side).
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()

#include <cstdint>
#include <memory>
#include <vector>

namespace dingdent::geometry {

struct TriangleMesh {
  using Ptr = std::shared_ptr<TriangleMesh>;
  using ConstPtr = std::shared_ptr<const TriangleMesh>;

  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3f> vertex_normals;  // empty, or one per vertex
  std::vector<Eigen::Vector3i> triangles;

  std::size_t vertexCount() const { return vertices.size(); }
  std::size_t triangleCount() const { return triangles.size(); }
  bool hasVertexNormals() const { return !vertices.empty() && vertex_normals.size() == vertices.size(); }

  // Unnormalised face normal (e1 x e2): its length is twice the triangle's area.
  Eigen::Vector3f faceNormalScaled(std::size_t t) const {
    const Eigen::Vector3i& f = triangles[t];
    return (vertices[f[1]] - vertices[f[0]]).cross(vertices[f[2]] - vertices[f[0]]);
  }
  float triangleArea(std::size_t t) const { return 0.5f * faceNormalScaled(t).norm(); }
  Eigen::Vector3f centroid(std::size_t t) const {
    const Eigen::Vector3i& f = triangles[t];
    return (vertices[f[0]] + vertices[f[1]] + vertices[f[2]]) / 3.0f;
  }
};

}  // namespace dingdent::geometry
