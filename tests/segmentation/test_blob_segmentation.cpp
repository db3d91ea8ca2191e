#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "dented_grid.h"
#include "dingdent/analysis/morton.h"
#include "dingdent/segmentation/blob_segmentation.h"

using namespace dingdent;
using namespace dingdent::segmentation;

namespace {
// An analysis result with hand-picked feature cells at level L over the cube [0, size]^3.
std::shared_ptr<analysis::OctreeAnalysisResult> handMadeAnalysis(int level, double size,
                                                                 const std::vector<analysis::CellCoord>& features) {
  auto r = std::make_shared<analysis::OctreeAnalysisResult>();
  r->origin = Eigen::Vector3d::Zero();
  r->root_size = size;
  r->analysis_level = level;
  analysis::OctreeLevel l;
  l.level = level;
  l.cell_size = size / (1 << level);
  for (const auto& c : features) {
    analysis::OctreeNode node;
    node.key = analysis::mortonEncode(c.x, c.y, c.z);
    l.nodes.push_back(node);
  }
  std::sort(l.nodes.begin(), l.nodes.end(), [](const auto& a, const auto& b) { return a.key < b.key; });
  for (std::uint32_t i = 0; i < l.nodes.size(); ++i) r->feature_nodes.push_back(i);
  r->levels.push_back(l);
  return r;
}

std::shared_ptr<geometry::TriangleMesh> grid(int n, float h) {
  return std::make_shared<geometry::TriangleMesh>(test::makeGridMesh(n, h));
}
}  // namespace

TEST(NeighbourKeys, TwentySixInsideSevenInACorner) {
  std::vector<std::uint64_t> keys;
  neighbourKeys(analysis::mortonEncode(5, 5, 5), 16, keys);
  EXPECT_EQ(keys.size(), 26u);
  EXPECT_EQ(std::set<std::uint64_t>(keys.begin(), keys.end()).size(), 26u);
  neighbourKeys(analysis::mortonEncode(0, 0, 0), 16, keys);
  EXPECT_EQ(keys.size(), 7u);
  neighbourKeys(analysis::mortonEncode(15, 15, 15), 16, keys);
  EXPECT_EQ(keys.size(), 7u);
}

TEST(BlobSegmentation, GroupsBy26ConnectivityIncludingDiagonals) {
  // Level 4 over 64 mm: 4 mm cells. (2,2,0)-(3,3,0) touch diagonally: one blob. (8,8,0) alone.
  auto a = handMadeAnalysis(4, 64.0, {{2, 2, 0}, {3, 3, 0}, {8, 8, 0}, {9, 8, 0}, {12, 2, 0}});
  BlobSegmentation seg;
  seg.setInputMesh(grid(65, 1.0f));
  seg.setAnalysis(a);
  SegmentSet result;
  seg.compute(result);
  ASSERT_EQ(result.segments.size(), 3u);
  EXPECT_EQ(result.feature_voxels, 5u);
  std::vector<std::size_t> sizes;
  for (const auto& s : result.segments) sizes.push_back(s.voxels.size());
  std::sort(sizes.begin(), sizes.end());
  EXPECT_EQ(sizes, (std::vector<std::size_t>{1, 2, 2}));
}

TEST(BlobSegmentation, TrianglesVerticesAndRingAreConsistent) {
  auto mesh = grid(65, 1.0f);
  auto a = handMadeAnalysis(4, 64.0, {{5, 5, 0}, {6, 5, 0}});
  BlobSegmentation seg;
  seg.setInputMesh(mesh);
  seg.setAnalysis(a);
  SegmentSet result;
  seg.compute(result);
  ASSERT_EQ(result.segments.size(), 1u);
  const Segment& s = result.segments[0];
  // Two 4 x 4 mm cells of a 1 mm grid hold 2 * 16 * 2 triangles by centroid.
  EXPECT_EQ(s.triangles.size(), 64u);
  for (std::size_t t = 0; t < mesh->triangles.size(); ++t) {
    const bool in = std::binary_search(s.triangles.begin(), s.triangles.end(), static_cast<std::uint32_t>(t));
    EXPECT_EQ(result.triangle_segment[t], in ? 1 : 0);
    if (in) {
      const Eigen::Vector3f c = mesh->centroid(t);
      EXPECT_TRUE(c.x() >= 20 && c.x() <= 28 && c.y() >= 20 && c.y() <= 24) << c.transpose();
    }
  }
  // The ring surrounds the segment: its points lie in the 1-cell band around it.
  ASSERT_FALSE(s.boundary_vertices.empty());
  float min_x = 1e9, max_x = -1e9;
  for (std::uint32_t v : s.boundary_vertices) {
    const auto& p = mesh->vertices[v];
    EXPECT_TRUE(p.x() >= 15 && p.x() <= 33 && p.y() >= 15 && p.y() <= 29) << p.transpose();
    min_x = std::min(min_x, p.x());
    max_x = std::max(max_x, p.x());
  }
  EXPECT_LE(min_x, 17.0f);
  EXPECT_GE(max_x, 31.0f);
  EXPECT_FALSE(s.touches_mesh_border);
}

TEST(BlobSegmentation, CoarserLevelsMergeNearbyBlobsAndBorderContactIsSeen) {
  auto a = handMadeAnalysis(4, 64.0, {{2, 2, 0}, {4, 2, 0}, {0, 10, 0}});
  BlobSegmentation seg;
  seg.setInputMesh(grid(65, 1.0f));
  seg.setAnalysis(a);
  SegmentSet fine, coarse;
  seg.compute(fine);
  EXPECT_EQ(fine.segments.size(), 3u) << "cells 2 and 4 leave a gap at level 4";
  seg.setLevelOffset(1);
  seg.compute(coarse);
  EXPECT_EQ(coarse.level, 3);
  EXPECT_EQ(coarse.segments.size(), 2u) << "at level 3 they share a neighbourhood";
  int on_border = 0;
  for (const auto& s : coarse.segments) on_border += s.touches_mesh_border ? 1 : 0;
  EXPECT_EQ(on_border, 1) << "the cell at x = 0 touches the grid's edge";
}

TEST(BlobSegmentation, EdgeBoundaryIsTheSegmentsOwnRim) {
  auto mesh = grid(65, 1.0f);
  auto a = handMadeAnalysis(4, 64.0, {{5, 5, 0}});
  BlobSegmentation seg;
  seg.setInputMesh(mesh);
  seg.setAnalysis(a);
  seg.setBoundaryMode(BoundaryMode::Edge);
  SegmentSet result;
  seg.compute(result);
  const Segment& s = result.segments.at(0);
  for (std::uint32_t v : s.boundary_vertices) EXPECT_TRUE(std::binary_search(s.vertices.begin(), s.vertices.end(), v));
  EXPECT_LT(s.boundary_vertices.size(), s.vertices.size());
}

TEST(BlobSegmentation, NoFeaturesNoSegmentsAndMissingInputsAreErrors) {
  auto a = handMadeAnalysis(4, 64.0, {});
  BlobSegmentation seg;
  seg.setInputMesh(grid(10, 1.0f));
  seg.setAnalysis(a);
  SegmentSet result;
  seg.compute(result);
  EXPECT_TRUE(result.segments.empty());
  BlobSegmentation empty;
  EXPECT_ANY_THROW(empty.compute(result));
}
