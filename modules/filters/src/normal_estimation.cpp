#include "dingdent/filters/normal_estimation.h"

#include <pcl/common/centroid.h>
#include <pcl/common/common.h>
#include <pcl/features/normal_3d.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "dingdent/common/parallel.h"
#include "neighbour_grid.h"

namespace dingdent::filters {

CloudPtr estimateNormals(const Cloud& cloud, const NormalEstimationSettings& settings,
                         const Eigen::Vector3f& viewpoint, std::size_t* dropped) {
  auto input = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  input->resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) input->points[i].getVector3fMap() = cloud[i].getVector3fMap();

  pcl::PointCloud<pcl::Normal> normals;
  if (settings.radius > 0.0) {
    // pcl::NormalEstimationOMP with a radius, step for step: the same neighbours in the same
    // order (sorted by squared distance, then index, as its k-d tree returns them), the same
    // covariance, eigen solution and flip, so the same normals; the radius searches run on a
    // grid, much faster than the tree's.
    const detail::NeighbourGrid grid(cloud, detail::NeighbourGrid::cellForRadius(settings.radius));
    const auto r2 = static_cast<float>(settings.radius * settings.radius);  // as KdTreeFLANN squares it
    const float vx = viewpoint.x(), vy = viewpoint.y(), vz = viewpoint.z();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    normals.resize(cloud.size());
    for (auto& n : normals) n.normal_x = n.normal_y = n.normal_z = n.curvature = nan;  // non-finite points stay NaN
    grid.radiusForAll(r2, settings.threads, [&](int i, const std::vector<std::pair<float, int>>& nn) {
      thread_local pcl::Indices nn_indices;
      auto& out = normals[static_cast<std::size_t>(i)];
      nn_indices.resize(nn.size());
      for (std::size_t j = 0; j < nn.size(); ++j) nn_indices[j] = nn[j].second;
      Eigen::Vector4f n;
      if (nn_indices.empty() || !pcl::computePointNormal(*input, nn_indices, n, out.curvature)) {
        out.normal_x = out.normal_y = out.normal_z = out.curvature = nan;
        return;
      }
      out.normal_x = n[0];
      out.normal_y = n[1];
      out.normal_z = n[2];
      pcl::flipNormalTowardsViewpoint((*input)[static_cast<std::size_t>(i)], vx, vy, vz, out.normal_x, out.normal_y, out.normal_z);
    });
  } else {
    pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> estimator(static_cast<unsigned>(threadCount(settings.threads)));
    estimator.setInputCloud(input);
    estimator.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
    estimator.setKSearch(settings.k > 0 ? settings.k : 16);
    estimator.setViewPoint(viewpoint.x(), viewpoint.y(), viewpoint.z());
    estimator.compute(normals);
  }

  auto out = std::make_shared<Cloud>();
  out->reserve(cloud.size());
  std::size_t lost = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& n = normals[i];
    if (!std::isfinite(n.normal_x) || !std::isfinite(n.normal_y) || !std::isfinite(n.normal_z)) {
      ++lost;
      continue;
    }
    pcl::PointNormal p = cloud[i];
    p.normal_x = n.normal_x; p.normal_y = n.normal_y; p.normal_z = n.normal_z;
    p.curvature = n.curvature;
    out->push_back(p);
  }
  if (dropped) *dropped = lost;
  // setViewPoint already flips toward the viewpoint; doing it once more costs nothing and
  // keeps the guarantee independent of PCL's internals.
  return orientNormalsToward(*out, viewpoint);
}

CloudPtr orientNormalsToward(const Cloud& cloud, const Eigen::Vector3f& viewpoint) {
  auto out = std::make_shared<Cloud>(cloud);
  for (auto& p : *out) {
    const Eigen::Vector3f to_view = viewpoint - p.getVector3fMap();
    if (p.getNormalVector3fMap().dot(to_view) < 0.0f) p.getNormalVector3fMap() *= -1.0f;
  }
  return out;
}

Eigen::Vector3f heuristicViewpoint(const Cloud& cloud) {
  if (cloud.empty()) return Eigen::Vector3f(0, 0, 1);
  // Zero, not uninitialised, when PCL finds no finite point to average.
  Eigen::Vector4f centroid = Eigen::Vector4f::Zero();
  Eigen::Matrix3f covariance = Eigen::Matrix3f::Zero();
  pcl::computeMeanAndCovarianceMatrix(cloud, covariance, centroid);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> solver(covariance);
  Eigen::Vector3f axis = solver.eigenvectors().col(0);  // smallest eigenvalue first
  // Pick the sign by the first axis (z, then x, then y) on which it has a clear component.
  const int order[3] = {2, 0, 1};
  for (int k : order) {
    if (std::abs(axis[k]) > 0.1f) {
      if (axis[k] < 0.0f) axis = -axis;
      break;
    }
  }
  pcl::PointNormal min_pt, max_pt;
  pcl::getMinMax3D(cloud, min_pt, max_pt);
  const float diagonal = (max_pt.getVector3fMap() - min_pt.getVector3fMap()).norm();
  return centroid.head<3>() + axis * (2.0f * std::max(diagonal, 1.0f));
}

}  // namespace dingdent::filters
