#include "dingdent/filters/point_spacing.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "dingdent/common/parallel.h"
#include "bulk_range.h"
#include "flann_distance.h"

namespace dingdent::filters {
namespace {
using detail::flannDist2;

std::size_t strideFor(std::size_t size, std::size_t sample) {
  return std::max<std::size_t>(1, size / std::max<std::size_t>(1, sample));
}

bool finitePoint(const pcl::PointNormal& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

constexpr std::uint32_t kLeftOut = std::numeric_limits<std::uint32_t>::max();  // col_of of a non-finite point

// The points counted into columns of a 2D grid across the two largest sides of their box
// (axes a0, a1; the columns run along the third): column c holds pos[3 * start[c] ..
// 3 * start[c + 1]), each point's column is col_of (kLeftOut: not finite).
struct ColumnGrid {
  Eigen::Vector3d lo, hi;
  int a0 = 0, a1 = 1;
  double cell = 1.0, inv = 1.0;
  std::int64_t n0 = 1, n1 = 1;
  // A point's column comes from rounded double arithmetic: it may lie this far outside the
  // column's exact box (far below a float's resolution, far above the rounding).
  double slack = 0.0;
  std::vector<std::uint32_t> col_of, start;
  std::vector<float> pos;

  std::int64_t coordOf(double v, int a, std::int64_t n) const {
    const double c = std::floor((v - lo[a]) * inv);
    if (!(c > 0.0)) return std::int64_t(0);
    return std::min(static_cast<std::int64_t>(c), n - 1);
  }
};

// The box of the finite points; returns how many there are.
std::size_t finiteBox(const Cloud& cloud, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  hi = -lo;
  std::size_t valid = 0;
  for (const auto& p : cloud) {
    if (!finitePoint(p)) continue;
    const Eigen::Vector3d v(p.x, p.y, p.z);
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
    ++valid;
  }
  return valid;
}

// The grid spans the box of the bulk of the points (0.5 % cut off at each end of each axis,
// read on up to 65 536 of them), not of all: a few stray reflections metres away would
// otherwise stretch it until the whole panel fell into a handful of columns. Points outside
// are clamped into the edge columns, which only moves them inward, so the rings' bound on
// what is left unseen still holds: the same two nearest, as exactly.
void shrinkToBulk(const Cloud& cloud, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  for (int a = 0; a < 3; ++a) {
    const auto bulk = detail::bulkRange(cloud.size(), [&](std::size_t i) -> std::optional<double> {
      if (!finitePoint(cloud[i])) return std::nullopt;
      return static_cast<double>(cloud[i].getVector3fMap()[a]);
    });
    if (bulk) {
      lo[a] = std::max(lo[a], bulk->first);
      hi[a] = std::min(hi[a], bulk->second);
    }
  }
}

// The column axes (the two largest extents of g.lo..g.hi) and size: about 2 points per
// column on a surface spanning the two sides, at most ~2 columns a point.
void chooseColumns(ColumnGrid& g, std::size_t valid) {
  const Eigen::Vector3d ext = g.hi - g.lo;
  std::array<int, 3> axes = {0, 1, 2};
  std::sort(axes.begin(), axes.end(), [&](int x, int y) { return ext[x] > ext[y] || (ext[x] == ext[y] && x < y); });
  g.a0 = axes[0];
  g.a1 = axes[1];
  double cell = std::sqrt(std::max(ext[g.a0] * ext[g.a1], 1e-12) * 2.0 / static_cast<double>(valid));
  if (!(cell > 0.0) || !std::isfinite(cell)) cell = 1.0;
  auto dimFor = [&](double c, int a) { return static_cast<std::uint64_t>(std::floor(ext[a] / c)) + 1; };
  while (dimFor(cell, g.a0) * dimFor(cell, g.a1) > 2 * static_cast<std::uint64_t>(valid) + 16) cell *= 1.25;
  g.cell = cell;
  g.inv = 1.0 / cell;
  g.n0 = static_cast<std::int64_t>(dimFor(cell, g.a0));
  g.n1 = static_cast<std::int64_t>(dimFor(cell, g.a1));
  g.slack = 1e-9 * (g.lo.cwiseAbs().maxCoeff() + g.hi.cwiseAbs().maxCoeff() + cell) + 1e-12;
}

// One counting sort of the `valid` finite points into g's columns.
void fillColumns(const Cloud& cloud, std::size_t valid, ColumnGrid& g) {
  const std::size_t size = cloud.size();
  const std::size_t columns = static_cast<std::size_t>(g.n0 * g.n1);
  g.col_of.assign(size, 0);
  g.start.assign(columns + 1, 0);
  for (std::size_t i = 0; i < size; ++i) {
    const auto& p = cloud[i];
    if (!finitePoint(p)) {
      g.col_of[i] = kLeftOut;
      continue;
    }
    const float xyz[3] = {p.x, p.y, p.z};
    const auto c = static_cast<std::uint32_t>(g.coordOf(xyz[g.a0], g.a0, g.n0) * g.n1 + g.coordOf(xyz[g.a1], g.a1, g.n1));
    g.col_of[i] = c;
    ++g.start[c + 1];
  }
  for (std::size_t c = 0; c < columns; ++c) g.start[c + 1] += g.start[c];
  g.pos.resize(3 * valid);
  std::vector<std::uint32_t> fill(g.start.begin(), g.start.end() - 1);
  for (std::size_t i = 0; i < size; ++i) {
    if (g.col_of[i] == kLeftOut) continue;
    const std::uint32_t s = fill[g.col_of[i]]++;
    g.pos[3 * std::size_t(s)] = cloud[i].x;
    g.pos[3 * std::size_t(s) + 1] = cloud[i].y;
    g.pos[3 * std::size_t(s) + 2] = cloud[i].z;
  }
}

// The ring search both measures share: the grid's points in rings of columns around q's, each
// handed to `visit`, until `done(bound2)` says no unseen column can hold anything closer
// (bound2: a lower bound on the squared distance to every point outside the rings so far).
template <class Visit, class Done>
void searchRings(const ColumnGrid& g, const float q[3], const Visit& visit, const Done& done) {
  const std::int64_t c0 = g.coordOf(q[g.a0], g.a0, g.n0), c1 = g.coordOf(q[g.a1], g.a1, g.n1);
  const std::int64_t last_ring = std::max(g.n0, g.n1);
  for (std::int64_t r = 0;; ++r) {
    for (std::int64_t u = c0 - r; u <= c0 + r; ++u) {
      if (u < 0 || u >= g.n0) continue;
      const bool edge_row = u == c0 - r || u == c0 + r;
      for (std::int64_t w = c1 - r; w <= c1 + r; w += (edge_row || r == 0) ? 1 : 2 * r) {
        if (w < 0 || w >= g.n1) continue;
        const std::size_t c = static_cast<std::size_t>(u * g.n1 + w);
        for (std::uint32_t s = g.start[c]; s < g.start[c + 1]; ++s) visit(&g.pos[3 * std::size_t(s)]);
      }
    }
    if (r >= last_ring) break;
    // Every point outside rings 0..r is at least this far from q across the columns.
    const double lo0 = g.lo[g.a0] + static_cast<double>(c0 - r) * g.cell - g.slack;
    const double hi0 = g.lo[g.a0] + static_cast<double>(c0 + r + 1) * g.cell + g.slack;
    const double lo1 = g.lo[g.a1] + static_cast<double>(c1 - r) * g.cell - g.slack;
    const double hi1 = g.lo[g.a1] + static_cast<double>(c1 + r + 1) * g.cell + g.slack;
    double bound = std::numeric_limits<double>::infinity();
    if (c0 - r > 0) bound = std::min(bound, double(q[g.a0]) - lo0);
    if (c0 + r + 1 < g.n0) bound = std::min(bound, hi0 - double(q[g.a0]));
    if (c1 - r > 0) bound = std::min(bound, double(q[g.a1]) - lo1);
    if (c1 + r + 1 < g.n1) bound = std::min(bound, hi1 - double(q[g.a1]));
    // A float d2 is within a few ulps of the exact squared distance.
    if (bound > 0.0 && done(bound * bound * (1.0 - 1e-6))) break;
  }
}

// The second smallest float squared distance from q to the grid's points (FLANN's d2[1]: q
// itself is the first, a duplicate of q the second at 0). False when there are not two.
bool kdTreeSecondD2(const ColumnGrid& g, const float q[3], double& d2_out) {
  // The two smallest d2 so far, best[0] <= best[1].
  float best[2] = {std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity()};
  std::size_t seen = 0;
  searchRings(
      g, q,
      [&](const float* p) {
        const float d2 = flannDist2(q, p);
        ++seen;
        if (d2 < best[1]) {
          if (d2 < best[0]) {
            best[1] = best[0];
            best[0] = d2;
          } else {
            best[1] = d2;
          }
        }
      },
      [&](double bound2) { return seen >= 2 && bound2 > double(best[1]); });
  d2_out = static_cast<double>(best[1]);
  return seen >= 2;
}

// The smallest non-zero squared distance from q to the grid's points, in double (the nearest
// point at another position). False when every point sits at q.
bool nearestDistinctD2(const ColumnGrid& g, const float q[3], double& d2_out) {
  const Eigen::Vector3d p(q[0], q[1], q[2]);
  double best = std::numeric_limits<double>::infinity();
  searchRings(
      g, q,
      [&](const float* o) {
        const double d2 = (Eigen::Vector3d(o[0], o[1], o[2]) - p).squaredNorm();
        if (d2 > 0.0 && d2 < best) best = d2;
      },
      [&](double bound2) { return bound2 > best; });
  d2_out = best;
  return best < std::numeric_limits<double>::infinity();
}

}  // namespace

// KdTreeSecond: what pcl::KdTreeFLANN's 2 nearest of each sampled point gave (the point
// itself, then its nearest neighbour: FLANN's d2[1]), bit for bit, without a tree over every
// point; NearestDistinct: the nearest point elsewhere, in double, as the surface module measured
// its radii. Both search the same grid: the points are counted into columns of a 2D grid across
// the two largest sides of their bounding box (one counting sort), and each sampled point's
// neighbour is searched ring by ring of columns until no unseen column can hold anything
// closer. Summed in sample order. Non-finite points are left out and not sampled (the tree was
// handed them as if valid, and asserted on such a query).
double meanPointSpacing(const Cloud& cloud, const PointSpacingSettings& settings) {
  const std::size_t size = cloud.size();
  if (size < 2) return 0.0;
  ColumnGrid g;
  const std::size_t valid = finiteBox(cloud, g.lo, g.hi);
  if (valid < 2) return 0.0;
  shrinkToBulk(cloud, g.lo, g.hi);
  chooseColumns(g, valid);
  fillColumns(cloud, valid, g);

  const bool distinct = settings.neighbour == SpacingNeighbour::NearestDistinct;
  const std::size_t stride = strideFor(size, settings.sample);
  const std::size_t samples = (size + stride - 1) / stride;
  std::vector<double> spacing(samples, -1.0);  // -1: not finite, or no neighbour
  ParallelLoops(0).forEach(samples, 512, [&](std::size_t s) {
    const std::size_t i = s * stride;
    if (g.col_of[i] == kLeftOut) return;
    const float q[3] = {cloud[i].x, cloud[i].y, cloud[i].z};
    double d2 = 0.0;
    if (distinct ? nearestDistinctD2(g, q, d2) : kdTreeSecondD2(g, q, d2)) spacing[s] = std::sqrt(d2);
  });
  double sum = 0.0;
  std::size_t n = 0;
  for (const double d : spacing)
    if (d >= 0.0) {
      sum += d;
      ++n;
    }
  return n ? sum / static_cast<double>(n) : 0.0;
}

}  // namespace dingdent::filters
