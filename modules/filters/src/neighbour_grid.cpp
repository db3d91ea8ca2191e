#include "neighbour_grid.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "dingdent/common/parallel.h"

namespace dingdent::filters::detail {
namespace {
constexpr int kBits = 21;
constexpr std::int64_t kMaxCoord = (std::int64_t(1) << kBits) - 1;
constexpr std::uint64_t kHashMul = 0x9E3779B97F4A7C15ull;

bool finite(const pcl::PointNormal& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

std::uint64_t makeKey(std::int64_t i, std::int64_t j, std::int64_t l) {
  return (std::uint64_t(i) << (2 * kBits)) | (std::uint64_t(j) << kBits) | std::uint64_t(l);
}

bool boundingBox(const Cloud& cloud, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  lo.setConstant(std::numeric_limits<double>::infinity());
  hi.setConstant(-std::numeric_limits<double>::infinity());
  bool any = false;
  for (const auto& p : cloud) {
    if (!finite(p)) continue;
    const Eigen::Vector3d v = p.getVector3fMap().cast<double>();
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
    any = true;
  }
  return any;
}
}  // namespace

double NeighbourGrid::cellForK(const Cloud& cloud, int k) {
  Eigen::Vector3d lo, hi;
  if (!boundingBox(cloud, lo, hi) || cloud.size() < 2) return 1.0;
  Eigen::Vector3d e = hi - lo;
  std::sort(e.data(), e.data() + 3);
  const double area = std::max(e[1] * e[2], 1e-12);
  // 1.6 x the radius of a disc holding k points: the 3 x 3 x 3 cells around a point's cell
  // then mostly hold its k nearest. At 1.0 x, the k-th neighbour lies about one cell away and
  // a point near its cell's face often needs the wider search; the grid's share of the outlier
  // filter's CPU time, by perf samples on the bench panels: 10 M (thinned to 1.37 M) 2.53 s at
  // 1.0, 1.35 s at 1.6, 1.83 s at 2.0; 1 M 0.85 s at 1.0, 0.77 s at 1.6. A cloud with no width
  // (points on a line) has no area: then the length holding k/2 points, or each point would
  // sit alone in a cell far too small and the searches would walk empty rings.
  const double n = static_cast<double>(cloud.size());
  return std::max(1.6 * std::sqrt(std::max(1, k) * area / (M_PI * n)), 0.5 * std::max(1, k) * e[2] / n);
}

NeighbourGrid::NeighbourGrid(const Cloud& cloud, double cell) {
  Eigen::Vector3d lo, hi;
  cell_start_.assign(1, 0);
  if (!boundingBox(cloud, lo, hi)) return;
  const double extent = (hi - lo).maxCoeff();
  if (!(cell > 0.0) || !std::isfinite(cell)) cell = std::max(extent, 1.0);
  cell_ = std::max(cell, extent / static_cast<double>(kMaxCoord - 1));
  if (!(cell_ > 0.0)) cell_ = 1.0;
  inv_ = 1.0 / cell_;
  origin_ = lo;
  for (int a = 0; a < 3; ++a) dims_[a] = coord(a, hi[a]) + 1;
  // A point's cell comes from rounded double arithmetic, so it may sit this far outside the
  // cell's exact box: far below the float coordinates' own resolution, far above the rounding.
  slack_ = 1e-9 * (origin_.cwiseAbs().maxCoeff() + extent + cell_) + 1e-12;

  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;
  keyed.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    if (!finite(p)) continue;
    keyed.emplace_back(makeKey(coord(0, p.x), coord(1, p.y), coord(2, p.z)), static_cast<std::uint32_t>(i));
  }
  ParallelLoops().sort(keyed.begin(), keyed.end());  // (key, index) pairs are unique: one order
  const std::size_t n = keyed.size();
  pos_.resize(3 * n);
  ids_.resize(n);
  cell_start_.clear();
  for (std::size_t s = 0; s < n; ++s) {
    if (s == 0 || keyed[s].first != keyed[s - 1].first) {
      cell_key_.push_back(keyed[s].first);
      cell_start_.push_back(static_cast<std::uint32_t>(s));
    }
    const auto& p = cloud[keyed[s].second];
    pos_[3 * s] = p.x;
    pos_[3 * s + 1] = p.y;
    pos_[3 * s + 2] = p.z;
    ids_[s] = static_cast<int>(keyed[s].second);
  }
  cell_start_.push_back(static_cast<std::uint32_t>(n));

  // Columns: the cells of one (i, j), consecutive in the sorted cells (l varies fastest).
  for (std::size_t c = 0; c < cell_key_.size(); ++c)
    if (c == 0 || (cell_key_[c] >> kBits) != (cell_key_[c - 1] >> kBits)) col_first_cell_.push_back(static_cast<std::uint32_t>(c));
  const std::size_t columns = col_first_cell_.size();
  col_first_cell_.push_back(static_cast<std::uint32_t>(cell_key_.size()));
  std::size_t capacity = 16;
  slot_shift_ = 60;
  while (capacity < 2 * columns) capacity *= 2, --slot_shift_;
  slots_.assign(capacity, 0);
  slot_mask_ = capacity - 1;
  for (std::size_t col = 0; col < columns; ++col) {
    std::uint64_t h = ((cell_key_[col_first_cell_[col]] >> kBits) * kHashMul) >> slot_shift_;  // the product's top bits
    while (slots_[h & slot_mask_]) ++h;
    slots_[h & slot_mask_] = static_cast<std::uint32_t>(col + 1);
  }
}

std::int64_t NeighbourGrid::coord(int axis, double v) const {
  const double c = std::floor((v - origin_[axis]) * inv_);
  if (!(c > 0.0)) return 0;
  return c >= static_cast<double>(kMaxCoord) ? kMaxCoord : static_cast<std::int64_t>(c);
}

void NeighbourGrid::columnRange(std::int64_t i, std::int64_t j, std::int64_t l0, std::int64_t l1, std::uint32_t& begin,
                                std::uint32_t& end) const {
  begin = end = 0;
  if (i < 0 || j < 0 || i >= dims_[0] || j >= dims_[1]) return;
  l0 = std::max<std::int64_t>(l0, 0);
  l1 = std::min<std::int64_t>(l1, dims_[2] - 1);
  if (l0 > l1) return;
  const std::uint64_t col_key = (std::uint64_t(i) << kBits) | std::uint64_t(j);
  for (std::uint64_t h = (col_key * kHashMul) >> slot_shift_;; ++h) {
    const std::uint32_t slot = slots_[h & slot_mask_];
    if (!slot) return;
    const std::uint32_t first = col_first_cell_[slot - 1], last = col_first_cell_[slot];
    if ((cell_key_[first] >> kBits) != col_key) continue;
    // The column's cells are sorted by l and their points are consecutive: the cells with l
    // in [l0, l1] are one run of points.
    std::uint32_t c = first;
    while (c < last && static_cast<std::int64_t>(cell_key_[c] & kMaxCoord) < l0) ++c;
    std::uint32_t d = c;
    while (d < last && static_cast<std::int64_t>(cell_key_[d] & kMaxCoord) <= l1) ++d;
    begin = cell_start_[c];
    end = cell_start_[d];
    return;
  }
}

void NeighbourGrid::radius(const float* q, float r2, std::vector<std::pair<float, int>>& out) const {
  out.clear();
  if (ids_.empty() || !(r2 > 0.0f)) return;
  // Every point with a float d2 below r2 lies within this padded box (the float distance is
  // within a few ulps of the exact one); the test itself is FLANN's, on the float d2.
  const double pad = std::sqrt(static_cast<double>(r2)) * (1.0 + 1e-5) + slack_;
  std::int64_t a[3], b[3];
  for (int k = 0; k < 3; ++k) {
    a[k] = coord(k, q[k] - pad);
    b[k] = std::min(coord(k, q[k] + pad), dims_[k] - 1);
  }
  for (std::int64_t i = a[0]; i <= b[0]; ++i)
    for (std::int64_t j = a[1]; j <= b[1]; ++j) {
      std::uint32_t s, e;
      columnRange(i, j, a[2], b[2], s, e);
      for (; s < e; ++s) {
        const float d2 = dist2(q, &pos_[3 * std::size_t(s)]);
        if (d2 < r2) out.emplace_back(d2, ids_[s]);
      }
    }
  std::sort(out.begin(), out.end());
}

void NeighbourGrid::nearestK(const float* q, int k, std::vector<std::pair<float, int>>& out) const {
  out.clear();
  if (ids_.empty() || k <= 0) return;
  const std::size_t want = static_cast<std::size_t>(k);
  std::int64_t c[3];
  for (int a = 0; a < 3; ++a) c[a] = std::min(coord(a, q[a]), dims_[a] - 1);
  const std::int64_t last_ring = std::max({dims_[0], dims_[1], dims_[2]});
  // Cubes of 2r + 1 cells around the query's cell, r doubling, each searched whole, column by
  // column (one hash probe gives a column's cells in the l range as one run of points). Why not
  // ring by ring: for a stray point millimetres off a dense scan the k nearest lie tens of rings
  // out, and rings cost their cells, (2r + 1)^3 probes in all, where the doubling cubes cost
  // about (2r)^2 (the earlier cubes' points are looked at again: a third more on a surface).
  // A column run farther than the k-th distance found so far (an upper bound of the true one)
  // is skipped. Past the cost of the whole grid, the occupied cells are ranked instead.
  const double column_budget = 2.0 * static_cast<double>(col_first_cell_.size()) + 64.0;
  float kth = std::numeric_limits<float>::infinity();
  for (std::int64_t r = 2;; r = std::min(2 * r, last_ring)) {  // 2: callers tried the 3 x 3 x 3 block
    const double side = 2.0 * static_cast<double>(r) + 1.0;
    if (side * side > column_budget) {
      nearestKByCells(q, want, out);
      return;
    }
    out.clear();
    const std::int64_t l0 = c[2] - r, l1 = c[2] + r;
    for (std::int64_t i = c[0] - r; i <= c[0] + r; ++i)
      for (std::int64_t j = c[1] - r; j <= c[1] + r; ++j) {
        std::uint32_t s, e;
        columnRange(i, j, l0, l1, s, e);
        if (s == e) continue;
        // m2 is at most the exact d2 of every point in the column's cells l0..l1, and a
        // float d2 is within a few ulps of the exact one.
        double m2 = 0.0;
        const std::int64_t lo_idx[3] = {i, j, std::max<std::int64_t>(l0, 0)}, hi_idx[3] = {i, j, std::min(l1, dims_[2] - 1)};
        for (int a = 0; a < 3; ++a) {
          const double lo = origin_[a] + static_cast<double>(lo_idx[a]) * cell_ - slack_;
          const double hi = origin_[a] + static_cast<double>(hi_idx[a] + 1) * cell_ + slack_;
          const double d = q[a] < lo ? lo - q[a] : (q[a] > hi ? q[a] - hi : 0.0);
          m2 += d * d;
        }
        if (m2 * (1.0 - 1e-6) > (out.size() == want ? out.back().first : kth)) continue;
        for (; s < e; ++s) insertK(out, want, dist2(q, &pos_[3 * std::size_t(s)]), ids_[s]);
      }
    if (out.size() == want) kth = out.back().first;
    if (r >= last_ring) return;
    if (out.size() == want) {
      // Every point not yet seen lies outside the cube.
      double bound = std::numeric_limits<double>::infinity();
      for (int a = 0; a < 3; ++a) {
        const double lo = origin_[a] + static_cast<double>(c[a] - r) * cell_ + slack_;
        const double hi = origin_[a] + static_cast<double>(c[a] + r + 1) * cell_ - slack_;
        bound = std::min({bound, q[a] - lo, hi - q[a]});
      }
      if (bound > 0.0 && static_cast<double>(out.back().first) < bound * bound * (1.0 - 1e-6)) return;
    }
  }
}

void NeighbourGrid::nearestKByCells(const float* q, std::size_t want, std::vector<std::pair<float, int>>& out) const {
  // Each occupied cell's least possible d2 to q (its box grown by the slack), nearest first;
  // a cell whose bound exceeds the k-th found cannot hold a nearer point. The same k distances
  // as the ring walk (out holds those already found; inserting a point twice is avoided by
  // starting over).
  out.clear();
  std::vector<std::pair<double, std::uint32_t>> order(cell_key_.size());
  for (std::size_t c = 0; c < cell_key_.size(); ++c) {
    const std::uint64_t key = cell_key_[c];
    const std::int64_t idx[3] = {static_cast<std::int64_t>(key >> (2 * kBits)), static_cast<std::int64_t>((key >> kBits) & kMaxCoord),
                                 static_cast<std::int64_t>(key & kMaxCoord)};
    double m2 = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double lo = origin_[a] + static_cast<double>(idx[a]) * cell_ - slack_, hi = lo + cell_ + 2 * slack_;
      const double d = q[a] < lo ? lo - q[a] : (q[a] > hi ? q[a] - hi : 0.0);
      m2 += d * d;
    }
    order[c] = {m2, static_cast<std::uint32_t>(c)};
  }
  std::sort(order.begin(), order.end());
  for (const auto& [m2, c] : order) {
    if (out.size() == want && m2 * (1.0 - 1e-6) > out.back().first) break;
    for (std::uint32_t s = cell_start_[c]; s < cell_start_[c + 1]; ++s) insertK(out, want, dist2(q, &pos_[3 * std::size_t(s)]), ids_[s]);
  }
}

void NeighbourGrid::block(std::size_t c, std::int64_t ring, std::vector<std::pair<std::uint32_t, std::uint32_t>>& runs) const {
  runs.clear();
  const std::uint64_t key = cell_key_[c];
  const auto ci = static_cast<std::int64_t>(key >> (2 * kBits)), cj = static_cast<std::int64_t>((key >> kBits) & kMaxCoord),
             cl = static_cast<std::int64_t>(key & kMaxCoord);
  for (std::int64_t i = ci - ring; i <= ci + ring; ++i)
    for (std::int64_t j = cj - ring; j <= cj + ring; ++j) {
      std::uint32_t b, e;
      columnRange(i, j, cl - ring, cl + ring, b, e);
      if (b == e) continue;
      if (!runs.empty() && runs.back().second == b) runs.back().second = e;  // consecutive: one run
      else runs.emplace_back(b, e);
    }
}

bool NeighbourGrid::blockHolds(std::size_t c, std::int64_t ring, const float* q, float d2) const {
  const std::uint64_t key = cell_key_[c];
  const std::int64_t cc[3] = {static_cast<std::int64_t>(key >> (2 * kBits)), static_cast<std::int64_t>((key >> kBits) & kMaxCoord),
                              static_cast<std::int64_t>(key & kMaxCoord)};
  double bound = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double lo = origin_[a] + static_cast<double>(cc[a] - ring) * cell_ + slack_;
    const double hi = origin_[a] + static_cast<double>(cc[a] + ring + 1) * cell_ - slack_;
    bound = std::min({bound, q[a] - lo, hi - q[a]});
  }
  return bound > 0.0 && static_cast<double>(d2) < bound * bound * (1.0 - 1e-6);
}

}  // namespace dingdent::filters::detail
