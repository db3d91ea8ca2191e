#pragma once
// 3D blob extraction: the feature nodes of the octree analysis's level L, mapped to voxels of
// a segmentation level Ls <= L, grouped by 26-connectivity. Works on sorted Morton keys (a
// union-find over binary-searched neighbours), never a dense grid, so it stays fast at fine
// levels and on millions of triangles.
#include <memory>

#include "dingdent/analysis/octree_analysis.h"
#include "dingdent/geometry/triangle_mesh.h"
#include "dingdent/segmentation/segment_set.h"

namespace dingdent::segmentation {

enum class BoundaryMode { Ring, Edge };

class BlobSegmentation {
public:
  using Ptr = std::shared_ptr<BlobSegmentation>;

  void setInputMesh(geometry::TriangleMesh::ConstPtr mesh) { mesh_ = std::move(mesh); }
  void setAnalysis(std::shared_ptr<const analysis::OctreeAnalysisResult> analysis) { analysis_ = std::move(analysis); }
  // Ls; < 0 (the default) uses the analysis level minus level_offset.
  void setSegmentationLevel(int level) { level_ = level; }
  void setLevelOffset(int offset) { level_offset_ = offset; }
  void setBoundaryMode(BoundaryMode mode) { boundary_mode_ = mode; }

  // Throws dingdent::InputError when the inputs are missing or do not belong together.
  void compute(SegmentSet& result) const;

private:
  geometry::TriangleMesh::ConstPtr mesh_;
  std::shared_ptr<const analysis::OctreeAnalysisResult> analysis_;
  int level_ = -1;
  int level_offset_ = 0;
  BoundaryMode boundary_mode_ = BoundaryMode::Ring;
};

// The 26 neighbours' keys of a cell at a level with `cells` cells per axis (those inside).
void neighbourKeys(std::uint64_t key, std::uint32_t cells, std::vector<std::uint64_t>& out);

}  // namespace dingdent::segmentation
