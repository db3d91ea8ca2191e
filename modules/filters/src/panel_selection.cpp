#include "dingdent/filters/panel_selection.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "dingdent/common/error.h"
#include "dingdent/filters/point_spacing.h"
#include "component_cloud.h"
#include "neighbour_grid.h"
#include "panel_background.h"
#include "panel_gaps.h"

namespace dingdent::filters {
namespace {

bool finite(const pcl::PointNormal& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

using detail::componentCloud;

// Union-find whose root is the smallest index of its set, safe to use from several threads
// at once (a root is only ever linked under a smaller one, by compare-and-swap): the sets,
// and so the labels, do not depend on the order the unions came in.
class DisjointSets {
public:
  explicit DisjointSets(std::size_t n) : parent_(n) {
    for (std::size_t i = 0; i < n; ++i) parent_[i].store(static_cast<std::uint32_t>(i), std::memory_order_relaxed);
  }
  std::uint32_t find(std::uint32_t i) {
    for (;;) {
      std::uint32_t p = parent_[i].load(std::memory_order_relaxed);
      if (p == i) return i;
      const std::uint32_t g = parent_[p].load(std::memory_order_relaxed);
      if (g != p) parent_[i].compare_exchange_weak(p, g, std::memory_order_relaxed);  // path halving
      i = g;
    }
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    for (;;) {
      a = find(a);
      b = find(b);
      if (a == b) return;
      if (a < b) std::swap(a, b);
      std::uint32_t expected = a;
      if (parent_[a].compare_exchange_strong(expected, b, std::memory_order_relaxed)) return;
    }
  }

private:
  std::vector<std::atomic<std::uint32_t>> parent_;
};

// What decides a point's reach: tolerance_factor x its local spacing, the distance to its
// local_k-th nearest neighbour kept within [1, max_local_factor] x the mean spacing.
struct Reach {
  double spacing, factor, cap;
  int k;
  // The squared reach from the points around (the point itself among them) gathered within
  // `searched` mm; 0 when the k-th nearest lies beyond that (and below the cap): then a wider
  // search is needed.
  float reach2(const std::vector<std::pair<float, int>>& near, double searched) const {
    // The k + 1 smallest squared distances (itself first), by insertion: k is small.
    float best[16];
    const int want = std::min(k + 1, 16);
    int have = 0;
    for (const auto& n : near) {
      if (have == want && !(n.first < best[want - 1])) continue;
      int at = have < want ? have++ : want - 1;
      while (at > 0 && best[at - 1] > n.first) {
        best[at] = best[at - 1];
        --at;
      }
      best[at] = n.first;
    }
    double local = cap * spacing;
    if (have == want && std::sqrt(static_cast<double>(best[want - 1])) < searched) local = std::sqrt(static_cast<double>(best[want - 1]));
    else if (searched < cap * spacing) return 0.0f;
    const double reach = factor * std::clamp(local, spacing, cap * spacing);
    return static_cast<float>(reach * reach);
  }
};

void uniteWithin(DisjointSets& sets, int i, const std::vector<std::pair<float, int>>& near, float reach2) {
  for (const auto& [d2, j] : near)
    if (j != i && d2 < reach2) sets.unite(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
}

// Component label per point (-1 for non-finite points), numbered in order of first point.
// Two points are joined when either reaches the other: each point joins those within its own
// reach. Most points' reach lies within `common` (the grid's radius search, all points at
// once); the few sparser ones (a sparse patch, a grazing wall) search again up to the cap.
std::vector<int> labelComponents(const Cloud& cloud, const detail::NeighbourGrid& grid, const Reach& rule, double common,
                                 std::size_t& count) {
  DisjointSets sets(cloud.size());
  std::vector<char> sparse(cloud.size(), 0);
  grid.unsortedRadiusForAll(static_cast<float>(common * common), 0, [&](int i, const std::vector<std::pair<float, int>>& near) {
    const float reach2 = rule.reach2(near, common / rule.factor);
    if (reach2 > 0.0f) uniteWithin(sets, i, near, reach2);
    else sparse[static_cast<std::size_t>(i)] = 1;
  });
  if (std::find(sparse.begin(), sparse.end(), 1) != sparse.end()) {
    const double widest = rule.factor * rule.cap * rule.spacing;
    grid.unsortedRadiusForSome(
        static_cast<float>(widest * widest), 0, [&](int i) { return sparse[static_cast<std::size_t>(i)] != 0; },
        [&](int i, const std::vector<std::pair<float, int>>& near) {
          uniteWithin(sets, i, near, rule.reach2(near, widest));
        });
  }
  std::vector<int> label(cloud.size(), -1), of_root(cloud.size(), -1);
  count = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!finite(cloud[i])) continue;
    const std::uint32_t root = sets.find(static_cast<std::uint32_t>(i));
    if (of_root[root] < 0) of_root[root] = static_cast<int>(count++);
    label[i] = of_root[root];
  }
  return label;
}

std::vector<PanelComponent> describeComponents(const Cloud& cloud, const std::vector<int>& label, std::size_t count,
                                               const std::optional<Eigen::Vector3f>& viewpoint, double spacing) {
  std::vector<PanelComponent> parts(count);
  std::vector<Eigen::Vector3d> sum(count, Eigen::Vector3d::Zero());
  std::vector<double> range(count, 0.0), solid(count, 0.0);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (label[i] < 0) continue;
    PanelComponent& c = parts[static_cast<std::size_t>(label[i])];
    const Eigen::Vector3f p = cloud[i].getVector3fMap();
    if (c.points == 0) c.min = c.max = p;
    c.min = c.min.cwiseMin(p);
    c.max = c.max.cwiseMax(p);
    ++c.points;
    sum[static_cast<std::size_t>(label[i])] += p.cast<double>();
    if (!viewpoint) continue;
    const double r = (p - *viewpoint).cast<double>().norm();
    range[static_cast<std::size_t>(label[i])] += r;
    // Each point stands for about spacing^2 of surface (the voxel grid evened the density).
    solid[static_cast<std::size_t>(label[i])] += spacing * spacing / std::max(r * r, spacing * spacing);
  }
  for (std::size_t c = 0; c < count; ++c) {
    parts[c].centroid = (sum[c] / static_cast<double>(parts[c].points)).cast<float>();
    parts[c].mean_range = range[c] / static_cast<double>(parts[c].points);
    parts[c].solid_angle = solid[c];
  }
  return parts;
}

// The components' outlines seen from the viewpoint: boxes in the plane one unit in front of
// it, across the direction toward `toward` (points behind the viewer are left out).
struct ViewBox {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  bool contains(const Eigen::Vector2d& q) const { return (q.array() >= lo.array()).all() && (q.array() <= hi.array()).all(); }
};

struct ViewFrame {
  Eigen::Vector3d origin, axis, u, v;
  ViewFrame(const Eigen::Vector3f& viewpoint, const Eigen::Vector3f& toward) : origin(viewpoint.cast<double>()) {
    axis = (toward.cast<double>() - origin).normalized();
    u = axis.unitOrthogonal();
    v = axis.cross(u);
  }
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3f& p) const {
    const Eigen::Vector3d d = p.cast<double>() - origin;
    const double depth = d.dot(axis);
    if (!(depth > 0.0)) return std::nullopt;
    return Eigen::Vector2d(d.dot(u) / depth, d.dot(v) / depth);
  }
};

// Two components described as one.
PanelComponent unite(const PanelComponent& a, const PanelComponent& b) {
  PanelComponent u;
  u.points = a.points + b.points;
  u.min = a.min.cwiseMin(b.min);
  u.max = a.max.cwiseMax(b.max);
  const double wa = static_cast<double>(a.points) / static_cast<double>(u.points), wb = 1.0 - wa;
  u.centroid = (wa * a.centroid.cast<double>() + wb * b.centroid.cast<double>()).cast<float>();
  u.mean_range = wa * a.mean_range + wb * b.mean_range;
  u.solid_angle = a.solid_angle + b.solid_angle;
  return u;
}

// The component that is the panel, without a seed: the largest, unless a nearer one with at
// least front_share of its size has the largest behind it (seen around it, and at least
// max_gap away from it everywhere).
std::size_t choosePanel(const Cloud& cloud, const std::vector<int>& label, const std::vector<PanelComponent>& parts,
                        const std::optional<Eigen::Vector3f>& viewpoint, double front_share, double max_gap,
                        std::string& decided_by) {
  // Seen from the viewpoint, size is the solid angle: a far background of many points looks
  // small. Without one, the number of points.
  auto size = [&](std::size_t c) { return viewpoint ? parts[c].solid_angle : static_cast<double>(parts[c].points); };
  std::size_t largest = 0;
  for (std::size_t c = 1; c < parts.size(); ++c)
    if (size(c) > size(largest)) largest = c;
  decided_by = parts.size() == 1 ? "single surface" : "largest";
  if (!viewpoint || parts.size() == 1) return largest;
  // Every component's outline seen from the viewpoint (points behind the viewer left out).
  const ViewFrame frame(*viewpoint, parts[largest].centroid);
  std::vector<ViewBox> outline(parts.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (label[i] < 0) continue;
    if (const auto q = frame.project(cloud[i].getVector3fMap())) {
      ViewBox& box = outline[static_cast<std::size_t>(label[i])];
      box.lo = box.lo.cwiseMin(*q);
      box.hi = box.hi.cwiseMax(*q);
    }
  }
  // The largest one is seen around a nearer one when it has points beyond the nearer one's
  // outline on at least 2 of its 4 sides (a wall around the panel; its clipped edges may miss
  // two). A neighbour beside the panel has it on one side, or on two at a corner: what tells
  // it from a wall is the distance (behind(), below).
  auto sides = [&](std::size_t c) {
    const ViewBox& box = outline[c];
    bool side[4] = {false, false, false, false};
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      if (label[i] != static_cast<int>(largest)) continue;
      const auto q = frame.project(cloud[i].getVector3fMap());
      if (!q) continue;
      const bool across_x = q->y() >= box.lo.y() && q->y() <= box.hi.y();
      const bool across_y = q->x() >= box.lo.x() && q->x() <= box.hi.x();
      side[0] = side[0] || (across_x && q->x() < box.lo.x());
      side[1] = side[1] || (across_x && q->x() > box.hi.x());
      side[2] = side[2] || (across_y && q->y() < box.lo.y());
      side[3] = side[3] || (across_y && q->y() > box.hi.y());
    }
    return int(side[0]) + int(side[1]) + int(side[2]) + int(side[3]);
  };
  // ... and lies behind it: nowhere within max_gap of it.
  std::optional<detail::GapMeter> largest_surface;
  auto behind = [&](std::size_t c) {
    if (!largest_surface) largest_surface.emplace(componentCloud(cloud, label, largest, parts[largest].points));
    return largest_surface->fartherThan(*componentCloud(cloud, label, c, parts[c].points), max_gap);
  };
  std::optional<std::size_t> front;
  for (std::size_t c = 0; c < parts.size(); ++c) {
    if (c == largest || size(c) < front_share * size(largest)) continue;
    if (!(parts[c].mean_range < parts[largest].mean_range)) continue;
    if (front && size(c) <= size(*front)) continue;
    if (sides(c) >= 2 && behind(c)) front = c;
  }
  if (!front) return largest;
  decided_by = "in front of the largest";
  return *front;
}

// The component holding the finite point nearest to the seed, and that distance.
std::size_t seededPanel(const Cloud& cloud, const std::vector<int>& label, const Eigen::Vector3f& seed, double& distance) {
  double best = std::numeric_limits<double>::infinity();
  std::size_t component = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (label[i] < 0) continue;
    const double d2 = (cloud[i].getVector3fMap() - seed).squaredNorm();
    if (d2 < best) {
      best = d2;
      component = static_cast<std::size_t>(label[i]);
    }
  }
  distance = std::sqrt(best);
  return component;
}

// The components joined to the panel across gaps of missing data (panel_gaps.h), the panel
// first. Each joined piece may bring the next: a crease lost across a panel, then another.
// Only components holding at least a hundredth of the panel's points are measured (smaller
// ones are stray points, and a kd-tree per piece would cost more than they matter).
std::vector<std::size_t> joinAcrossMissingData(const Cloud& cloud, const std::vector<int>& label,
                                               const std::vector<PanelComponent>& parts, std::size_t panel,
                                               const Eigen::Vector3f& viewpoint, double spacing, double max_gap,
                                               double dropout_angle) {
  std::vector<std::size_t> kept{panel};
  std::vector<char> taken(parts.size(), 0);
  taken[panel] = 1;
  std::vector<detail::GapMeter> meters;
  meters.emplace_back(componentCloud(cloud, label, panel, parts[panel].points));
  const std::size_t least = std::max<std::size_t>(10, parts[panel].points / 100);
  for (bool joined = true; joined;) {
    joined = false;
    for (std::size_t c = 0; c < parts.size(); ++c) {
      if (taken[c] || parts[c].points < least) continue;
      const bool near = std::any_of(kept.begin(), kept.end(), [&](std::size_t k) {
        const Eigen::Vector3f apart = (parts[c].min - parts[k].max).cwiseMax(parts[k].min - parts[c].max).cwiseMax(0.0f);
        return apart.norm() <= max_gap;
      });
      if (!near) continue;  // the boxes are farther apart than any gap that is joined
      const CloudPtr piece = componentCloud(cloud, label, c, parts[c].points);
      for (const auto& meter : meters) {
        const auto gap = meter.measure(*piece, viewpoint, spacing, max_gap);
        if (!gap || gap->spanning_incidence_deg < dropout_angle) continue;
        taken[c] = 1;
        kept.push_back(c);
        meters.emplace_back(piece);
        joined = true;
        break;
      }
    }
  }
  return kept;
}

}  // namespace

PanelSelectionResult PanelSelection::compute() const {
  if (!cloud_) throw InputError("filters.panel", "no input cloud set");
  if (!(tolerance_factor_ > 0.0) || local_k_ < 1 || !(max_local_factor_ >= 1.0) || !(front_share_ >= 0.0) ||
      !(max_gap_ >= 0.0) || !(dropout_angle_ >= 0.0 && dropout_angle_ <= 90.0))
    throw InputError("filters.panel", "tolerance_factor > 0, local_k >= 1, max_local_factor >= 1, front_share >= 0, "
                                      "max_gap >= 0 and dropout_angle in [0, 90] are needed");
  const Cloud& cloud = *cloud_;
  PanelSelectionResult result;
  result.panel = std::make_shared<Cloud>();
  for (const auto& p : cloud) result.non_finite += finite(p) ? 0 : 1;
  if (cloud.size() == result.non_finite) {
    result.decided_by = "empty";
    return result;
  }
  double spacing = spacing_ > 0.0 ? spacing_ : meanPointSpacing(cloud);
  if (!(spacing > 0.0)) spacing = 1.0;  // every point at one spot: any reach joins them
  result.tolerance_mm = tolerance_factor_ * spacing;
  result.max_tolerance_mm = tolerance_factor_ * max_local_factor_ * spacing;

  // Most points' local spacing is at most 1.5 x the mean: their reach is searched for all
  // points at once, on a grid whose cell is that reach.
  const Reach rule{spacing, tolerance_factor_, max_local_factor_, local_k_};
  const double common = tolerance_factor_ * std::min(1.5, max_local_factor_) * spacing;
  const detail::NeighbourGrid grid(cloud, detail::NeighbourGrid::cellForRadius(common));
  std::size_t count = 0;
  const std::vector<int> label = labelComponents(cloud, grid, rule, common, count);
  std::vector<PanelComponent> parts = describeComponents(cloud, label, count, viewpoint_, spacing);

  std::size_t panel;
  if (seed_) {
    panel = seededPanel(cloud, label, *seed_, result.seed_distance_mm);
    result.decided_by = "seed";
  } else if (const auto cue = viewpoint_ ? std::nullopt : detail::backgroundBehind(cloud, label, parts, front_share_, max_gap_)) {
    panel = cue->front;
    result.decided_by = std::string(parts[cue->front].points >= parts[cue->background].points ? "largest, " : "") +
                        "in front of a background (seen around it on " + std::to_string(cue->sides) + " of 4 sides)";
    result.scanner_side = cue->scanner_side;
  } else {
    panel = choosePanel(cloud, label, parts, viewpoint_, front_share_, max_gap_, result.decided_by);
  }
  std::vector<std::size_t> kept{panel};
  if (viewpoint_ && dropout_angle_ < 90.0 && parts.size() > 1)
    kept = joinAcrossMissingData(cloud, label, parts, panel, *viewpoint_, spacing, max_gap_, dropout_angle_);
  std::vector<char> keep(parts.size(), 0);
  for (std::size_t c : kept) keep[c] = 1;
  result.kept = parts[panel];
  for (std::size_t k = 1; k < kept.size(); ++k) {
    result.joined.push_back(parts[kept[k]]);
    result.joined_points += parts[kept[k]].points;
    result.kept = unite(result.kept, parts[kept[k]]);
  }
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (label[i] >= 0 && keep[static_cast<std::size_t>(label[i])]) result.indices.push_back(static_cast<int>(i));
  result.panel->reserve(result.indices.size());
  for (int i : result.indices) result.panel->push_back(cloud[static_cast<std::size_t>(i)]);
  result.panel->header = cloud.header;
  result.panel->sensor_origin_ = cloud.sensor_origin_;
  result.panel->sensor_orientation_ = cloud.sensor_orientation_;
  for (std::size_t c = 0; c < parts.size(); ++c)
    if (!keep[c]) {
      result.left_out_points += parts[c].points;
      result.left_out.push_back(parts[c]);
    }
  std::stable_sort(result.left_out.begin(), result.left_out.end(),
                   [](const PanelComponent& a, const PanelComponent& b) { return a.points > b.points; });
  return result;
}

}  // namespace dingdent::filters
