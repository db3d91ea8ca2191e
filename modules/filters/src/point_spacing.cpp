#include "dingdent/filters/point_spacing.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <vector>

namespace dingdent::filters {

double meanPointSpacing(const Cloud& cloud, std::size_t sample) {
  if (cloud.size() < 2) return 0.0;
  auto xyz = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  xyz->resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) xyz->points[i].getVector3fMap() = cloud[i].getVector3fMap();
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(xyz);
  const std::size_t stride = std::max<std::size_t>(1, cloud.size() / std::max<std::size_t>(1, sample));
  std::vector<int> idx(2);
  std::vector<float> d2(2);
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < cloud.size(); i += stride) {
    // k = 2: the point itself, then its nearest neighbour. Exact duplicates give 0, which
    // is the truth about such a cloud's spacing and is kept.
    if (tree.nearestKSearch(xyz->points[i], 2, idx, d2) == 2) {
      sum += std::sqrt(static_cast<double>(d2[1]));
      ++n;
    }
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}

}  // namespace dingdent::filters
