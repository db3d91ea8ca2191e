#pragma once
// Baseline 2, a surface-defect map: the distance of every vertex from a smooth reference
// surface, a local quadric z = q(x, y) fitted (in the neighbourhood's PCA frame) over a
// radius larger than the largest expected deformation, refitted twice without the points
// beyond 2.5 robust sigmas so a deformation does not pull its own reference; a robust noise
// estimate (1.4826 MAD of all residuals), vertices beyond k sigma flagged, clustered per sign
// (Euclidean), each cluster a segment. The approach of Doring et al. 2004 and of commercial
// surface-defect maps. Quadrics are fitted at the centres of a grid of cells (fit radius / 4)
// and each vertex measured against its cell's quadric.
#include <cstddef>
#include <memory>
#include <utility>

#include "dingdent/geometry/triangle_mesh.h"
#include "dingdent/segmentation/segment_set.h"

namespace dingdent::geometry {
struct VertexAdjacency;
}

namespace dingdent::baselines {

struct ResidualStats {
  double fit_radius_mm = 0.0;
  std::size_t fits = 0;
  double noise_sigma_mm = 0.0, threshold_mm = 0.0;
  std::size_t flagged = 0, clusters = 0;
};

class ResidualDetector {
public:
  void setInputMesh(const geometry::TriangleMesh::ConstPtr& mesh) { mesh_ = mesh; }
  void setFitRadius(double mm) { fit_radius_mm_ = mm; }
  void setThresholdSigmas(double k) { k_ = k; }
  void setMinDepth(double mm) { min_depth_mm_ = mm; }           // flagged only if also this deep
  void setClusterTolerance(double mm) { tolerance_mm_ = mm; }   // <= 0: 2 mean edges
  void setMinClusterSize(std::size_t points) { min_points_ = points; }
  void setMaxFitPoints(std::size_t points) { max_fit_points_ = points; }
  void setRingSteps(int steps) { ring_steps_ = steps; }
  // The input mesh's vertex adjacency, when the caller has it; otherwise built for the segments.
  void setAdjacency(std::shared_ptr<const geometry::VertexAdjacency> adjacency) { adjacency_ = std::move(adjacency); }

  void compute(segmentation::SegmentSet& out);
  const ResidualStats& stats() const { return stats_; }
  // Signed residual per vertex (along the local reference's outward normal), after compute().
  const std::vector<double>& residuals() const { return residuals_; }

private:
  geometry::TriangleMesh::ConstPtr mesh_;
  double fit_radius_mm_ = 50.0;
  double k_ = 4.0;
  double min_depth_mm_ = 0.0;
  double tolerance_mm_ = 0.0;
  std::size_t min_points_ = 10;
  std::size_t max_fit_points_ = 600;
  int ring_steps_ = 3;
  std::shared_ptr<const geometry::VertexAdjacency> adjacency_;
  ResidualStats stats_;
  std::vector<double> residuals_;
};

}  // namespace dingdent::baselines
