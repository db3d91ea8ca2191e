#pragma once
// The size of a deformation from its half-depth footprint, shared by both classifiers.
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <utility>
#include <vector>

namespace dingdent::classification {

// Twice the footprint's extents along its in-plane principal axes, as (width, height) with
// width >= height: twice the full width at half depth, a cosine bell's diameter. Each sample
// stands for a patch about one mesh edge across, so the footprint reaches half an edge beyond
// its outermost samples on either side (a deformation sampled by a single point is one edge
// wide, not zero).
inline std::pair<double, double> footprintDiameters(const std::vector<Eigen::Vector2d>& flat, double mean_edge) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& q : flat) mean += q;
  mean /= static_cast<double>(std::max<std::size_t>(1, flat.size()));
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& q : flat) cov += (q - mean) * (q - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> pca(cov);
  const Eigen::Vector2d major = pca.eigenvectors().col(1), minor = pca.eigenvectors().col(0);
  double lo1 = 1e300, hi1 = -1e300, lo2 = 1e300, hi2 = -1e300;
  for (const auto& q : flat) {
    lo1 = std::min(lo1, q.dot(major)); hi1 = std::max(hi1, q.dot(major));
    lo2 = std::min(lo2, q.dot(minor)); hi2 = std::max(hi2, q.dot(minor));
  }
  double width = 2.0 * (hi1 - lo1 + mean_edge), height = 2.0 * (hi2 - lo2 + mean_edge);
  if (height > width) std::swap(width, height);
  return {width, height};
}

}  // namespace dingdent::classification
