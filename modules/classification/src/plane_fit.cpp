#include "dingdent/classification/plane_fit.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace dingdent::classification {

PlaneFit fitPlane(const std::vector<Eigen::Vector3d>& points) {
  PlaneFit fit;
  if (points.size() < 3) return fit;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) {
    const Eigen::Vector3d d = p - mean;
    cov += d * d.transpose();
  }
  cov /= static_cast<double>(points.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  const Eigen::Vector3d ev = solver.eigenvalues();  // ascending
  // Collinear (or coincident) points do not define a plane.
  if (!(ev[1] > 1e-12 * std::max(1.0, ev[2]))) return fit;
  fit.valid = true;
  fit.point = mean;
  fit.normal = solver.eigenvectors().col(0).normalized();
  std::vector<double> dist(points.size());
  double sum2 = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    dist[i] = std::abs(fit.signedDistance(points[i]));
    sum2 += dist[i] * dist[i];
  }
  fit.rms = std::sqrt(sum2 / static_cast<double>(points.size()));
  auto mid = dist.begin() + static_cast<long>(dist.size() / 2);
  std::nth_element(dist.begin(), mid, dist.end());
  fit.robust_sigma = 1.4826 * *mid;
  return fit;
}

}  // namespace dingdent::classification
