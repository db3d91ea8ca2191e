#pragma once
// The size of a deformation from its half-depth footprint, shared by both classifiers.
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <algorithm>
#include <utility>
#include <vector>

namespace dingdent::classification {

// The footprint's extents along its in-plane principal axes, as (major, minor), major >= minor.
// Each sample stands for a patch about one mesh edge across, so the footprint reaches half an
// edge beyond its outermost samples on either side (a deformation sampled by a single point is
// one edge wide, not zero).
inline std::pair<double, double> footprintExtents(const std::vector<Eigen::Vector2d>& flat, double mean_edge) {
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
  double a = hi1 - lo1 + mean_edge, b = hi2 - lo2 + mean_edge;
  if (b > a) std::swap(a, b);
  return {a, b};
}

// Twice the half-depth footprint's extents, as (width, height) with width >= height: twice the
// full width at half depth, a cosine bell's diameter.
inline std::pair<double, double> footprintDiameters(const std::vector<Eigen::Vector2d>& flat, double mean_edge) {
  const auto [a, b] = footprintExtents(flat, mean_edge);
  return {2.0 * a, 2.0 * b};
}

// The diameters of the cosine bell whose footprint at `level` (a share of its depth, in (0, 1))
// has the extents of `flat`: a bell of radius R stands above level f within R acos(2f - 1) / pi
// of its centre. At half depth, footprintDiameters. Lower, the estimate depends less on the
// profile: a Gaussian (sigma a third of its radius) reads 0.78 x its diameter at half depth and
// 0.85 x at a fifth of its depth, a hammer blow 1.25 x and 1.04 x, a flat bottom 1.47 x and 1.22 x.
inline std::pair<double, double> bellDiameters(const std::vector<Eigen::Vector2d>& flat, double mean_edge, double level) {
  const auto [a, b] = footprintExtents(flat, mean_edge);
  const double per_extent = M_PI / std::acos(std::clamp(2.0 * level - 1.0, -0.999, 0.999));
  return {per_extent * a, per_extent * b};
}

}  // namespace dingdent::classification
