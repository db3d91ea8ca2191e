#pragma once
// Segments: groups of 26-connected feature voxels (chapter 5.1), each with the mesh inside.
#include <cstdint>
#include <memory>
#include <vector>

namespace dingdent::segmentation {

struct Segment {
  int id = 0;                                   // 1-based, in order of the smallest voxel key
  std::vector<std::uint64_t> voxels;            // Morton keys at the segmentation level, ascending
  std::vector<std::uint32_t> triangles;         // mesh triangles whose centroid lies in the voxels
  std::vector<std::uint32_t> vertices;          // vertices of those triangles, ascending
  // Points on the undamaged surface around the segment, for the reference plane: the
  // vertices of the triangles in the ring of voxels just outside the segment (or, with
  // BoundaryMode::Edge, the segment's own vertices shared with outside triangles).
  std::vector<std::uint32_t> boundary_vertices;
  // A triangle of the segment has a boundary edge (segmentation.blobs), or a vertex of the
  // segment lies on one (the baselines' clusters). No bound uses it: surround coverage does.
  bool touches_mesh_border = false;
};

struct SegmentSet {
  using Ptr = std::shared_ptr<SegmentSet>;
  using ConstPtr = std::shared_ptr<const SegmentSet>;

  int analysis_level = 0;
  int level = 0;              // segmentation level Ls (<= analysis level)
  double cell_size = 0.0;     // mm, at Ls
  std::size_t feature_voxels = 0;
  std::vector<Segment> segments;
  std::vector<int> triangle_segment;  // per mesh triangle: segment id, or 0
};

// The union of two detectors' segments over one mesh: `more`'s segments follow `into`'s with
// their ids shifted past it; a triangle already in a segment of `into` keeps it. Segments are
// not merged where they overlap: each is measured on its own and the classifier's and the
// bounds' duplicate checks decide (a dent inside a large feature segment stays findable).
void appendSegments(SegmentSet& into, const SegmentSet& more);

}  // namespace dingdent::segmentation
