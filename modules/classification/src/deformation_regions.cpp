// classification.weighted's measurement (deformation_classifier.h): the regions of a segment
// that stand out of the noise, each measured again against the surface just around it.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <iterator>
#include <limits>
#include <tuple>
#include <unordered_map>

#include "dingdent/classification/deformation_classifier.h"
#include "footprint_extents.h"
#include "region_scratch.h"

namespace dingdent::classification {
namespace {
constexpr std::size_t kNone = static_cast<std::size_t>(-1);

std::size_t slotOf(const std::vector<std::uint32_t>& sorted, std::uint32_t v) {
  const auto it = std::lower_bound(sorted.begin(), sorted.end(), v);
  return it != sorted.end() && *it == v ? static_cast<std::size_t>(it - sorted.begin()) : kNone;
}

// 1.4826 x the median absolute value: the noise sigma of values that should be zero (an
// offset of the reference counts as noise too: depth suffers from it alike).
double robustSigmaAboutZero(std::vector<double> values) {
  if (values.empty()) return 0.0;
  for (double& v : values) v = std::abs(v);
  auto mid = values.begin() + static_cast<long>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return 1.4826 * *mid;
}

// The segment's vertices and its ring's: positions, mesh neighbours among them, and the
// in-plane frame of the segment's reference plane.
struct LocalSurface {
  std::vector<std::uint32_t> ids;    // mesh vertex ids, ascending
  std::vector<Eigen::Vector3d> p;
  std::vector<std::uint8_t> inside;  // 1: a vertex of the segment (0: of the ring only)
  std::vector<std::uint32_t> start, nbr;
  double vertex_area = 0.0;          // mean area per segment vertex, mm^2
  double mean_edge = 0.0;
  std::size_t size() const { return ids.size(); }
};

// The mesh around `centre` within `radius` (3D), reached over mesh edges from `from`: the
// surface a deformation is judged against. Holes and the scan's edge bound it, as they should.
LocalSurface surfaceAround(const geometry::TriangleMesh& mesh, const geometry::VertexAdjacency& adjacency,
                           std::uint32_t from, const Eigen::Vector3d& centre, double radius, double vertex_area,
                           double mean_edge, RegionScratch& marks) {
  LocalSurface s;
  s.vertex_area = vertex_area;
  s.mean_edge = mean_edge;
  const double r2 = radius * radius;
  const std::uint32_t epoch = ++marks.epoch;
  if (epoch == 0) {  // wrapped: every old mark would look current
    std::fill(marks.epoch_of.begin(), marks.epoch_of.end(), 0);
    marks.epoch = 1;
    return surfaceAround(mesh, adjacency, from, centre, radius, vertex_area, mean_edge, marks);
  }
  std::vector<std::uint32_t> queue{from};
  marks.epoch_of[from] = epoch;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::uint32_t v = queue[head];
    for (std::uint32_t k = adjacency.start[v]; k < adjacency.start[v + 1]; ++k) {
      const std::uint32_t nb = adjacency.nbr[k];
      if (marks.epoch_of[nb] == epoch || (mesh.vertices[nb].cast<double>() - centre).squaredNorm() > r2) continue;
      marks.epoch_of[nb] = epoch;
      queue.push_back(nb);
    }
  }
  std::sort(queue.begin(), queue.end());
  s.ids = std::move(queue);
  const std::size_t n = s.ids.size();
  for (std::size_t i = 0; i < n; ++i) marks.slot_of[s.ids[i]] = static_cast<std::uint32_t>(i);
  s.inside.assign(n, 0);
  s.p.resize(n);
  s.start.assign(n + 1, 0);
  s.nbr.reserve(6 * n);
  for (std::size_t i = 0; i < n; ++i) {
    s.p[i] = mesh.vertices[s.ids[i]].cast<double>();
    for (std::uint32_t k = adjacency.start[s.ids[i]]; k < adjacency.start[s.ids[i] + 1]; ++k) {
      const std::uint32_t nb = adjacency.nbr[k];
      if (marks.epoch_of[nb] == epoch) s.nbr.push_back(marks.slot_of[nb]);
    }
    s.start[i + 1] = static_cast<std::uint32_t>(s.nbr.size());
  }
  return s;
}

// Averages each selected vertex with its selected neighbours, `rounds` times; the others keep
// their value. k rounds spread like a Gaussian of variance ~0.43 k e^2 on a regular
// triangulation with edge e.
std::vector<double> smooth(const LocalSurface& s, const std::vector<double>& h, const std::vector<std::uint8_t>& selected,
                           int rounds) {
  std::vector<double> cur(h), next(h);
  for (int r = 0; r < rounds; ++r) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (!selected[i]) continue;
      double sum = cur[i];
      int count = 1;
      for (std::uint32_t k = s.start[i]; k < s.start[i + 1]; ++k)
        if (selected[s.nbr[k]]) {
          sum += cur[s.nbr[k]];
          ++count;
        }
      next[i] = sum / count;
    }
    cur.swap(next);
  }
  return cur;
}

// The vertices of s within `reach` mesh edges of vertex `from`, breadth first, as a surface of
// their own (the edges among them, in s's order); of[i]: vertex i's index in s, hops[i]: its
// edges from `from`.
LocalSurface ballAround(const LocalSurface& s, std::size_t from, int reach, std::vector<std::size_t>& of,
                        std::vector<int>& hops) {
  std::unordered_map<std::size_t, std::uint32_t> slot{{from, 0}};
  of.assign(1, from);
  hops.assign(1, 0);
  for (std::size_t head = 0; head < of.size(); ++head) {
    if (hops[head] == reach) continue;
    for (std::uint32_t k = s.start[of[head]]; k < s.start[of[head] + 1]; ++k)
      if (slot.emplace(s.nbr[k], static_cast<std::uint32_t>(of.size())).second) {
        of.push_back(s.nbr[k]);
        hops.push_back(hops[head] + 1);
      }
  }
  LocalSurface ball;
  ball.vertex_area = s.vertex_area;
  ball.mean_edge = s.mean_edge;
  ball.start.assign(of.size() + 1, 0);
  for (std::size_t i = 0; i < of.size(); ++i) {
    ball.ids.push_back(s.ids[of[i]]);
    ball.p.push_back(s.p[of[i]]);
    for (std::uint32_t k = s.start[of[i]]; k < s.start[of[i] + 1]; ++k) {
      const auto it = slot.find(s.nbr[k]);
      if (it != slot.end()) ball.nbr.push_back(it->second);
    }
    ball.start[i + 1] = static_cast<std::uint32_t>(ball.nbr.size());
  }
  ball.inside.assign(of.size(), 1);
  return ball;
}

// The smoothing's attenuation of a region's peak undone (Richardson's extrapolation): heights
// smoothed once more with the same Gaussian lose about as much again, so a peak p1 that reads
// p2 after the second smoothing stood about p1^2 / p2 before the first. Exact to first order
// for a Gaussian bump (its peak falls as w^2 / (w^2 + sigma^2)); a flat bottom wider than the
// Gaussian loses nothing and reads p1. The second smoothing runs on the vertices within
// `rounds` + 2 edges of the peak only, which is all its value at the peak's 2-ring needs (each
// round reaches one edge further), so its cost does not grow with the segment.
// At most 1.5 x p1: beyond that the region is about as narrow as the smoothing, and its depth
// is not known better than p1.
double depthBeforeSmoothing(const LocalSurface& s, const std::vector<double>& hs, std::size_t peak, int rounds) {
  const double p1 = std::abs(hs[peak]);
  if (rounds <= 0 || p1 <= 0.0) return p1;
  std::vector<std::size_t> of;
  std::vector<int> hops;
  const LocalSurface ball = ballAround(s, peak, rounds + 2, of, hops);
  std::vector<double> heights(of.size());
  for (std::size_t i = 0; i < of.size(); ++i) heights[i] = hs[of[i]];
  const std::vector<double> again = smooth(ball, heights, ball.inside, rounds);
  const bool up = hs[peak] > 0.0;
  double p2 = 0.0;
  for (std::size_t i = 0; i < of.size(); ++i)
    if (hops[i] <= 2) p2 = std::max(p2, up ? again[i] : -again[i]);
  if (p2 <= 0.0 || p2 >= p1) return p1;
  return std::min(p1 * p1 / p2, 1.5 * p1);
}

struct Region {
  std::size_t peak = 0;               // its highest |height| vertex (the flood's root)
  std::vector<std::size_t> members;   // above the band, highest first
  double volume = 0.0;                // sum of |height| x vertex area
};

// Persistence: flood the eligible vertices above `band` from the highest |height| down; a
// vertex joins the regions of its sign it touches; two regions that meet stay apart when
// both peaks are at least twice the level they meet at (the surface between them rises above
// half of either's depth). Regions by volume, largest first.
std::vector<Region> floodRegions(const LocalSurface& s, const std::vector<double>& hs, const std::vector<std::uint8_t>& eligible,
                                 double band) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (eligible[i] && std::abs(hs[i]) > band) order.push_back(i);
  auto higher = [&](std::size_t a, std::size_t b) {
    return std::abs(hs[a]) != std::abs(hs[b]) ? std::abs(hs[a]) > std::abs(hs[b]) : a < b;
  };
  std::sort(order.begin(), order.end(), higher);
  std::vector<std::size_t> parent(s.size(), kNone);
  auto find = [&](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  std::vector<std::size_t> roots;
  for (std::size_t v : order) {
    const bool up = hs[v] > 0.0;
    roots.clear();
    for (std::uint32_t k = s.start[v]; k < s.start[v + 1]; ++k) {
      const std::size_t j = s.nbr[k];
      if (parent[j] == kNone || (hs[j] > 0.0) != up) continue;
      const std::size_t r = find(j);
      if (std::find(roots.begin(), roots.end(), r) == roots.end()) roots.push_back(r);
    }
    if (roots.empty()) {
      parent[v] = v;
      continue;
    }
    std::sort(roots.begin(), roots.end(), higher);  // a root is its region's first, highest vertex
    parent[v] = roots[0];
    for (std::size_t k = 1; k < roots.size(); ++k)
      if (std::abs(hs[roots[k]]) < 2.0 * std::abs(hs[v])) parent[roots[k]] = roots[0];
  }
  std::vector<Region> regions;
  std::vector<std::size_t> index(s.size(), kNone);
  for (std::size_t v : order) {
    const std::size_t r = find(v);
    if (index[r] == kNone) {
      index[r] = regions.size();
      regions.push_back(Region{r, {}, 0.0});
    }
    regions[index[r]].members.push_back(v);
    regions[index[r]].volume += s.vertex_area * std::abs(hs[v]);
  }
  std::stable_sort(regions.begin(), regions.end(), [](const Region& a, const Region& b) { return a.volume > b.volume; });
  return regions;
}

// Which of 12 sectors (30 degrees each, in the plane spanned by u and w) the offset d points into.
constexpr int kSectors = 12;
int sectorOf(const Eigen::Vector3d& d, const Eigen::Vector3d& u, const Eigen::Vector3d& w) {
  const double angle = std::atan2(d.dot(w), d.dot(u));
  return std::min(kSectors - 1, static_cast<int>((angle + M_PI) / (2.0 * M_PI) * kSectors));
}

// Share of 12 sectors around `centre` (in the plane of `frame`) holding any of `around`. One
// sample per sector, not two: a sparse patch of a coarse scan (the door's, 4 mm with samples
// missing) leaves sectors with a single sample though the surface goes on there, while beyond
// the scan's edge or a cut-out a sector holds none.
double surroundCoverage(const std::vector<Eigen::Vector3d>& around, const Eigen::Vector3d& centre, const PlaneFit& frame) {
  const Eigen::Vector3d u0 = frame.normal.unitOrthogonal(), w0 = frame.normal.cross(u0);
  int hits[kSectors] = {0};
  for (const auto& p : around) ++hits[sectorOf(p - centre, u0, w0)];
  int covered = 0;
  for (int k = 0; k < kSectors; ++k) covered += hits[k] >= 1 ? 1 : 0;
  return static_cast<double>(covered) / kSectors;
}

// What the weighted measurement's helpers below take from the classifier's settings.
struct RegionSettings {
  double noise_band = 3.0;
  std::size_t min_boundary_points = 8;
  ReferenceKind reference = ReferenceKind::Quadric;
  double max_width_mm = 1e9;
  int rounds = 0;  // smoothing rounds of smooth()
  double extent_level = DeformationClassifier::kDefaultExtentLevel;  // diameter_mm's share of the depth
};

// SegmentMeasurement::diameter_mm and minor_diameter_mm, the sizes reported: the region's extents
// above `extent_level` of its depth `peak` (at least the noise band, at most half the depth)
// read as a cosine bell's diameters. Lower, a Gaussian, a hammer blow or a flat bottom reads
// nearer its diameter than at half depth; the noise band keeps the level out of the noise.
// `flat` projects a vertex into the region's plane.
template <class Flatten>
void measureReportedDiameters(const LocalSurface& s, const Region& region, const std::vector<double>& hs, double peak,
                              double band, double extent_level, const Flatten& flat, SegmentMeasurement& m) {
  const double level = std::min(0.5 * peak, std::max(extent_level * peak, band));
  std::vector<Eigen::Vector2d> low;
  for (std::size_t v : region.members)
    if (std::abs(hs[v]) >= level) low.push_back(flat(s.p[v]));
  std::tie(m.diameter_mm, m.minor_diameter_mm) = bellDiameters(low, s.mean_edge, level / std::max(peak, 1e-12));
}

// Fills type, depth, footprint-derived size, centroid, box, certainty and point counts of m
// from one region of the height field hs (raw heights h for the chapter's counts).
// `shape_only`: type, depth, size, centroid and box only (where a seed is; the certainty and
// the rest come from its measurement against the surface around it).
void describeRegion(const LocalSurface& s, const Region& region, const std::vector<double>& h, const std::vector<double>& hs,
                    const std::vector<std::uint8_t>& considered, double band, const RegionSettings& settings,
                    SegmentMeasurement& m, bool shape_only = false) {
  const double peak = std::abs(hs[region.peak]);
  const bool up = hs[region.peak] > 0.0;
  m.weighted_type = up ? report::DeformationType::Ding : report::DeformationType::Dent;
  m.depth_mm = peak;
  m.reported_depth_mm = depthBeforeSmoothing(s, hs, region.peak, settings.rounds);
  std::vector<std::size_t> footprint;  // the region above half its depth
  for (std::size_t v : region.members)
    if (std::abs(hs[v]) >= 0.5 * peak) footprint.push_back(v);
  const Eigen::Vector3d u = m.plane.normal.unitOrthogonal(), w = m.plane.normal.cross(u);
  auto flat = [&](const Eigen::Vector3d& p) { return Eigen::Vector2d((p - m.plane.point).dot(u), (p - m.plane.point).dot(w)); };
  Eigen::Vector3d weighted_sum = Eigen::Vector3d::Zero(), lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  double weight_sum = 0.0;
  std::vector<Eigen::Vector2d> q(footprint.size());
  for (std::size_t k = 0; k < footprint.size(); ++k) {
    const Eigen::Vector3d& p = s.p[footprint[k]];
    const double wgt = hs[footprint[k]] * hs[footprint[k]] + 1e-12;
    weighted_sum += wgt * p;
    weight_sum += wgt;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    q[k] = flat(p);
  }
  m.centroid = weighted_sum / weight_sum;
  m.bbox_min = m.centroid + 2.0 * (lo - m.centroid);
  m.bbox_max = m.centroid + 2.0 * (hi - m.centroid);
  {
    // The mean of a bump's samples lies inside it, below its surface (for a ding 10 mm tall
    // and 2.5 samples across, by half its height): a marking robot needs the point on the
    // panel. Lift it along the normal to the footprint's surface there, read from the
    // footprint samples nearest in the plane (inverse squared distance).
    const Eigen::Vector2d c2 = flat(m.centroid);
    std::vector<std::pair<double, std::size_t>> nearest(footprint.size());
    for (std::size_t k = 0; k < footprint.size(); ++k) nearest[k] = {(q[k] - c2).squaredNorm(), k};
    const std::size_t take = std::min<std::size_t>(3, nearest.size());
    std::partial_sort(nearest.begin(), nearest.begin() + static_cast<std::ptrdiff_t>(take), nearest.end());
    double lift = 0.0, lift_weight = 0.0;
    for (std::size_t j = 0; j < take; ++j) {
      const double wgt = 1.0 / (nearest[j].first + 1e-6 * s.mean_edge * s.mean_edge + 1e-12);
      lift += wgt * (s.p[footprint[nearest[j].second]] - m.centroid).dot(m.plane.normal);
      lift_weight += wgt;
    }
    if (lift_weight > 0.0) m.centroid += (lift / lift_weight) * m.plane.normal;
  }
  std::tie(m.width_mm, m.height_mm) = footprintDiameters(q, s.mean_edge);
  measureReportedDiameters(s, region, hs, peak, band, settings.extent_level, flat, m);
  m.footprint_points = footprint.size();
  m.footprint_fill = s.vertex_area * static_cast<double>(footprint.size()) / (M_PI / 16.0 * m.width_mm * m.height_mm);
  m.area_mm2 = s.vertex_area * static_cast<double>(region.members.size());
  if (shape_only) return;
  // Within its own width: the opposite side's volume, and the chapter's point counts.
  const Eigen::Vector2d c2 = flat(m.centroid);
  const double reach2 = 0.25 * m.width_mm * m.width_mm;
  double opposite = 0.0;
  m.points_above = m.points_below = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!considered[i] || (flat(s.p[i]) - c2).squaredNorm() > reach2) continue;
    if (h[i] > 0.0) ++m.points_above;
    else if (h[i] < 0.0) ++m.points_below;
    if ((hs[i] > 0.0) != up && std::abs(hs[i]) > band) opposite += s.vertex_area * std::abs(hs[i]);
  }
  const std::size_t counted = m.points_above + m.points_below;
  m.point_count_type = m.points_above > m.points_below ? report::DeformationType::Ding : report::DeformationType::Dent;
  m.point_count_certainty = counted ? static_cast<double>(std::max(m.points_above, m.points_below)) / counted : 0.5;
  {
    // Steepness: the region's 90th-percentile slope against a smooth bowl's largest, pi depth /
    // its narrower extent (a cosine bell reads ~1, a hammer blow ~2.3, an elongated dent like a
    // round one; an emblem's or a step's wall far more).
    std::vector<double> slopes;
    for (std::size_t v : region.members) {
      double steepest = 0.0;
      for (std::uint32_t k = s.start[v]; k < s.start[v + 1]; ++k) {
        const std::size_t j = s.nbr[k];
        const Eigen::Vector2d d = flat(s.p[j]) - flat(s.p[v]);
        if (d.norm() > 0.0) steepest = std::max(steepest, std::abs(hs[j] - hs[v]) / d.norm());
      }
      slopes.push_back(steepest);
    }
    auto at = slopes.begin() + static_cast<long>(0.9 * static_cast<double>(slopes.size() - 1));
    std::nth_element(slopes.begin(), at, slopes.end());
    m.steepness = *at / (M_PI * peak / std::max(m.height_mm, 1e-9));
  }
  const double dominance = std::max(0.0, (region.volume - opposite) / (region.volume + opposite));
  const double z = peak / m.noise_mm;
  m.weighted_certainty = 0.5 + 0.5 * dominance * (1.0 - std::exp(-0.5 * z * z));
}

// The segment's vertices and its ring's (`ring`: ascending) with the mesh edges among them:
// the surface pass 1 measures the segment on, against its ring.
LocalSurface segmentWithRing(const geometry::TriangleMesh& mesh, const geometry::VertexAdjacency& adjacency,
                             const segmentation::Segment& segment, const std::vector<std::uint32_t>& ring) {
  LocalSurface s;
  std::set_union(segment.vertices.begin(), segment.vertices.end(), ring.begin(), ring.end(), std::back_inserter(s.ids));
  const std::size_t n = s.size();
  s.inside.assign(n, 0);
  for (std::uint32_t v : segment.vertices) s.inside[slotOf(s.ids, v)] = 1;
  s.p.resize(n);
  for (std::size_t i = 0; i < n; ++i) s.p[i] = mesh.vertices[s.ids[i]].cast<double>();
  s.start.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t k = adjacency.start[s.ids[i]]; k < adjacency.start[s.ids[i] + 1]; ++k) {
      const std::size_t j = slotOf(s.ids, adjacency.nbr[k]);
      if (j != kNone) s.nbr.push_back(static_cast<std::uint32_t>(j));
    }
    s.start[i + 1] = static_cast<std::uint32_t>(s.nbr.size());
  }
  return s;
}

// The segment's area, box and centre (reported even when it cannot be measured further) and
// the scale of its triangulation (s.vertex_area, s.mean_edge). Returns the sum of its wound
// face normals: the outside the reference is oriented toward.
Eigen::Vector3d measureSegmentExtent(const geometry::TriangleMesh& mesh, const segmentation::Segment& segment,
                                     LocalSurface& s, SegmentMeasurement& base) {
  Eigen::Vector3d outside = Eigen::Vector3d::Zero();
  for (std::uint32_t t : segment.triangles) {
    const Eigen::Vector3f fn = mesh.faceNormalScaled(t);  // wound toward the outside; |fn| = 2 area
    outside += fn.cast<double>();
    base.area_mm2 += 0.5 * fn.norm();
  }
  s.vertex_area = base.area_mm2 / static_cast<double>(segment.vertices.size());
  s.mean_edge = segment.triangles.empty() ? 0.0 : std::sqrt(2.0 * base.area_mm2 / segment.triangles.size());
  base.bbox_min = Eigen::Vector3d::Constant(std::numeric_limits<double>::max());
  base.bbox_max = -base.bbox_min;
  for (std::uint32_t v : segment.vertices) {
    base.bbox_min = base.bbox_min.cwiseMin(mesh.vertices[v].cast<double>());
    base.bbox_max = base.bbox_max.cwiseMax(mesh.vertices[v].cast<double>());
  }
  base.centroid = 0.5 * (base.bbox_min + base.bbox_max);
  return outside;
}

// Noise of smoothed heights that should be zero (the points a reference was fitted to);
// `fallback` when fewer than `min_points` were.
double noiseOf(const std::vector<double>& hs, const std::vector<std::uint8_t>& fitted, double fallback,
               std::size_t min_points) {
  std::vector<double> values;
  for (std::size_t i = 0; i < hs.size(); ++i)
    if (fitted[i]) values.push_back(hs[i]);
  return std::max(values.size() >= min_points ? robustSigmaAboutZero(values) : fallback, 1e-6);
}

// Pass 1's field: the heights of the segment and its ring against the ring's reference (raw
// and smoothed), the noise band read on the ring, and the regions inside the segment standing
// out of it (the seeds of pass 2).
struct RingPass {
  std::vector<double> h, hs;
  double band = 0.0;
  std::vector<Region> seeds;
};

// Pass 1, the segment against its ring: where the regions are. Sets base's noise and the
// chapter's point counts over the whole segment.
RingPass measureAgainstRing(const LocalSurface& s, const ReferenceSurface& reference, const RegionSettings& settings,
                            SegmentMeasurement& base) {
  const std::size_t n = s.size();
  RingPass pass;
  pass.h.resize(n);
  for (std::size_t i = 0; i < n; ++i) pass.h[i] = reference.height(s.p[i]);
  pass.hs = smooth(s, pass.h, std::vector<std::uint8_t>(n, 1), settings.rounds);
  std::vector<std::uint8_t> ring_only(n);
  for (std::size_t i = 0; i < n; ++i) ring_only[i] = !s.inside[i];
  base.noise_mm = noiseOf(pass.hs, ring_only, reference.robust_sigma, settings.min_boundary_points);
  base.surface_noise_mm = reference.robust_sigma;
  pass.band = settings.noise_band * base.noise_mm;
  for (std::size_t i = 0; i < n; ++i)
    if (s.inside[i]) (pass.h[i] > 0.0 ? base.points_above : base.points_below) += pass.h[i] != 0.0 ? 1 : 0;
  pass.seeds = floodRegions(s, pass.hs, s.inside, pass.band);
  return pass;
}

// No region stands out of the noise band: the segment is reported with its highest smoothed
// point (depth, type, centroid) and the reason.
SegmentMeasurement nothingStandsOut(const LocalSurface& s, const RingPass& pass, SegmentMeasurement base) {
  std::size_t highest = kNone;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.inside[i] && (highest == kNone || std::abs(pass.hs[i]) > std::abs(pass.hs[highest]))) highest = i;
  base.depth_mm = std::abs(pass.hs[highest]);
  base.weighted_type = pass.hs[highest] > 0.0 ? report::DeformationType::Ding : report::DeformationType::Dent;
  base.point_count_type = base.weighted_type;
  base.centroid = s.p[highest];
  char text[160];
  std::snprintf(text, sizeof text, "nothing stands out of the noise: highest %.3f mm, band %.3f mm", base.depth_mm,
                pass.band);
  base.problem = text;
  return base;
}

// SegmentMeasurement::continuation of a region of sign `up` and depth `depth` centred at c, from
// the smoothed heights hs of the annulus around it. A sector's height is its third highest: a
// line crossing it is a thin strip of its vertices (a quantile would miss it), and one or two
// stray vertices do not make one. A sector holding fewer than 3 vertices (the scan's border,
// a hole) cannot show a line: its pair counts nothing.
double continuationAround(const LocalSurface& a, const std::vector<double>& hs, const std::vector<std::uint8_t>& annulus,
                          const Eigen::Vector3d& c, const PlaneFit& plane, bool up, double depth) {
  const Eigen::Vector3d u = plane.normal.unitOrthogonal(), w = plane.normal.cross(u);
  std::vector<std::vector<double>> sector(kSectors);
  for (std::size_t i = 0; i < a.size(); ++i)
    if (annulus[i]) sector[static_cast<std::size_t>(sectorOf(a.p[i] - c, u, w))].push_back(up ? hs[i] : -hs[i]);
  std::vector<double> high(kSectors, std::numeric_limits<double>::quiet_NaN());
  for (int k = 0; k < kSectors; ++k) {
    std::vector<double>& v = sector[static_cast<std::size_t>(k)];
    if (v.size() < 3) continue;
    std::nth_element(v.begin(), v.begin() + 2, v.end(), std::greater<double>());
    high[static_cast<std::size_t>(k)] = v[2];
  }
  double largest = 0.0;
  for (int k = 0; k < kSectors / 2; ++k) {
    const double a1 = high[static_cast<std::size_t>(k)], a2 = high[static_cast<std::size_t>(k + kSectors / 2)];
    if (!std::isnan(a1) && !std::isnan(a2)) largest = std::max(largest, std::min(a1, a2));
  }
  return depth > 0.0 ? std::min(largest / depth, 2.0) : 0.0;
}

// One measurement of a seed (m: as last measured, of sign `up`) against the surface just
// around it: a reference fitted to an annulus beyond its rim, so a character line or the
// panel's roll elsewhere in a large segment does not bend it, the noise and the coverage read
// there, and the region of its sign found again inside the rim. Returns true when m grew
// past 1.2x its width (its rim lay inside the annulus: measure once more, wider); m stays as
// it was when the annulus is too sparse or spans no plane.
bool remeasureAroundRim(const geometry::TriangleMesh& mesh, const geometry::VertexAdjacency& adjacency,
                        const LocalSurface& s, const Region& seed, bool up, const SegmentMeasurement& base,
                        const RegionSettings& settings, RegionScratch& scratch, SegmentMeasurement& m) {
  const Eigen::Vector3d u = base.plane.normal.unitOrthogonal(), w = base.plane.normal.cross(u);
  const Eigen::Vector3d c = m.centroid;
  const double rim = std::max(0.6 * m.width_mm, 2.0 * s.mean_edge);
  const double outer = rim + std::max(0.4 * m.width_mm, 4.0 * s.mean_edge);
  // Start from the seed's vertex nearest the centre.
  std::size_t from = seed.peak;
  for (std::size_t i : seed.members)
    if ((s.p[i] - c).squaredNorm() < (s.p[from] - c).squaredNorm()) from = i;
  const LocalSurface a = surfaceAround(mesh, adjacency, s.ids[from], c, outer, s.vertex_area, s.mean_edge, scratch);
  const std::size_t na = a.size();
  std::vector<std::uint8_t> annulus(na, 0), inner(na, 0);
  const std::vector<std::uint8_t> disk(na, 1);
  std::vector<Eigen::Vector3d> fit;
  for (std::size_t i = 0; i < na; ++i) {
    const Eigen::Vector3d d = a.p[i] - c;
    const double r2 = d.dot(u) * d.dot(u) + d.dot(w) * d.dot(w);
    inner[i] = r2 < rim * rim;
    annulus[i] = !inner[i];
    if (annulus[i]) fit.push_back(a.p[i]);
  }
  if (fit.size() < settings.min_boundary_points) return false;  // keep the measurement against the ring
  const ReferenceSurface local = fitReferenceSurfaceTrimmed(fit, base.plane.normal, settings.reference);
  if (!local.plane.valid) return false;
  std::vector<double> h2(na);
  for (std::size_t i = 0; i < na; ++i) h2[i] = local.height(a.p[i]);
  const std::vector<double> hs2 = smooth(a, h2, disk, settings.rounds);
  SegmentMeasurement again = base;
  again.plane = local.plane;
  again.reference = local.kind;
  {
    std::vector<double> values;
    // On the points the trimmed fit kept: a character line crossing the annulus is not noise.
    for (std::size_t i = 0; i < na; ++i)
      if (annulus[i] && std::abs(h2[i]) <= 3.0 * local.robust_sigma) values.push_back(hs2[i]);
    again.noise_mm = std::max(robustSigmaAboutZero(values), 1e-6);
  }
  again.surface_noise_mm = local.robust_sigma;
  const double band2 = settings.noise_band * again.noise_mm;
  again.surround_coverage = surroundCoverage(fit, c, local.plane);
  const std::vector<Region> found = floodRegions(a, hs2, inner, band2);
  const Region* same = nullptr;
  for (const Region& f : found)
    if ((hs2[f.peak] > 0.0) == up) {
      same = &f;
      break;
    }
  if (!same) {
    char text[160];
    std::snprintf(text, sizeof text, "nothing stands out of the noise of the surface around it (band %.3f mm)", band2);
    again.problem = text;
    again.centroid = c;
    m = again;
    return false;
  }
  describeRegion(a, *same, h2, hs2, disk, band2, settings, again);
  again.continuation = continuationAround(a, hs2, annulus, c, local.plane, up, again.depth_mm);
  const bool grew = again.width_mm > 1.2 * m.width_mm;
  m = again;
  return grew;
}

// Nothing may stand out of the surface just around a seed because that surface is not the
// panel's: a rough or steep strip beside it (the Ferrari sill's 16 mm dent, whose annulus holds
// a strip seen near grazing incidence: a band of 0.6 mm), or the deformation's own flank when
// the seed is a piece of a wider one (the real stereo scan's 68 mm dent, train c0097, flagged
// by its 14 mm bottom). So it is measured again around `centre` with rims of 2, 4, 8 ... mesh
// edges, up to half the largest width; the first at which a region of sign `up` stands out
// of the surface just around it, and holds the centre within its footprint, answers (m,
// measured as remeasureAroundRim measures, once more when it grew). False when none does.
// (Rims from the seed's own width instead of two mesh edges read train 123 found / 21 false
// against 123 / 17, and lost the sill's dent again.)
bool measureAtGrowingScales(const geometry::TriangleMesh& mesh, const geometry::VertexAdjacency& adjacency,
                            const LocalSurface& s, std::size_t from, const Eigen::Vector3d& centre, bool up,
                            const SegmentMeasurement& base, const RegionSettings& settings, RegionScratch& scratch,
                            SegmentMeasurement& m) {
  const Region start{from, {from}, 0.0};
  for (double rim = 2.0 * s.mean_edge; rim <= 0.5 * settings.max_width_mm; rim *= 2.0) {
    SegmentMeasurement trial = base;
    trial.centroid = centre;
    trial.width_mm = rim / 0.6;  // remeasureAroundRim's rim is 0.6 x the width
    const bool grew = remeasureAroundRim(mesh, adjacency, s, start, up, base, settings, scratch, trial);
    if (!trial.problem.empty()) continue;
    if (grew && trial.width_mm <= settings.max_width_mm) remeasureAroundRim(mesh, adjacency, s, start, up, base, settings, scratch, trial);
    // What answers must hold the piece: a region beside it is another one (or, in a disc
    // holding many more vertices, the noise's largest excursion).
    if (!trial.problem.empty() || (trial.centroid - centre).norm() > 0.5 * trial.width_mm) continue;
    m = trial;
    return true;
  }
  return false;
}

// Pass 2 for one seed: its shape against the ring, then its measurement against the surface
// just around it (at most twice).
SegmentMeasurement measureSeed(const geometry::TriangleMesh& mesh, const geometry::VertexAdjacency& adjacency,
                               const LocalSurface& s, const RingPass& pass, const Region& seed,
                               const SegmentMeasurement& base, const RegionSettings& settings, RegionScratch& scratch,
                               bool growing_scales) {
  SegmentMeasurement m = base;
  describeRegion(s, seed, pass.h, pass.hs, s.inside, pass.band, settings, m, true);
  for (int attempt = 0; attempt < 2; ++attempt) {
    // A region wider than any deformation asked for stays as seen against the ring (and is
    // rejected for its width): the surface around it would be most of the scan.
    if (m.width_mm > settings.max_width_mm) {
      describeRegion(s, seed, pass.h, pass.hs, s.inside, pass.band, settings, m);
      break;
    }
    if (!remeasureAroundRim(mesh, adjacency, s, seed, pass.hs[seed.peak] > 0.0, base, settings, scratch, m)) break;
  }
  if (growing_scales && !m.problem.empty()) {
    SegmentMeasurement wider;
    if (measureAtGrowingScales(mesh, adjacency, s, seed.peak, m.centroid, pass.hs[seed.peak] > 0.0, base, settings,
                               scratch, wider))
      m = wider;
  }
  return m;
}

// The same deformation seen from two seeds: the first (larger) one kept answers for both.
bool keptAlready(const std::vector<SegmentMeasurement>& kept, const SegmentMeasurement& m) {
  bool duplicate = false;
  for (const auto& k : kept) {
    const double reach = 0.5 * std::min(k.width_mm, m.width_mm);
    if (k.weighted_type == m.weighted_type && (k.centroid - m.centroid).squaredNorm() < reach * reach) duplicate = true;
  }
  return duplicate;
}
}  // namespace

std::vector<SegmentMeasurement> DeformationClassifier::measureRegions(const segmentation::Segment& segment,
                                                                      const geometry::VertexAdjacency& adjacency,
                                                                      RegionScratch& scratch) const {
  const geometry::TriangleMesh& mesh = *mesh_;
  SegmentMeasurement base;
  base.weighted = true;
  base.segment_id = segment.id;
  base.touches_mesh_border = segment.touches_mesh_border;
  if (segment.vertices.empty()) {
    base.problem = "no mesh inside the segment";
    return {base};
  }
  std::vector<std::uint32_t> ring(segment.boundary_vertices);
  std::sort(ring.begin(), ring.end());
  LocalSurface s = segmentWithRing(mesh, adjacency, segment, ring);
  const Eigen::Vector3d outside = measureSegmentExtent(mesh, segment, s, base);

  std::vector<Eigen::Vector3d> around;
  around.reserve(ring.size());
  for (std::uint32_t v : ring) around.push_back(mesh.vertices[v].cast<double>());
  if (around.size() < min_boundary_points_) {
    base.problem = "too few points around the segment to fit a reference plane";
    return {base};
  }
  const ReferenceSurface reference = fitReferenceSurfaceTrimmed(around, outside, reference_);
  base.plane = reference.plane;
  base.reference = reference.kind;
  if (!base.plane.valid) {
    base.problem = "the points around the segment do not span a plane";
    return {base};
  }
  base.surround_coverage = surroundCoverage(around, base.centroid, base.plane);

  RegionSettings settings;
  settings.noise_band = noise_band_;
  settings.min_boundary_points = min_boundary_points_;
  settings.reference = reference_;
  settings.max_width_mm = max_width_mm_;
  settings.extent_level = extent_level_;
  if (smoothing_mm_ > 0.0 && s.mean_edge > 0.0)
    settings.rounds =
        static_cast<int>(std::lround(std::min(40.0, smoothing_mm_ * smoothing_mm_ / (0.43 * s.mean_edge * s.mean_edge))));
  const RingPass pass = measureAgainstRing(s, reference, settings, base);
  if (pass.seeds.empty()) return {nothingStandsOut(s, pass, base)};

  // Pass 2, each seed against the surface just around it (remeasureAroundRim).
  std::vector<SegmentMeasurement> out;
  for (std::size_t r = 0; r < pass.seeds.size(); ++r) {
    const Region& seed = pass.seeds[r];
    // Beside the largest region, only those clearly out of the noise are answers of their own.
    if (r > 0 && (std::abs(pass.hs[seed.peak]) < 2.0 * pass.band || seed.members.size() < 3)) continue;
    SegmentMeasurement m = measureSeed(mesh, adjacency, s, pass, seed, base, settings, scratch, growing_scales_);
    if (!keptAlready(out, m)) out.push_back(std::move(m));
  }
  return out;
}

}  // namespace dingdent::classification
