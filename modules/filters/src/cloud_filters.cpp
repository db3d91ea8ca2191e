#include "dingdent/filters/cloud_filters.h"

#include <pcl/filters/crop_box.h>
#include <pcl/filters/passthrough.h>
#include <pcl/filters/radius_outlier_removal.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/surface/mls.h>

#include <cmath>
#include <limits>

#include "dingdent/filters/normal_estimation.h"

namespace dingdent::filters {
namespace {
CloudConstPtr share(const Cloud& cloud) {
  // PCL filters take a shared pointer; alias the caller's cloud without owning it.
  return CloudConstPtr(&cloud, [](const Cloud*) {});
}
}  // namespace

CloudPtr cropBox(const Cloud& cloud, const Eigen::Vector3f& min, const Eigen::Vector3f& max, bool negative) {
  pcl::CropBox<pcl::PointNormal> filter;
  filter.setInputCloud(share(cloud));
  filter.setMin(Eigen::Vector4f(min.x(), min.y(), min.z(), 1.0f));
  filter.setMax(Eigen::Vector4f(max.x(), max.y(), max.z(), 1.0f));
  filter.setNegative(negative);
  auto out = std::make_shared<Cloud>();
  filter.filter(*out);
  return out;
}

CloudPtr passThrough(const Cloud& cloud, const std::string& field, float min, float max, bool negative) {
  pcl::PassThrough<pcl::PointNormal> filter;
  filter.setInputCloud(share(cloud));
  filter.setFilterFieldName(field);
  filter.setFilterLimits(min, max);
  filter.setNegative(negative);
  auto out = std::make_shared<Cloud>();
  filter.filter(*out);
  return out;
}

CloudPtr statisticalOutlierRemoval(const Cloud& cloud, int mean_k, double stddev_mul) {
  auto out = std::make_shared<Cloud>();
  if (cloud.size() <= static_cast<std::size_t>(mean_k)) {
    *out = cloud;  // too few points to judge; PCL would drop everything
    return out;
  }
  pcl::StatisticalOutlierRemoval<pcl::PointNormal> filter;
  filter.setInputCloud(share(cloud));
  filter.setMeanK(mean_k);
  filter.setStddevMulThresh(stddev_mul);
  filter.filter(*out);
  return out;
}

CloudPtr radiusOutlierRemoval(const Cloud& cloud, double radius, int min_neighbors) {
  pcl::RadiusOutlierRemoval<pcl::PointNormal> filter;
  filter.setInputCloud(share(cloud));
  filter.setRadiusSearch(radius);
  filter.setMinNeighborsInRadius(min_neighbors);
  auto out = std::make_shared<Cloud>();
  filter.filter(*out);
  return out;
}

CloudPtr voxelGrid(const Cloud& cloud, double leaf_size) {
  auto out = std::make_shared<Cloud>();
  if (cloud.empty()) return out;
  pcl::VoxelGrid<pcl::PointNormal> filter;
  filter.setInputCloud(share(cloud));
  const auto leaf = static_cast<float>(leaf_size);
  filter.setLeafSize(leaf, leaf, leaf);
  filter.filter(*out);
  // Averaged normals are no longer unit length; renormalise those that are not degenerate.
  for (auto& p : *out) {
    const float len = std::sqrt(p.normal_x * p.normal_x + p.normal_y * p.normal_y + p.normal_z * p.normal_z);
    if (len > 1e-6f && std::isfinite(len)) {
      p.normal_x /= len; p.normal_y /= len; p.normal_z /= len;
    }
  }
  return out;
}

CloudPtr movingLeastSquares(const Cloud& cloud, double search_radius, int polynomial_order,
                            const Eigen::Vector3f& viewpoint) {
  pcl::MovingLeastSquares<pcl::PointNormal, pcl::PointNormal> mls;
  mls.setInputCloud(share(cloud));
  mls.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointNormal>>());
  mls.setSearchRadius(search_radius);
  mls.setPolynomialOrder(polynomial_order);
  mls.setComputeNormals(true);
  auto out = std::make_shared<Cloud>();
  mls.process(*out);
  // MLS may leave NaN normals where a neighbourhood was too small: drop those points.
  auto finite = std::make_shared<Cloud>();
  finite->reserve(out->size());
  for (const auto& p : *out)
    if (std::isfinite(p.x) && std::isfinite(p.normal_x) && std::isfinite(p.normal_y) && std::isfinite(p.normal_z))
      finite->push_back(p);
  return orientNormalsToward(*finite, viewpoint);
}

}  // namespace dingdent::filters
