// geometry::analyzeTopology (counts what the ball-pivoting stage reports) against a plain
// std::map count of every undirected edge, on random triangle soups with repeated, flipped,
// degenerate and non-manifold edges.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <utility>

#include "dingdent/geometry/mesh_topology.h"
#include "dingdent/geometry/pcl_conversion.h"

namespace dingdent {
namespace {

TEST(MeshTopology, CountsMatchAPlainEdgeMapOnRandomSoups) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 300; ++trial) {
    geometry::TriangleMesh mesh;
    const int nv = 3 + trial % 30;
    for (int v = 0; v < nv; ++v)
      mesh.vertices.emplace_back(static_cast<float>(rng() % 4), static_cast<float>(rng() % 4), static_cast<float>(rng() % 2));
    const int nt = static_cast<int>(rng() % 90);
    for (int t = 0; t < nt; ++t)
      mesh.triangles.emplace_back(static_cast<int>(rng() % nv), static_cast<int>(rng() % nv), static_cast<int>(rng() % nv));

    std::map<std::pair<int, int>, std::pair<int, int>> uses;  // edge -> (uses, low -> high uses)
    std::vector<bool> used(static_cast<std::size_t>(nv), false);
    std::size_t degenerate = 0;
    double area = 0.0;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      const auto& f = mesh.triangles[t];
      if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2] || mesh.triangleArea(t) <= 0.0f) ++degenerate;
      area += mesh.triangleArea(t);
      for (int k = 0; k < 3; ++k) {
        const int a = f[k], b = f[(k + 1) % 3];
        used[static_cast<std::size_t>(a)] = true;
        auto& u = uses[{std::min(a, b), std::max(a, b)}];
        ++u.first;
        u.second += a < b ? 1 : 0;
      }
    }
    std::size_t boundary = 0, non_manifold = 0, inconsistent = 0;
    for (const auto& [edge, u] : uses) {
      if (u.first == 1) ++boundary;
      else if (u.first >= 3) ++non_manifold;
      else if (u.second != 1) ++inconsistent;
    }
    const auto topo = geometry::analyzeTopology(mesh);
    EXPECT_EQ(topo.triangles, mesh.triangles.size());
    EXPECT_EQ(topo.vertices, static_cast<std::size_t>(std::count(used.begin(), used.end(), true)));
    EXPECT_EQ(topo.edges, uses.size()) << "trial " << trial;
    EXPECT_EQ(topo.boundary_edges, boundary) << "trial " << trial;
    EXPECT_EQ(topo.non_manifold_edges, non_manifold) << "trial " << trial;
    EXPECT_EQ(topo.inconsistent_edges, inconsistent) << "trial " << trial;
    EXPECT_EQ(topo.degenerate_triangles, degenerate);
    EXPECT_EQ(topo.area, area);
  }
}

// A roof of two triangles of different areas, and a vertex no triangle uses.
TEST(MeshTopology, VertexNormalSumsAreAreaWeightedAndWoundOutward) {
  geometry::TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {2, 2, 1}, {9, 9, 9}};
  mesh.triangles = {{0, 1, 2}, {1, 3, 2}};
  const Eigen::Vector3f a = mesh.faceNormalScaled(0), b = mesh.faceNormalScaled(1);
  ASSERT_EQ(a, Eigen::Vector3f(0, 0, 4)) << "counter-clockwise from +z: +z, twice the area long";
  const auto sums = geometry::vertexNormalSums(mesh);
  ASSERT_EQ(sums.size(), 5u);
  EXPECT_EQ(sums[0], a);
  EXPECT_EQ(sums[1], a + b);
  EXPECT_EQ(sums[2], a + b);
  EXPECT_EQ(sums[3], b);
  EXPECT_EQ(sums[4], Eigen::Vector3f::Zero());
  // computeVertexNormalsFromFaces is the same sum made unit length.
  geometry::computeVertexNormalsFromFaces(mesh);
  for (std::size_t v = 0; v < 4; ++v) EXPECT_EQ(mesh.vertex_normals[v], sums[v] / sums[v].norm()) << "vertex " << v;
  EXPECT_EQ(mesh.vertex_normals[4], Eigen::Vector3f::Zero());
}

}  // namespace
}  // namespace dingdent
