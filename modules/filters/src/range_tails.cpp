#include "dingdent/filters/range_tails.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "stride_sample.h"

namespace dingdent::filters {
namespace {

Eigen::Vector3d leastAxis(const pcl::PointCloud<pcl::PointXYZ>& pts) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p.getVector3fMap().cast<double>();
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) {
    const Eigen::Vector3d d = p.getVector3fMap().cast<double>() - mean;
    scatter += d * d.transpose();
  }
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().col(0);
}

double median(std::vector<double>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// The point's offset from its neighbours (found[0] is the point itself) along their plane's
// normal, the normal turned to g.
double offsetFromNeighbours(const pcl::PointCloud<pcl::PointXYZ>& pts, const std::vector<int>& found, const Eigen::Vector3d& g) {
  const std::size_t n = found.size() - 1;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t k = 1; k <= n; ++k) mean += pts[static_cast<std::size_t>(found[k])].getVector3fMap().cast<double>();
  mean /= static_cast<double>(n);
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  std::vector<double> c[3];
  for (std::size_t k = 1; k <= n; ++k) {
    const Eigen::Vector3d q = pts[static_cast<std::size_t>(found[k])].getVector3fMap().cast<double>();
    scatter += (q - mean) * (q - mean).transpose();
    for (int a = 0; a < 3; ++a) c[a].push_back(q[a]);
  }
  Eigen::Vector3d normal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().col(0);
  if (normal.dot(g) < 0.0) normal = -normal;
  const Eigen::Vector3d centre(median(c[0]), median(c[1]), median(c[2]));
  return (pts[static_cast<std::size_t>(found[0])].getVector3fMap().cast<double>() - centre).dot(normal);
}

}  // namespace

std::vector<Eigen::Vector3f> rangeTailSample(const Cloud& cloud, std::size_t max_points) {
  return detail::strideSample(cloud, max_points);
}

RangeTails readRangeTails(const std::vector<Eigen::Vector3f>& sample, const RangeTailSettings& settings) {
  RangeTails out;
  auto pts = pcl::PointCloud<pcl::PointXYZ>::Ptr(new pcl::PointCloud<pcl::PointXYZ>);
  pts->reserve(sample.size());
  for (const auto& p : sample) pts->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  const int k = std::max(3, settings.neighbours) + 1;
  if (pts->size() < static_cast<std::size_t>(4 * k)) return out;
  const Eigen::Vector3d g = leastAxis(*pts);
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(pts);
  std::vector<double> offset(pts->size(), 0.0);
#pragma omp parallel for schedule(static)
  for (long i = 0; i < static_cast<long>(pts->size()); ++i) {
    std::vector<int> found;
    std::vector<float> d2;
    if (tree.nearestKSearch((*pts)[static_cast<std::size_t>(i)], k, found, d2) < k) continue;
    offset[static_cast<std::size_t>(i)] = offsetFromNeighbours(*pts, found, g);
  }
  std::vector<double> magnitude(offset.size());
  for (std::size_t i = 0; i < offset.size(); ++i) magnitude[i] = std::abs(offset[i]);
  const double bound = settings.sigmas * 1.4826 * median(magnitude);
  if (!(bound > 0.0)) return out;
  for (double o : offset) {
    out.along += o > bound ? 1 : 0;
    out.against += o < -bound ? 1 : 0;
  }
  const std::size_t larger = std::max(out.along, out.against), smaller = std::min(out.along, out.against);
  out.decided = out.along + out.against >= settings.min_points && static_cast<double>(larger) >= settings.min_ratio * static_cast<double>(smaller);
  // The errors lie behind the surface: the outside is away from the larger tail.
  out.outside = (out.against > out.along ? g : Eigen::Vector3d(-g)).cast<float>();
  return out;
}

std::string RangeTails::describe() const {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, "%zu of the points well off their neighbours' plane lie on one side, %zu on the other",
                std::max(along, against), std::min(along, against));
  return buffer;
}

}  // namespace dingdent::filters
