#include "dingdent/filters/cloud_filters.h"

#include <pcl/common/centroid.h>
#include <pcl/common/common.h>
#include <pcl/common/io.h>
#include <pcl/common/point_tests.h>
#include <pcl/filters/crop_box.h>
#include <pcl/filters/passthrough.h>
#include <pcl/filters/radius_outlier_removal.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/surface/mls.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <optional>
#include <unordered_map>

#include "dingdent/filters/normal_estimation.h"
#include "bulk_range.h"
#include "neighbour_plane.h"
#include "neighbour_grid.h"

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

namespace {
// The mean distance from point i to its mean_k nearest neighbours (the first of the k + 1 is i).
double meanNeighbourDistance(const detail::NeighbourGrid& grid, const Cloud& cloud, std::size_t i, int mean_k,
                             std::vector<std::pair<float, int>>& nn) {
  grid.nearestK(cloud[i].data, mean_k + 1, nn);
  double sum = 0.0;
  for (std::size_t k = 1; k < nn.size(); ++k) sum += std::sqrt(static_cast<double>(nn[k].first));
  return nn.size() > 1 ? sum / static_cast<double>(nn.size() - 1) : 0.0;
}

// Point `at` lies in its neighbours' plane: within half its mean distance `own` to them. A point
// h above that plane with neighbours s away laterally has a mean distance of about
// sqrt(h^2 + s^2): the test passes for h up to 0.58 s, so a mixed pixel or a stray point more
// than about half a spacing off the surface is no sparse patch's point, even among other such
// points (the chapter's raw door has a cluster of them, each other's neighbours).
bool inPlane(const detail::NeighbourPlane& plane, const Eigen::Vector3d& at, double own) {
  return plane.distance(at) <= 0.5 * own;
}

// The direction the scanner looks along at a point: from the viewpoint when known, else along
// the cloud's least principal axis (a panel's mean normal, seen from far away).
class LineOfSight {
 public:
  LineOfSight(const Cloud& cloud, const std::optional<Eigen::Vector3f>& viewpoint) {
    if (viewpoint) {
      viewpoint_ = viewpoint->cast<double>();
      return;
    }
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    Eigen::Vector4d centroid = Eigen::Vector4d::Zero();
    if (pcl::computeMeanAndCovarianceMatrix(cloud, covariance, centroid) >= 3)
      axis_ = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance).eigenvectors().col(0);
  }
  // |cos| of the angle between a surface normal at `at` and the line of sight there.
  double cosIncidence(const Eigen::Vector3d& at, const Eigen::Vector3d& normal) const {
    const Eigen::Vector3d sight = viewpoint_ ? Eigen::Vector3d((at - *viewpoint_).normalized()) : axis_;
    return std::abs(sight.dot(normal));
  }

 private:
  std::optional<Eigen::Vector3d> viewpoint_;
  Eigen::Vector3d axis_ = Eigen::Vector3d::UnitZ();
};

// Of the points the global test drops, those lying no farther from their neighbours than
// rescue.ratio x the median of the neighbours' own mean distances: a patch the scanner sampled
// sparsely (a dark or glossy spot: 0.3 of the points kept puts them 1.8x as far apart) is
// surface, while a stray point or a mixed pixel millimetres off it lies farther from its
// neighbours than they lie from theirs; and in their plane (inPlane), seen within
// rescue.max_incidence_deg of head-on.
// `grid`: the cloud's neighbour grid; `distance`: the mean distance per point when known (else
// computed here, once per point).
std::vector<int> locallyConsistent(const Cloud& cloud, const detail::NeighbourGrid& grid, const std::vector<int>& dropped,
                                   int mean_k, const SparsePatchRescue& rescue, const std::vector<float>* distance) {
  std::vector<int> rescued;
  if (dropped.empty() || !(rescue.ratio > 0.0)) return rescued;
  const LineOfSight sight(cloud, rescue.viewpoint);
  const double min_cos = std::cos(std::clamp(rescue.max_incidence_deg, 0.0, 90.0) * M_PI / 180.0) - 1e-12;
  std::unordered_map<std::size_t, double> measured;  // without `distance`: the ones computed
  std::vector<std::pair<float, int>> nn, nn2;
  const auto meanDistance = [&](std::size_t j) {
    if (distance) return static_cast<double>((*distance)[j]);
    const auto it = measured.find(j);
    return it != measured.end() ? it->second : measured[j] = meanNeighbourDistance(grid, cloud, j, mean_k, nn2);
  };
  std::vector<double> around;
  for (int i : dropped) {
    const auto at = static_cast<std::size_t>(i);
    if (!pcl::isFinite(cloud[at])) continue;
    const double own = meanDistance(at);
    grid.nearestK(cloud[at].data, mean_k + 1, nn);
    around.clear();
    for (std::size_t k = 1; k < nn.size(); ++k) around.push_back(meanDistance(static_cast<std::size_t>(nn[k].second)));
    if (around.empty()) continue;
    auto mid = around.begin() + static_cast<long>(around.size() / 2);
    std::nth_element(around.begin(), mid, around.end());
    if (own > rescue.ratio * *mid) continue;
    const auto plane = detail::neighboursPlane(cloud, nn);
    const Eigen::Vector3d point = cloud[at].getVector3fMap().cast<double>();
    if (plane && inPlane(*plane, point, own) && sight.cosIncidence(point, plane->normal) >= min_cos) rescued.push_back(i);
  }
  return rescued;
}

// `dropped` (ascending) without `rescued` (ascending, a subset of it).
std::vector<int> withoutRescued(const std::vector<int>& dropped, const std::vector<int>& rescued) {
  std::vector<int> out;
  out.reserve(dropped.size() - std::min(dropped.size(), rescued.size()));
  std::set_difference(dropped.begin(), dropped.end(), rescued.begin(), rescued.end(), std::back_inserter(out));
  return out;
}

// The cloud without the points `dropped` (ascending).
CloudPtr withoutPoints(const Cloud& cloud, const std::vector<int>& dropped) {
  pcl::Indices kept;
  kept.reserve(cloud.size() - std::min(cloud.size(), dropped.size()));
  std::size_t next = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (next < dropped.size() && static_cast<std::size_t>(dropped[next]) == i) {
      ++next;
      continue;
    }
    kept.push_back(static_cast<int>(i));
  }
  auto out = std::make_shared<Cloud>();
  pcl::copyPointCloud(cloud, kept, *out);
  return out;
}

// statisticalOutliers on an unorganized cloud, with its neighbour grid (below).
std::vector<int> statisticalOutliersOnGrid(const Cloud& cloud, const detail::NeighbourGrid& grid, int mean_k,
                                          double stddev_mul, const std::function<void(double)>& progress,
                                          const SparsePatchRescue& rescue);
}  // namespace

std::vector<int> statisticalOutliers(const Cloud& cloud, int mean_k, double stddev_mul,
                                    const std::function<void(double)>& progress, const SparsePatchRescue& rescue) {
  if (cloud.size() <= static_cast<std::size_t>(mean_k)) return {};  // too few to judge; PCL would drop all
  if (cloud.isOrganized()) {  // PCL searches an organized cloud differently (OrganizedNeighbor)
    pcl::StatisticalOutlierRemoval<pcl::PointNormal> filter(true);
    filter.setInputCloud(share(cloud));
    filter.setMeanK(mean_k);
    filter.setStddevMulThresh(stddev_mul);
    pcl::Indices kept;  // the verdict only: no copy of the points
    filter.filter(kept);
    std::vector<int> dropped(filter.getRemovedIndices()->begin(), filter.getRemovedIndices()->end());
    std::sort(dropped.begin(), dropped.end());
    if (dropped.empty() || !(rescue.ratio > 0.0)) return dropped;
    const detail::NeighbourGrid grid(cloud, detail::NeighbourGrid::cellForK(cloud, mean_k + 1));
    return withoutRescued(dropped, locallyConsistent(cloud, grid, dropped, mean_k, rescue, nullptr));
  }
  const detail::NeighbourGrid grid(cloud, detail::NeighbourGrid::cellForK(cloud, mean_k + 1));
  return statisticalOutliersOnGrid(cloud, grid, mean_k, stddev_mul, progress, rescue);
}

namespace {
std::vector<int> statisticalOutliersOnGrid(const Cloud& cloud, const detail::NeighbourGrid& grid, int mean_k,
                                          double stddev_mul, const std::function<void(double)>& progress,
                                          const SparsePatchRescue& rescue) {
  // pcl::StatisticalOutlierRemoval's arithmetic, step for step (so the same points go), with
  // its k-d tree's k searches done on a grid in parallel: the same distances, sooner.
  const int searcher_k = mean_k + 1;  // the first neighbour is the point itself
  std::vector<float> distances(cloud.size(), 0.0f);  // 0 for a non-finite point, as in PCL
  std::vector<unsigned char> valid(cloud.size(), 0);
  // Progress in steps of 16 Ki points per thread: an atomic add per point would be contended.
  std::atomic<std::size_t> judged{0};
  const double total = static_cast<double>(std::max<std::size_t>(grid.size(), 1));
  grid.nearestKDistancesForAll(searcher_k, 0, [&](int i, const std::vector<float>& nn) {
    if (progress) {
      thread_local std::size_t since_report = 0;
      if (++since_report == 16384) {
        progress(static_cast<double>(judged += since_report) / total);
        since_report = 0;
      }
    }
    if (nn.empty()) return;
    double dist_sum = 0.0;  // ascending, as the tree returns them
    for (std::size_t k = 1; k < nn.size(); ++k) dist_sum += std::sqrt(static_cast<double>(nn[k]));
    distances[static_cast<std::size_t>(i)] = static_cast<float>(dist_sum / mean_k);
    valid[static_cast<std::size_t>(i)] = 1;
  });
  int valid_distances = 0;
  for (unsigned char v : valid) valid_distances += v;
  double sum = 0.0, sq_sum = 0.0;
  for (const float distance : distances) {
    sum += distance;
    const float squared = distance * distance;  // in float, as PCL squares it
    sq_sum += squared;
  }
  const double mean = sum / static_cast<double>(valid_distances);
  const double variance = (sq_sum - sum * sum / static_cast<double>(valid_distances)) / (static_cast<double>(valid_distances) - 1);
  const double threshold = mean + stddev_mul * std::sqrt(variance);
  std::vector<int> dropped;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (distances[i] > threshold) dropped.push_back(static_cast<int>(i));
  return withoutRescued(dropped, locallyConsistent(cloud, grid, dropped, mean_k, rescue, &distances));
}

// offNeighboursPlane with the cloud's neighbour grid.
std::vector<int> offNeighboursPlaneOnGrid(const Cloud& cloud, const detail::NeighbourGrid& grid, int k) {
  std::vector<unsigned char> off(cloud.size(), 0);
  detail::parallelFor(static_cast<std::int64_t>(cloud.size()), 0, [&](std::int64_t i) {
    thread_local std::vector<std::pair<float, int>> nn;
    const auto at = static_cast<std::size_t>(i);
    if (!pcl::isFinite(cloud[at])) return;
    const double own = meanNeighbourDistance(grid, cloud, at, k, nn);
    const auto plane = detail::neighboursPlane(cloud, nn);
    if (plane && !inPlane(*plane, cloud[at].getVector3fMap().cast<double>(), own)) off[at] = 1;
  });
  std::vector<int> out;
  for (std::size_t i = 0; i < off.size(); ++i)
    if (off[i]) out.push_back(static_cast<int>(i));
  return out;
}
}  // namespace

std::vector<int> offNeighboursPlane(const Cloud& cloud, int k) {
  if (k < 3 || cloud.size() <= static_cast<std::size_t>(k)) return {};
  const detail::NeighbourGrid grid(cloud, detail::NeighbourGrid::cellForK(cloud, k + 1));
  return offNeighboursPlaneOnGrid(cloud, grid, k);
}

std::vector<int> strayMeshVertices(const Cloud& vertices, int mean_k, double stddev_mul,
                                   const std::function<void(double)>& progress, const SparsePatchRescue& rescue) {
  std::vector<int> dropped, spikes;
  if (vertices.isOrganized() || mean_k < 3 || vertices.size() <= static_cast<std::size_t>(mean_k)) {
    dropped = statisticalOutliers(vertices, mean_k, stddev_mul, progress, rescue);
    spikes = offNeighboursPlane(vertices, mean_k);
  } else {
    const detail::NeighbourGrid grid(vertices, detail::NeighbourGrid::cellForK(vertices, mean_k + 1));  // one for both
    dropped = statisticalOutliersOnGrid(vertices, grid, mean_k, stddev_mul, [&](double f) { if (progress) progress(0.5 * f); },
                                        rescue);
    spikes = offNeighboursPlaneOnGrid(vertices, grid, mean_k);
  }
  std::vector<int> stray;
  std::set_union(dropped.begin(), dropped.end(), spikes.begin(), spikes.end(), std::back_inserter(stray));
  return stray;
}

CloudPtr statisticalOutlierRemoval(const Cloud& cloud, int mean_k, double stddev_mul,
                                   const std::function<void(double)>& progress, const SparsePatchRescue& rescue) {
  return withoutPoints(cloud, statisticalOutliers(cloud, mean_k, stddev_mul, progress, rescue));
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
  // PCL's VoxelGrid indexes leaves with 32-bit integers and, when a box holds more leaves
  // than that, warns and passes the cloud through unfiltered. So a box too large is split
  // along its longest side at a multiple of the leaf size (PCL's leaves sit on multiples of
  // it, so no leaf is cut), until every part fits.
  const auto f = static_cast<float>(leaf_size);
  const double max_leaves = 0.25 * static_cast<double>(std::numeric_limits<std::int32_t>::max());
  const auto leavesOf = [&](const Cloud& part, pcl::PointNormal& lo, pcl::PointNormal& hi) {
    pcl::getMinMax3D(part, lo, hi);
    const Eigen::Vector3d extent = (hi.getVector3fMap() - lo.getVector3fMap()).cast<double>();
    return (std::floor(extent.x() / leaf_size) + 1) * (std::floor(extent.y() / leaf_size) + 1) *
           (std::floor(extent.z() / leaf_size) + 1);
  };
  const auto filterInto = [&](const Cloud& part, Cloud& result) {
    pcl::VoxelGrid<pcl::PointNormal> filter;
    filter.setInputCloud(share(part));
    filter.setLeafSize(f, f, f);
    filter.filter(result);
  };
  std::vector<Cloud> pending;
  {
    pcl::PointNormal lo, hi;
    // The usual case, a box that fits: filtered straight from the caller's cloud (a copy of a
    // 10 M-point scan costs 480 MB and, in page faults, about as long as the filter).
    if (leavesOf(cloud, lo, hi) <= max_leaves || cloud.size() < 2) filterInto(cloud, *out);
    else pending.push_back(cloud);
  }
  while (!pending.empty()) {
    Cloud part = std::move(pending.back());
    pending.pop_back();
    pcl::PointNormal lo, hi;
    const double leaves = leavesOf(part, lo, hi);
    const Eigen::Vector3d extent = (hi.getVector3fMap() - lo.getVector3fMap()).cast<double>();
    int axis = 0;
    extent.maxCoeff(&axis);
    const double lo_a = lo.getVector3fMap()[axis], hi_a = hi.getVector3fMap()[axis];
    double cut = std::floor(0.5 * (lo_a + hi_a) / leaf_size) * leaf_size;
    if (leaves > max_leaves) {
      // Stray points far off the bulk (a reflection a kilometre away) are cut away first, at a
      // leaf boundary just outside the bulk (0.5 % of the points cut off at either end): halving
      // the box would copy the whole panel some twenty times before the strays were apart.
      const auto bulk = detail::bulkRange(part.size(), [&](std::size_t i) -> std::optional<double> {
        return static_cast<double>(part[i].getVector3fMap()[axis]);
      });
      const double bulk_lo = bulk ? bulk->first : lo_a, bulk_hi = bulk ? bulk->second : hi_a;
      const double span = hi_a - lo_a;
      double strays_cut = std::numeric_limits<double>::quiet_NaN();
      if (hi_a - bulk_hi > 0.25 * span) strays_cut = (std::floor(bulk_hi / leaf_size) + 1.0) * leaf_size;
      else if (bulk_lo - lo_a > 0.25 * span) strays_cut = std::floor(bulk_lo / leaf_size) * leaf_size;
      if (strays_cut > lo_a && strays_cut < hi_a) cut = strays_cut;
    }
    if (leaves <= max_leaves || part.size() < 2 || !(cut > lo.getVector3fMap()[axis])) {
      Cloud filtered;
      filterInto(part, filtered);
      *out += filtered;
      continue;
    }
    Cloud below, above;
    for (const auto& p : part) (p.getVector3fMap()[axis] < cut ? below : above).push_back(p);
    pending.push_back(std::move(above));
    pending.push_back(std::move(below));
  }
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
