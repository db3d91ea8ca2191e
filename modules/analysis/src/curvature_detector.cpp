#include "dingdent/analysis/curvature_detector.h"

#include <pcl/features/normal_3d.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <cmath>

#include "dingdent/analysis/robust_statistics.h"
#include "dingdent/common/error.h"

namespace dingdent::analysis {

void CurvatureDetector::compute(std::vector<std::uint32_t>& flagged) {
  if (!mesh_ || mesh_->vertices.empty()) throw InputError("analysis.curvature", "needs a non-empty mesh");
  if (!(radius_mm_ > 0.0)) throw InputError("analysis.curvature", "radius must be positive");
  const geometry::TriangleMesh& mesh = *mesh_;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) cloud->push_back(pcl::PointXYZ(v.x(), v.y(), v.z()));
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(cloud);
  ne.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
  ne.setRadiusSearch(radius_mm_);
  pcl::PointCloud<pcl::Normal> normals;
  ne.compute(normals);

  std::vector<double> curvature(normals.size());
  for (std::size_t i = 0; i < normals.size(); ++i) curvature[i] = normals[i].curvature;  // NaN: too few neighbours
  const RobustSpread spread = robustSpread(curvature);
  stats_ = {};
  stats_.radius_mm = radius_mm_;
  stats_.median = spread.median;
  stats_.sigma = spread.sigma;
  stats_.threshold = spread.median + k_ * spread.sigma;
  flagged.clear();
  for (std::size_t i = 0; i < curvature.size(); ++i)
    if (std::isfinite(curvature[i]) && curvature[i] > stats_.threshold) flagged.push_back(static_cast<std::uint32_t>(i));
  stats_.flagged = flagged.size();
}

}  // namespace dingdent::analysis
