#include "dingdent/filters/range_tails.h"

#include <pcl/common/centroid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "neighbour_grid.h"
#include "neighbour_plane.h"
#include "sample_quantile.h"
#include "stride_sample.h"

namespace dingdent::filters {
namespace {

Eigen::Vector3d leastAxis(const Cloud& pts) {
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  Eigen::Vector4d centroid = Eigen::Vector4d::Zero();
  pcl::computeMeanAndCovarianceMatrix(pts, covariance, centroid);
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance).eigenvectors().col(0);
}

// The point's offset from its neighbours (`nn` as a k search gives them, the point itself
// first) along their plane's normal turned to g, from their coordinate-wise median rather than
// their centroid: another stray point among them does not move it. 0 when they span no plane.
double offsetFromNeighbours(const Cloud& pts, const std::vector<std::pair<float, int>>& nn, const Eigen::Vector3d& g) {
  const auto plane = detail::neighboursPlane(pts, nn);
  if (!plane) return 0.0;
  const Eigen::Vector3d normal = plane->normal.dot(g) < 0.0 ? Eigen::Vector3d(-plane->normal) : plane->normal;
  std::vector<double> c[3];
  for (std::size_t k = 1; k < nn.size(); ++k)
    for (int a = 0; a < 3; ++a) c[a].push_back(pts[static_cast<std::size_t>(nn[k].second)].getVector3fMap()[a]);
  const Eigen::Vector3d centre(detail::quantile(c[0], 0.5), detail::quantile(c[1], 0.5), detail::quantile(c[2], 0.5));
  return (pts[static_cast<std::size_t>(nn[0].second)].getVector3fMap().cast<double>() - centre).dot(normal);
}

}  // namespace

std::vector<Eigen::Vector3f> rangeTailSample(const Cloud& cloud, std::size_t max_points) {
  return detail::strideSample(cloud, max_points);
}

RangeTails readRangeTails(const std::vector<Eigen::Vector3f>& sample, const RangeTailSettings& settings) {
  RangeTails out;
  Cloud pts;
  pts.reserve(sample.size());
  for (const auto& p : sample) {
    pcl::PointNormal q{};
    q.getVector3fMap() = p;
    pts.push_back(q);
  }
  const int k = std::max(3, settings.neighbours) + 1;
  if (pts.size() < static_cast<std::size_t>(4 * k)) return out;
  const Eigen::Vector3d g = leastAxis(pts);
  const detail::NeighbourGrid grid(pts, detail::NeighbourGrid::cellForK(pts, k));
  std::vector<double> offset(pts.size(), 0.0);
  detail::parallelFor(static_cast<std::int64_t>(pts.size()), 0, [&](std::int64_t i) {
    thread_local std::vector<std::pair<float, int>> nn;
    grid.nearestK(pts[static_cast<std::size_t>(i)].data, k, nn);
    if (nn.size() == static_cast<std::size_t>(k)) offset[static_cast<std::size_t>(i)] = offsetFromNeighbours(pts, nn, g);
  });
  std::vector<double> magnitude(offset.size());
  for (std::size_t i = 0; i < offset.size(); ++i) magnitude[i] = std::abs(offset[i]);
  const double bound = settings.sigmas * 1.4826 * detail::quantile(magnitude, 0.5);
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
