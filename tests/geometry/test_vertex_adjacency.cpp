// geometry::buildVertexAdjacency: the neighbours through triangle edges and the border flags.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>

#include "dingdent/geometry/vertex_adjacency.h"
#include "test_support.h"

using namespace dingdent;

TEST(VertexAdjacency, GridNeighboursAndBorder) {
  const geometry::TriangleMesh grid = test::makeGridMesh(5, 1.0f);
  const auto adj = geometry::buildVertexAdjacency(grid);
  ASSERT_EQ(adj.start.size(), 26u);
  EXPECT_EQ(adj.degree(12), 6u) << "an interior vertex of a triangulated grid";
  EXPECT_FALSE(adj.boundary[12]);
  EXPECT_TRUE(adj.boundary[0]);
  EXPECT_TRUE(adj.boundary[2]);
  for (std::size_t v = 0; v < 25; ++v) {
    EXPECT_TRUE(std::is_sorted(adj.nbr.begin() + adj.start[v], adj.nbr.begin() + adj.start[v + 1]));
    for (std::uint32_t k = adj.start[v]; k < adj.start[v + 1]; ++k) {
      EXPECT_NE(adj.nbr[k], v);
      const std::uint32_t u = adj.nbr[k];
      EXPECT_TRUE(std::binary_search(adj.nbr.begin() + adj.start[u], adj.nbr.begin() + adj.start[u + 1], static_cast<std::uint32_t>(v)))
          << "symmetric";
    }
  }
}
