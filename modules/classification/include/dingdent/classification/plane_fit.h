#pragma once
// Least-squares plane through points (PCA: the normal is the direction of least variance).
#include <Eigen/Core>

#include <vector>

namespace dingdent::classification {

struct PlaneFit {
  bool valid = false;                               // at least 3 points, not all collinear
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // the points' centroid
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double rms = 0.0;             // root mean square distance of the points to the plane
  double robust_sigma = 0.0;    // 1.4826 x the median absolute distance: the noise, robust to a few far points
  double signedDistance(const Eigen::Vector3d& p) const { return (p - point).dot(normal); }
};

PlaneFit fitPlane(const std::vector<Eigen::Vector3d>& points);

}  // namespace dingdent::classification
