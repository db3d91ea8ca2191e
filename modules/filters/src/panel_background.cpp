#include "panel_background.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <limits>

#include "component_cloud.h"
#include "panel_gaps.h"

namespace dingdent::filters::detail {
namespace {

// At most 99 in 100 of the points may be off the majority side (stray points, mixed pixels).
constexpr double kOneSideShare = 0.99;

struct PlaneFrame {
  Eigen::Vector3d centroid, normal, u, v;
  Eigen::Vector2d at(const Eigen::Vector3f& p) const {
    const Eigen::Vector3d d = p.cast<double>() - centroid;
    return {d.dot(u), d.dot(v)};
  }
  double height(const Eigen::Vector3f& p) const { return (p.cast<double>() - centroid).dot(normal); }
};

// The component's least-squares plane: centroid and principal axes of its points.
PlaneFrame componentPlane(const Cloud& cloud, const std::vector<int>& label, std::size_t c, const PanelComponent& part) {
  PlaneFrame f;
  f.centroid = part.centroid.cast<double>();
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (label[i] != static_cast<int>(c)) continue;
    const Eigen::Vector3d d = cloud[i].getVector3fMap().cast<double>() - f.centroid;
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> axes(scatter);
  f.normal = axes.eigenvectors().col(0);
  f.u = axes.eigenvectors().col(2);
  f.v = f.normal.cross(f.u);
  return f;
}

// +1 or -1: the side of the plane nearly all of component c lies on; 0 when it straddles it.
int sideOf(const Cloud& cloud, const std::vector<int>& label, std::size_t c, const PlaneFrame& plane) {
  std::size_t above = 0, below = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (label[i] != static_cast<int>(c)) continue;
    const double h = plane.height(cloud[i].getVector3fMap());
    above += h > 0.0 ? 1 : 0;
    below += h < 0.0 ? 1 : 0;
  }
  const double n = static_cast<double>(above + below);
  if (static_cast<double>(above) >= kOneSideShare * n) return 1;
  if (static_cast<double>(below) >= kOneSideShare * n) return -1;
  return 0;
}

// Of the 4 sides of component c's outline in the plane, on how many the background's points
// lie beyond it (within the outline's extent across).
int sidesSeenAround(const Cloud& cloud, const std::vector<int>& label, std::size_t c, std::size_t background,
                    const PlaneFrame& plane) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (label[i] == static_cast<int>(c)) {
      const Eigen::Vector2d q = plane.at(cloud[i].getVector3fMap());
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
  bool side[4] = {false, false, false, false};
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (label[i] != static_cast<int>(background)) continue;
    const Eigen::Vector2d q = plane.at(cloud[i].getVector3fMap());
    const bool across_u = q.y() >= lo.y() && q.y() <= hi.y(), across_v = q.x() >= lo.x() && q.x() <= hi.x();
    side[0] = side[0] || (across_u && q.x() < lo.x());
    side[1] = side[1] || (across_u && q.x() > hi.x());
    side[2] = side[2] || (across_v && q.y() < lo.y());
    side[3] = side[3] || (across_v && q.y() > hi.y());
  }
  return int(side[0]) + int(side[1]) + int(side[2]) + int(side[3]);
}

}  // namespace

std::optional<BackgroundCue> backgroundBehind(const Cloud& cloud, const std::vector<int>& label,
                                              const std::vector<PanelComponent>& parts, double front_share, double max_gap) {
  if (parts.size() < 2) return std::nullopt;
  std::size_t largest = 0;
  for (std::size_t c = 1; c < parts.size(); ++c)
    if (parts[c].points > parts[largest].points) largest = c;
  const PlaneFrame plane = componentPlane(cloud, label, largest, parts[largest]);
  const double reach = 2.0 * std::max(1.0f, parts[largest].extent().norm());
  std::optional<GapMeter> meter;
  std::optional<BackgroundCue> best;
  for (std::size_t c = 0; c < parts.size(); ++c) {
    if (c == largest || static_cast<double>(parts[c].points) < front_share * static_cast<double>(parts[largest].points)) continue;
    if (best && parts[c].points <= parts[best->front == largest ? best->background : best->front].points) continue;
    const int side = sideOf(cloud, label, c, plane);
    if (side == 0) continue;
    // The largest one around the other (a wall around the panel it stands behind), or the
    // other around the largest (a wall seen around a panel that has more points than it).
    const int around_other = sidesSeenAround(cloud, label, c, largest, plane);
    const int around_largest = around_other >= 2 ? 0 : sidesSeenAround(cloud, label, largest, c, plane);
    if (around_other < 2 && around_largest < 2) continue;
    if (!meter) meter.emplace(componentCloud(cloud, label, largest, parts[largest].points));
    if (!meter->fartherThan(*componentCloud(cloud, label, c, parts[c].points), max_gap)) continue;
    BackgroundCue cue;
    if (around_other >= 2) {  // c in front of the largest: the scanner on c's side
      cue.front = c;
      cue.background = largest;
      cue.sides = around_other;
      cue.scanner_side = (parts[c].centroid.cast<double>() + static_cast<double>(side) * reach * plane.normal).cast<float>();
    } else {  // c behind the largest: the scanner on the largest one's other side
      cue.front = largest;
      cue.background = c;
      cue.sides = around_largest;
      cue.scanner_side = (parts[largest].centroid.cast<double>() - static_cast<double>(side) * reach * plane.normal).cast<float>();
    }
    best = cue;
  }
  return best;
}

}  // namespace dingdent::filters::detail
