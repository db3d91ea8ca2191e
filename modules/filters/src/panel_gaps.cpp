#include "panel_gaps.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace dingdent::filters::detail {
namespace {
// The rim is the other surface's points within this many spacings of its nearest approach.
constexpr double kRimDepthSpacings = 3.0;
// At most this many rim points are measured (the nearest ones).
constexpr std::size_t kRimPoints = 200;
// A rim shorter than this many spacings has no direction to span the gap along.
constexpr double kMinRimSpacings = 3.0;

bool finite(const pcl::PointNormal& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }
}  // namespace

struct SurfaceIndex {
  pcl::KdTreeFLANN<pcl::PointNormal> tree;
  Eigen::Vector3f lo, hi;
  // The squared distance from q to the nearest surface point, and that point's index.
  std::pair<float, int> nearest(const pcl::PointNormal& q) const {
    std::vector<int> index(1);
    std::vector<float> d2(1);
    if (tree.nearestKSearch(q, 1, index, d2) < 1) return {std::numeric_limits<float>::infinity(), -1};
    return {d2[0], index[0]};
  }
  // Whether q lies within `margin` of the surface's bounding box (else it is farther).
  bool nearBox(const pcl::PointNormal& q, float margin) const {
    const Eigen::Vector3f p = q.getVector3fMap();
    return (p.array() >= lo.array() - margin).all() && (p.array() <= hi.array() + margin).all();
  }
};

GapMeter::GapMeter(CloudConstPtr surface) : surface_(std::move(surface)), index_(std::make_unique<SurfaceIndex>()) {
  index_->tree.setInputCloud(surface_);
  index_->lo.setConstant(std::numeric_limits<float>::infinity());
  index_->hi.setConstant(-std::numeric_limits<float>::infinity());
  for (const auto& p : *surface_)
    if (finite(p)) {
      index_->lo = index_->lo.cwiseMin(p.getVector3fMap());
      index_->hi = index_->hi.cwiseMax(p.getVector3fMap());
    }
}
GapMeter::~GapMeter() = default;
GapMeter::GapMeter(GapMeter&&) noexcept = default;
GapMeter& GapMeter::operator=(GapMeter&&) noexcept = default;

bool GapMeter::fartherThan(const Cloud& other, double distance_mm) const {
  const auto margin = static_cast<float>(distance_mm);
  for (const auto& q : other)
    if (finite(q) && index_->nearBox(q, margin) && index_->nearest(q).first < margin * margin) return false;
  return true;
}

std::optional<GapView> GapMeter::measure(const Cloud& other, const Eigen::Vector3f& viewpoint, double spacing,
                                         double max_width_mm) const {
  // The other surface's points by their distance to this one, the nearest kRimPoints kept.
  struct Near {
    float d2;
    int other, surface;  // the point of `other` and its nearest point on this surface
    bool operator<(const Near& n) const { return d2 < n.d2 || (d2 == n.d2 && other < n.other); }
  };
  std::vector<Near> near;
  const auto margin = static_cast<float>(max_width_mm);
  for (std::size_t i = 0; i < other.size(); ++i)
    if (finite(other[i]) && index_->nearBox(other[i], margin)) {
      const auto [d2, j] = index_->nearest(other[i]);
      if (d2 <= margin * margin) near.push_back({d2, static_cast<int>(i), j});
    }
  if (near.empty()) return std::nullopt;
  const std::size_t keep = std::min(near.size(), kRimPoints);
  std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(keep), near.end());
  near.resize(keep);
  GapView gap;
  gap.width_mm = std::sqrt(static_cast<double>(near.front().d2));
  const double rim_depth = gap.width_mm + kRimDepthSpacings * spacing;
  while (!near.empty() && std::sqrt(static_cast<double>(near.back().d2)) > rim_depth) near.pop_back();

  // The direction along the rim: the rim points' principal axis.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& n : near) mean += other[static_cast<std::size_t>(n.other)].getVector3fMap().cast<double>();
  mean /= static_cast<double>(near.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& n : near) {
    const Eigen::Vector3d d = other[static_cast<std::size_t>(n.other)].getVector3fMap().cast<double>() - mean;
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> axes(scatter / static_cast<double>(near.size()));
  const double rim_length = 2.0 * std::sqrt(3.0 * std::max(0.0, axes.eigenvalues()(2)));  // a uniform segment's
  if (rim_length < kMinRimSpacings * spacing) return std::nullopt;
  const Eigen::Vector3d along = axes.eigenvectors().col(2);

  // The incidence of the surface spanning the gap at each rim point: its normal is across
  // the chord to the nearest point of this surface and the rim direction.
  std::vector<double> incidence;
  for (const auto& n : near) {
    if (n.surface < 0) continue;
    const Eigen::Vector3d a = other[static_cast<std::size_t>(n.other)].getVector3fMap().cast<double>();
    const Eigen::Vector3d b = (*surface_)[static_cast<std::size_t>(n.surface)].getVector3fMap().cast<double>();
    const Eigen::Vector3d normal = (a - b).cross(along);
    const Eigen::Vector3d ray = 0.5 * (a + b) - viewpoint.cast<double>();
    if (!(normal.norm() > 1e-9 * (a - b).norm()) || !(ray.norm() > 0.0)) continue;
    const double c = std::abs(normal.normalized().dot(ray.normalized()));
    incidence.push_back(std::acos(std::min(1.0, c)) * 180.0 / M_PI);
  }
  if (incidence.empty()) return std::nullopt;
  std::nth_element(incidence.begin(), incidence.begin() + static_cast<std::ptrdiff_t>(incidence.size() / 2), incidence.end());
  gap.spanning_incidence_deg = incidence[incidence.size() / 2];
  gap.rim_points = near.size();
  return gap;
}

}  // namespace dingdent::filters::detail
