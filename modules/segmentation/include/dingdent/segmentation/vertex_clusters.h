#pragma once
// From flagged mesh vertices (analysis.residual, analysis.curvature) to segments the
// classification stages understand: Euclidean clustering of the flagged vertices (what PCL's
// EuclideanClusterExtraction gives, on a grid where it can), then per cluster
// its triangles (those with at least two vertices in it), their vertices, and the ring of
// vertices around it (a few mesh-edge steps outside) for the reference surface.
#include <cstdint>
#include <vector>

#include "dingdent/geometry/triangle_mesh.h"
#include "dingdent/segmentation/segment_set.h"

namespace dingdent::geometry {
struct VertexAdjacency;
}

namespace dingdent::segmentation {

// Clusters of vertex indices (each ascending), largest first; clusters smaller than
// min_points are dropped.
std::vector<std::vector<std::uint32_t>> clusterVertices(const geometry::TriangleMesh& mesh, const std::vector<std::uint32_t>& flagged,
                                                        double tolerance_mm, std::size_t min_points);

// clusterVertices of each set on its own (one set per sign: a ding beside a dent stays two
// segments), all clusters together largest first, ties by their smallest vertex.
std::vector<std::vector<std::uint32_t>> clusterVertexSets(const geometry::TriangleMesh& mesh,
                                                          const std::vector<std::vector<std::uint32_t>>& sets,
                                                          double tolerance_mm, std::size_t min_points);

// ring_steps: how many mesh-edge steps outside a segment its surrounding points reach.
// Segment ids are 1-based in cluster order; clusters left without a triangle are dropped.
// adjacency: the mesh's vertex adjacency when the caller has it (geometry::buildVertexAdjacency
// of these triangles); null: built here.
SegmentSet segmentsFromClusters(const geometry::TriangleMesh& mesh,
                                              const std::vector<std::vector<std::uint32_t>>& clusters, int ring_steps,
                                              const geometry::VertexAdjacency* adjacency = nullptr);

}  // namespace dingdent::segmentation
