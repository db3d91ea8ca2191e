#include "dingdent/segmentation/blob_segmentation.h"

#include <algorithm>
#include <numeric>

#include "dingdent/analysis/morton.h"
#include "dingdent/common/error.h"
#include "dingdent/geometry/disjoint_sets.h"

namespace dingdent::segmentation {
namespace {

long indexOf(const std::vector<std::uint64_t>& sorted, std::uint64_t key) {
  const auto it = std::lower_bound(sorted.begin(), sorted.end(), key);
  return it != sorted.end() && *it == key ? static_cast<long>(it - sorted.begin()) : -1;
}

// Feature voxels at the segmentation level: the parents (`shift` bits up) of the feature
// nodes, sorted and unique.
std::vector<std::uint64_t> featureVoxels(const analysis::OctreeAnalysisResult& a, const analysis::OctreeLevel& level,
                                         int shift) {
  std::vector<std::uint64_t> voxels;
  voxels.reserve(a.feature_nodes.size());
  for (std::uint32_t idx : a.feature_nodes) voxels.push_back(level.nodes[idx].key >> shift);
  std::sort(voxels.begin(), voxels.end());
  voxels.erase(std::unique(voxels.begin(), voxels.end()), voxels.end());
  return voxels;
}

// The segments: groups of 26-connected voxels, numbered 1.. in order of each group's smallest
// key, each holding its voxels. Returns each voxel's segment id.
std::vector<int> groupVoxels(const std::vector<std::uint64_t>& voxels, std::uint32_t cells, SegmentSet& result) {
  geometry::DisjointSets sets(voxels.size());
  std::vector<std::uint64_t> around;
  for (std::size_t i = 0; i < voxels.size(); ++i) {
    neighbourKeys(voxels[i], cells, around);
    for (std::uint64_t k : around) {
      if (k <= voxels[i]) continue;  // each pair once
      const long j = indexOf(voxels, k);
      if (j >= 0) sets.unite(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
    }
  }
  std::vector<int> voxel_segment(voxels.size(), 0);
  std::vector<int> root_segment(voxels.size(), 0);
  int segments = 0;
  for (std::size_t i = 0; i < voxels.size(); ++i) {
    const std::uint32_t r = sets.find(static_cast<std::uint32_t>(i));
    if (!root_segment[r]) root_segment[r] = ++segments;
    voxel_segment[i] = root_segment[r];
  }
  result.segments.resize(static_cast<std::size_t>(segments));
  for (int s = 0; s < segments; ++s) result.segments[static_cast<std::size_t>(s)].id = s + 1;
  for (std::size_t i = 0; i < voxels.size(); ++i) result.segments[voxel_segment[i] - 1].voxels.push_back(voxels[i]);
  return voxel_segment;
}

// The ring: voxels next to a segment that are not feature voxels, paired with the segment,
// sorted and unique (a voxel beside two segments is in both rings).
std::vector<std::pair<std::uint64_t, int>> ringVoxels(const std::vector<std::uint64_t>& voxels,
                                                      const std::vector<int>& voxel_segment, std::uint32_t cells) {
  std::vector<std::pair<std::uint64_t, int>> ring;
  std::vector<std::uint64_t> around;
  for (std::size_t i = 0; i < voxels.size(); ++i) {
    neighbourKeys(voxels[i], cells, around);
    for (std::uint64_t k : around)
      if (indexOf(voxels, k) < 0) ring.emplace_back(k, voxel_segment[i]);
  }
  std::sort(ring.begin(), ring.end());
  ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
  return ring;
}

// Triangles to segments (by centroid), and ring triangles' vertices to the boundaries of the
// segments whose ring they are in (boundary: one list per segment).
void assignTriangles(const geometry::TriangleMesh& mesh, const analysis::OctreeAnalysisResult& a, int ls,
                     const std::vector<std::uint64_t>& voxels, const std::vector<int>& voxel_segment,
                     const std::vector<std::pair<std::uint64_t, int>>& ring, SegmentSet& result,
                     std::vector<std::vector<std::uint32_t>>& boundary) {
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const std::uint64_t key = a.cellKey(mesh.centroid(t), ls);
    const long v = indexOf(voxels, key);
    if (v >= 0) {
      const int s = voxel_segment[static_cast<std::size_t>(v)];
      result.triangle_segment[t] = s;
      result.segments[s - 1].triangles.push_back(static_cast<std::uint32_t>(t));
      continue;
    }
    if (ring.empty()) continue;
    auto it = std::lower_bound(ring.begin(), ring.end(), std::make_pair(key, 0));
    for (; it != ring.end() && it->first == key; ++it)
      for (int k = 0; k < 3; ++k) boundary[it->second - 1].push_back(static_cast<std::uint32_t>(mesh.triangles[t][k]));
  }
}

// The segments' vertices (those of their triangles), and in Edge mode their boundaries: the
// vertices they share with triangles outside every segment. Both sorted and unique; boundary
// is moved into the segments. Returns each mesh vertex's segment id (0: none).
std::vector<int> collectVertices(const geometry::TriangleMesh& mesh, BoundaryMode mode, SegmentSet& result,
                                 std::vector<std::vector<std::uint32_t>>& boundary) {
  std::vector<int> vertex_segment(mesh.vertices.size(), 0);
  for (auto& seg : result.segments)
    for (std::uint32_t t : seg.triangles)
      for (int k = 0; k < 3; ++k) {
        const auto v = static_cast<std::uint32_t>(mesh.triangles[t][k]);
        seg.vertices.push_back(v);
        vertex_segment[v] = seg.id;
      }
  if (mode == BoundaryMode::Edge) {
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      if (result.triangle_segment[t]) continue;
      for (int k = 0; k < 3; ++k) {
        const auto v = static_cast<std::uint32_t>(mesh.triangles[t][k]);
        if (vertex_segment[v]) boundary[vertex_segment[v] - 1].push_back(v);
      }
    }
  }
  for (std::size_t s = 0; s < result.segments.size(); ++s) {
    auto& seg = result.segments[s];
    std::sort(seg.vertices.begin(), seg.vertices.end());
    seg.vertices.erase(std::unique(seg.vertices.begin(), seg.vertices.end()), seg.vertices.end());
    auto& b = boundary[s];
    std::sort(b.begin(), b.end());
    b.erase(std::unique(b.begin(), b.end()), b.end());
    seg.boundary_vertices = std::move(b);
  }
  return vertex_segment;
}

// A segment touches the scan's border when one of its triangles has an edge no other
// triangle shares: such segments are often the rough rim of the scan, not a deformation.
// Only the segments' edges are counted, against every triangle's edges.
void markBorderSegments(const geometry::TriangleMesh& mesh, const std::vector<int>& vertex_segment, SegmentSet& result) {
  auto edgeKey = [&](std::uint32_t t, int k) {
    const auto& f = mesh.triangles[t];
    const std::uint64_t a0 = static_cast<std::uint32_t>(f[k]), b0 = static_cast<std::uint32_t>(f[(k + 1) % 3]);
    return std::min(a0, b0) << 32 | std::max(a0, b0);
  };
  std::vector<std::uint64_t> segment_edges;
  for (const auto& seg : result.segments)
    for (std::uint32_t t : seg.triangles)
      for (int k = 0; k < 3; ++k) segment_edges.push_back(edgeKey(t, k));
  std::sort(segment_edges.begin(), segment_edges.end());
  segment_edges.erase(std::unique(segment_edges.begin(), segment_edges.end()), segment_edges.end());
  std::vector<std::uint8_t> uses(segment_edges.size(), 0);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      // A segment's edge joins two of its vertices: an edge with an end outside every
      // segment is none (most of the mesh; saves the search).
      const auto& f = mesh.triangles[t];
      if (!vertex_segment[static_cast<std::size_t>(f[k])] || !vertex_segment[static_cast<std::size_t>(f[(k + 1) % 3])]) continue;
      const long e = indexOf(segment_edges, edgeKey(static_cast<std::uint32_t>(t), k));
      if (e >= 0 && uses[static_cast<std::size_t>(e)] < 2) ++uses[static_cast<std::size_t>(e)];
    }
  for (auto& seg : result.segments)
    for (std::uint32_t t : seg.triangles) {
      for (int k = 0; k < 3 && !seg.touches_mesh_border; ++k)
        seg.touches_mesh_border = uses[static_cast<std::size_t>(indexOf(segment_edges, edgeKey(t, k)))] == 1;
      if (seg.touches_mesh_border) break;
    }
}

}  // namespace

void neighbourKeys(std::uint64_t key, std::uint32_t cells, std::vector<std::uint64_t>& out) {
  out.clear();
  const analysis::CellCoord c = analysis::mortonDecode(key);
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (!dx && !dy && !dz) continue;
        const long x = static_cast<long>(c.x) + dx, y = static_cast<long>(c.y) + dy, z = static_cast<long>(c.z) + dz;
        if (x < 0 || y < 0 || z < 0 || x >= cells || y >= cells || z >= cells) continue;
        out.push_back(analysis::mortonEncode(static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y),
                                             static_cast<std::uint32_t>(z)));
      }
}

void BlobSegmentation::compute(SegmentSet& result) const {
  if (!mesh_ || mesh_->triangles.empty()) throw InputError("segmentation.blobs", "no mesh to segment");
  if (!analysis_) throw InputError("segmentation.blobs", "no octree analysis to segment");
  const analysis::OctreeAnalysisResult& a = *analysis_;
  const analysis::OctreeLevel* analysis_level = a.level(a.analysis_level);
  if (!analysis_level) throw InputError("segmentation.blobs", "the analysis has no level " + std::to_string(a.analysis_level));
  const int ls = level_ >= 0 ? level_ : std::max(0, a.analysis_level - level_offset_);
  if (ls > a.analysis_level)
    throw InputError("segmentation.blobs", "segmentation level " + std::to_string(ls) + " is finer than the analysis level " +
                                               std::to_string(a.analysis_level));
  const int shift = 3 * (a.analysis_level - ls);
  const std::uint32_t cells = 1u << ls;

  result = SegmentSet();
  result.analysis_level = a.analysis_level;
  result.level = ls;
  result.cell_size = a.cellSize(ls);

  const std::vector<std::uint64_t> voxels = featureVoxels(a, *analysis_level, shift);
  result.feature_voxels = voxels.size();
  result.triangle_segment.assign(mesh_->triangles.size(), 0);
  if (voxels.empty()) return;

  const std::vector<int> voxel_segment = groupVoxels(voxels, cells, result);
  std::vector<std::pair<std::uint64_t, int>> ring;
  if (boundary_mode_ == BoundaryMode::Ring) ring = ringVoxels(voxels, voxel_segment, cells);
  std::vector<std::vector<std::uint32_t>> boundary(result.segments.size());
  assignTriangles(*mesh_, a, ls, voxels, voxel_segment, ring, result, boundary);
  const std::vector<int> vertex_segment = collectVertices(*mesh_, boundary_mode_, result, boundary);
  markBorderSegments(*mesh_, vertex_segment, result);
}

}  // namespace dingdent::segmentation
