// geometry::repairStrayVertices: a spike of a grid mesh goes back among its neighbours with its
// triangles kept; a stray vertex without a sound neighbour goes. geometry::withoutVertices: a
// removed vertex takes exactly the triangles that use it, the others keep their corners
// (renumbered) and their winding, and normals follow their vertices.
#include <gtest/gtest.h>

#include "dingdent/geometry/mesh_stray_vertices.h"
#include "test_support.h"

namespace dingdent {
namespace {

TEST(MeshVertexRemoval, AnInnerVertexTakesItsSixTrianglesAndTheRestKeepTheirCorners) {
  geometry::TriangleMesh mesh = test::makeGridMesh(5, 1.0f);  // 25 vertices, 32 triangles
  for (auto& v : mesh.vertices) mesh.vertex_normals.push_back(Eigen::Vector3f(v.x(), v.y(), 1.0f));
  const int inner = 2 * 5 + 2, corner = 0;  // a grid vertex inside has 6 triangles; this corner 2
  const auto out = geometry::withoutVertices(mesh, {corner, inner});
  EXPECT_EQ(out.mesh.vertices.size(), 23u);
  EXPECT_EQ(out.removed_triangles, 8u);
  ASSERT_EQ(out.mesh.triangles.size(), 24u);
  ASSERT_EQ(out.mesh.vertex_normals.size(), 23u);
  for (std::size_t v = 0; v < out.mesh.vertices.size(); ++v) {  // a normal stays with its vertex
    EXPECT_FLOAT_EQ(out.mesh.vertex_normals[v].x(), out.mesh.vertices[v].x());
    EXPECT_FLOAT_EQ(out.mesh.vertex_normals[v].y(), out.mesh.vertices[v].y());
  }
  for (std::size_t t = 0; t < out.mesh.triangles.size(); ++t) {
    EXPECT_LT(out.mesh.triangles[t].maxCoeff(), 23);
    EXPECT_GT(out.mesh.faceNormalScaled(t).z(), 0.0f) << "winding kept";
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f& p = out.mesh.vertices[static_cast<std::size_t>(out.mesh.triangles[t][k])];
      EXPECT_FALSE(p.x() == 2.0f && p.y() == 2.0f) << "no triangle still uses the removed inner vertex";
    }
  }
  EXPECT_NEAR(out.mesh.vertices[0].x(), 1.0f, 1e-6) << "the first kept vertex is the corner's neighbour";
}

TEST(StrayVertexRepair, ASpikeGoesBackAmongItsNeighboursAndKeepsItsTriangles) {
  geometry::TriangleMesh mesh = test::makeGridMesh(6, 1.0f);
  const int spike = 2 * 6 + 3, beside = spike + 1;
  mesh.vertices[static_cast<std::size_t>(spike)].z() = 7.0f;
  mesh.vertices[static_cast<std::size_t>(beside)].z() = -5.0f;  // a stray neighbour does not vote
  const auto out = geometry::repairStrayVertices(mesh, geometry::buildVertexAdjacency(mesh), {spike, beside});
  EXPECT_EQ(out.moved, 2u);
  EXPECT_EQ(out.removed, 0u);
  ASSERT_EQ(out.mesh.triangles.size(), mesh.triangles.size());
  EXPECT_NEAR(out.mesh.vertices[static_cast<std::size_t>(spike)].z(), 0.0f, 1e-6);
  EXPECT_NEAR(out.mesh.vertices[static_cast<std::size_t>(beside)].z(), 0.0f, 1e-6);
  EXPECT_NEAR(out.mesh.vertices[static_cast<std::size_t>(spike)].x(), 3.0f, 0.5f) << "at its neighbours' mean";
}

TEST(StrayVertexRepair, AStrayVertexWithNoSoundNeighbourIsRemovedWithItsTriangles) {
  geometry::TriangleMesh mesh = test::makeGridMesh(4, 1.0f);
  const int lone = static_cast<int>(mesh.vertices.size());
  mesh.vertices.emplace_back(10.0f, 10.0f, 9.0f);  // no triangle at all
  const int a = lone + 1, b = lone + 2, c = lone + 3;  // a triangle of three strays
  mesh.vertices.emplace_back(20.0f, 0.0f, 5.0f);
  mesh.vertices.emplace_back(21.0f, 0.0f, 5.0f);
  mesh.vertices.emplace_back(20.0f, 1.0f, 5.0f);
  mesh.triangles.emplace_back(a, b, c);
  const auto out = geometry::repairStrayVertices(mesh, geometry::buildVertexAdjacency(mesh), {lone, a, b, c});
  EXPECT_EQ(out.moved, 0u);
  EXPECT_EQ(out.removed, 4u);
  EXPECT_EQ(out.removed_triangles, 1u);
  EXPECT_EQ(out.mesh.vertices.size(), 16u);
  EXPECT_EQ(out.mesh.triangles.size(), 18u);
}

TEST(MeshVertexRemoval, NothingRemovedIsTheSameMesh) {
  const geometry::TriangleMesh mesh = test::makeGridMesh(4, 0.5f);
  const auto out = geometry::withoutVertices(mesh, {});
  EXPECT_EQ(out.removed_triangles, 0u);
  ASSERT_EQ(out.mesh.triangles.size(), mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) EXPECT_EQ(out.mesh.triangles[t], mesh.triangles[t]);
}

}  // namespace
}  // namespace dingdent
