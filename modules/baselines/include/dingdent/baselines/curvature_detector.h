#pragma once
// Baseline 1, what a PCL user would write: per-vertex surface variation (PCL's
// NormalEstimation curvature, lambda0 / (lambda0 + lambda1 + lambda2) of the neighbourhood's
// covariance) at the operator's scale, a robust threshold (median + k x 1.4826 MAD over the
// panel), Euclidean clustering of the flagged vertices, each cluster a segment.
#include <cstddef>

#include "dingdent/geometry/triangle_mesh.h"
#include "dingdent/segmentation/segment_set.h"

namespace dingdent::baselines {

struct CurvatureStats {
  double radius_mm = 0.0;
  double median = 0.0, sigma = 0.0, threshold = 0.0;
  std::size_t flagged = 0, clusters = 0;
};

class CurvatureDetector {
public:
  void setInputMesh(const geometry::TriangleMesh::ConstPtr& mesh) { mesh_ = mesh; }
  void setRadius(double mm) { radius_mm_ = mm; }                 // neighbourhood radius
  void setThresholdSigmas(double k) { k_ = k; }
  void setClusterTolerance(double mm) { tolerance_mm_ = mm; }   // <= 0: 2 mean edges
  void setMinClusterSize(std::size_t points) { min_points_ = points; }
  void setRingSteps(int steps) { ring_steps_ = steps; }

  void compute(segmentation::SegmentSet& out);
  const CurvatureStats& stats() const { return stats_; }

private:
  geometry::TriangleMesh::ConstPtr mesh_;
  double radius_mm_ = 2.5;
  double k_ = 4.0;
  double tolerance_mm_ = 0.0;
  std::size_t min_points_ = 10;
  int ring_steps_ = 3;
  CurvatureStats stats_;
};

}  // namespace dingdent::baselines
