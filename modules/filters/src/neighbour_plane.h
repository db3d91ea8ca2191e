#pragma once
// The least-squares plane of a point's nearest neighbours, as the sparse-patch rescue
// (cloud_filters.cpp) and the scan's white noise (scan_noise.cpp) both read it. Internal to the
// filters module.
#include <pcl/common/centroid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Eigenvalues>

#include <optional>
#include <utility>
#include <vector>

#include "dingdent/geometry/cloud_fwd.h"

namespace dingdent::filters::detail {

struct NeighbourPlane {
  Eigen::Vector3d centroid;
  Eigen::Vector3d normal;
  // The distance of p from the plane.
  double distance(const Eigen::Vector3d& p) const { return std::abs(normal.dot(p - centroid)); }
};

// The plane of the neighbours `nn` of a point, as a k search returns them (the first, the point
// itself, left out): their centroid and least principal direction. None for fewer than 3 of
// them or when they lie on a line (no plane is theirs).
inline std::optional<NeighbourPlane> neighboursPlane(const Cloud& cloud, const std::vector<std::pair<float, int>>& nn) {
  if (nn.size() < 4) return std::nullopt;
  pcl::Indices neighbours;
  neighbours.reserve(nn.size() - 1);
  for (std::size_t k = 1; k < nn.size(); ++k) neighbours.push_back(nn[k].second);
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  Eigen::Vector4d centroid = Eigen::Vector4d::Zero();
  if (pcl::computeMeanAndCovarianceMatrix(cloud, neighbours, covariance, centroid) < 3) return std::nullopt;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(covariance);  // ascending eigenvalues
  if (!(eig.eigenvalues()(1) > 0.0)) return std::nullopt;
  return NeighbourPlane{centroid.head<3>(), eig.eigenvectors().col(0)};
}

}  // namespace dingdent::filters::detail
