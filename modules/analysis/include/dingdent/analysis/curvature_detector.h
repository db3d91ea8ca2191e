#pragma once
// Baseline 1, what a PCL user would write: per-vertex surface variation (PCL's
// NormalEstimation curvature, lambda0 / (lambda0 + lambda1 + lambda2) of the neighbourhood's
// covariance) at the operator's scale, a robust threshold (median + k x 1.4826 MAD over the
// panel). The flagged vertices become segments in segmentation/vertex_clusters.h (Euclidean
// clusters), as the analysis.curvature stage does.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dingdent/geometry/triangle_mesh.h"

namespace dingdent::analysis {

struct CurvatureStats {
  double radius_mm = 0.0;
  double median = 0.0, sigma = 0.0, threshold = 0.0;
  std::size_t flagged = 0;
};

class CurvatureDetector {
public:
  void setInputMesh(const geometry::TriangleMesh::ConstPtr& mesh) { mesh_ = mesh; }
  void setRadius(double mm) { radius_mm_ = mm; }                 // neighbourhood radius
  void setThresholdSigmas(double k) { k_ = k; }

  // The flagged vertices, ascending.
  void compute(std::vector<std::uint32_t>& flagged);
  const CurvatureStats& stats() const { return stats_; }

private:
  geometry::TriangleMesh::ConstPtr mesh_;
  double radius_mm_ = 2.5;
  double k_ = 4.0;
  CurvatureStats stats_;
};

}  // namespace dingdent::analysis
