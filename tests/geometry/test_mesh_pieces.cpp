// Where a mesh's triangles leave its vertices in pieces (geometry/mesh_pieces.h): what decides
// whether a given mesh is kept or meshed again from its vertices.
#include <gtest/gtest.h>

#include <random>

#include "dingdent/geometry/mesh_pieces.h"
#include "test_support.h"

using namespace dingdent;

namespace {

// A 1 mm grid of n x n vertices in which, inside the disc of `radius` around (cx, cy), each
// vertex is kept with probability `keep`: a triangle stays only where all three of its
// vertices do, as a scanner's export triangulates a patch it sampled sparsely. Dropped
// vertices stay in the list, used by no triangle, so the indices keep the grid's.
geometry::TriangleMesh gridWithSparsePatch(int n, float cx, float cy, float radius, double keep) {
  geometry::TriangleMesh grid = test::makeGridMesh(n, 1.0f);
  std::mt19937 rng(11);
  std::bernoulli_distribution kept(keep);
  std::vector<std::uint8_t> present(grid.vertices.size(), 1);
  for (std::size_t v = 0; v < grid.vertices.size(); ++v)
    if ((grid.vertices[v].head<2>() - Eigen::Vector2f(cx, cy)).norm() < radius) present[v] = kept(rng) ? 1 : 0;
  geometry::TriangleMesh out;
  out.vertices = grid.vertices;
  for (const auto& t : grid.triangles)
    if (present[t[0]] && present[t[1]] && present[t[2]]) out.triangles.push_back(t);
  return out;
}

}  // namespace

TEST(MeshPieces, AnIntactGridIsOnePieceWithNothingLoose) {
  const auto mesh = test::makeGridMesh(40, 1.0f);
  const auto pieces = geometry::findMeshPieces(mesh, 50, 10.0);
  EXPECT_EQ(pieces.pieces, 1u);
  EXPECT_EQ(pieces.loose_vertices, 0u);
  EXPECT_EQ(pieces.densest_cell_loose, 0u);
}

TEST(MeshPieces, ASparsePatchIsALaceOfLooseVerticesInOnePlace) {
  // 60 x 60 mm, a patch 8 mm in radius keeping 40% of its samples (the corpus's sparse patches
  // keep 0.3-0.6): about 200 vertices there, of which most are on no triangle or in pieces of
  // a few.
  const auto mesh = gridWithSparsePatch(60, 30.0f, 30.0f, 8.0f, 0.4);
  const auto pieces = geometry::findMeshPieces(mesh, 50, 10.0);
  EXPECT_GT(pieces.pieces, 1u) << "the patch leaves triangles cut off from the rest";
  EXPECT_GT(pieces.loose_vertices, 120u);
  EXPECT_LE(pieces.loose_vertices, 202u) << "only the patch's vertices are loose, not the grid around it";
  EXPECT_GT(pieces.densest_cell_loose, 40u) << "and they lie together";
  // The same grid with the patch whole: nothing loose.
  const auto whole = gridWithSparsePatch(60, 30.0f, 30.0f, 8.0f, 1.0);
  EXPECT_EQ(geometry::findMeshPieces(whole, 50, 10.0).loose_vertices, 0u);
}

TEST(MeshPieces, APieceAtLeastAsLargeAsAskedIsNotLoose) {
  // Two grids side by side, 5 x 5 (25 vertices) and 10 x 10 (100): with pieces of 30 or more
  // asked for, only the small one's vertices are loose; with 20, none.
  geometry::TriangleMesh mesh = test::makeGridMesh(10, 1.0f);
  const auto small = test::makeGridMesh(5, 1.0f);
  const int offset = static_cast<int>(mesh.vertices.size());
  for (const auto& v : small.vertices) mesh.vertices.push_back(v + Eigen::Vector3f(50.0f, 0.0f, 0.0f));
  for (const auto& t : small.triangles) mesh.triangles.push_back(t + Eigen::Vector3i::Constant(offset));
  mesh.vertices.emplace_back(-30.0f, 0.0f, 0.0f);  // on no triangle: always loose
  const auto asked30 = geometry::findMeshPieces(mesh, 30, 100.0);
  EXPECT_EQ(asked30.pieces, 2u);
  EXPECT_EQ(asked30.loose_vertices, 26u);
  const auto asked20 = geometry::findMeshPieces(mesh, 20, 100.0);
  EXPECT_EQ(asked20.loose_vertices, 1u);
}
