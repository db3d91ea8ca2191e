#pragma once
// Exact neighbour searches on a uniform hash grid, giving what pcl::KdTreeFLANN (exact
// search, eps 0) gives, bit for bit, at a fraction of its cost on scans:
// - squared distances in float, computed as FLANN's L2_Simple does: ((dx dx) + dy dy) + dz dz
//   with d = query - point, in that order;
// - radius search: the points with d2 < float(r * r), sorted by (d2, index) like FLANN's
//   sorted RadiusResultSet;
// - k search: the k smallest d2 in ascending order (which of several points at exactly the
//   k-th distance is returned may differ from FLANN; the distances do not).
// Non-finite points are left out, as KdTreeFLANN leaves them out. Indices are the cloud's.
// Internal to the filters module.
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

#include "dingdent/common/parallel.h"
#include "dingdent/geometry/cloud_fwd.h"
#include "flann_distance.h"

namespace dingdent::filters::detail {

// f(i) for i in [0, n) on `threads` threads (0: dingdent::threadCount()'s default), in pieces
// of 2048; every i is independent, so results do not depend on the thread count.
template <class F>
void parallelFor(std::int64_t n, int threads, F&& f) {
  constexpr std::int64_t grain = 2048;
  if (threads == 1 || n < 2 * grain) {
    for (std::int64_t i = 0; i < n; ++i) f(i);
    return;
  }
  ParallelLoops(threads).forEach(n, grain, f);
}

class NeighbourGrid {
public:
  // cell: the grid's cell edge (mm); any positive value gives the same results, it only
  // decides the speed (about the search radius, or the k-th neighbour's distance). It is
  // enlarged when the box would need more than 2^21 cells along an axis.
  NeighbourGrid(const Cloud& cloud, double cell);

  // A cell edge for k searches on a scan, from the density of points on a surface spanning
  // the two largest sides of their bounding box.
  static double cellForK(const Cloud& cloud, int k);
  // A cell edge for radius searches: just above the radius, so the 3 x 3 x 3 cells around a
  // point's cell hold every point within the radius.
  static double cellForRadius(double radius) { return radius * 1.001; }

  std::size_t size() const { return ids_.size(); }

  // Points within sqrt(r2) of q (d2 < r2), sorted by (d2, index), into out (cleared first).
  void radius(const float* q, float r2, std::vector<std::pair<float, int>>& out) const;

  // The k nearest points to q, ascending d2, into out (cleared first; fewer when the grid
  // holds fewer than k points). The query point itself is among them when it is in the grid.
  void nearestK(const float* q, int k, std::vector<std::pair<float, int>>& out) const;

  // The same searches for every point of the grid as the query, in parallel, cell by cell
  // (the cells around a cell are looked up once for all its points): f(index, neighbours)
  // once per point, from several threads at once.
  template <class F>
  void radiusForAll(float r2, int threads, F&& f) const;
  // The same points within the radius, unsorted, as (d2, index) pairs: f(index, pairs). For
  // callers that only count or select among them (no sort per point).
  template <class F>
  void unsortedRadiusForAll(float r2, int threads, F&& f) const {
    unsortedRadiusForSome(r2, threads, [](int) { return true; }, f);
  }
  // Only for the points with want(index) true (the others are not searched from).
  template <class W, class F>
  void unsortedRadiusForSome(float r2, int threads, W&& want, F&& f) const;
  // For k searches, only the squared distances (ascending) are passed: f(index, d2s).
  template <class F>
  void nearestKDistancesForAll(int k, int threads, F&& f) const;

private:
  static std::uint32_t floatBits(float v) {
    std::uint32_t u;
    std::memcpy(&u, &v, sizeof u);
    return u;
  }
  static float bitsFloat(std::uint32_t u) {
    float v;
    std::memcpy(&v, &u, sizeof v);
    return v;
  }
  static float dist2(const float* q, const float* p) { return flannDist2(q, p); }
  std::int64_t coord(int axis, double v) const;
  // nearestK over the occupied cells ranked by distance: for a query far from every point.
  void nearestKByCells(const float* q, std::size_t want, std::vector<std::pair<float, int>>& out) const;
  // How many cells around a query's cell a radius search of squared radius r2 must visit: the
  // radius, padded for rounding and by the points' distance from their cell centres (slack_).
  std::int64_t searchRing(float r2) const {
    const double pad = std::sqrt(static_cast<double>(r2)) * (1.0 + 1e-5) + slack_;
    return static_cast<std::int64_t>(std::ceil(pad / cell_));
  }
  // The non-empty runs of points in the cells within `ring` cells of cell c (a cube).
  void block(std::size_t c, std::int64_t ring, std::vector<std::pair<std::uint32_t, std::uint32_t>>& runs) const;
  // Whether every point outside block(c, ring) is farther than sqrt(d2) from q.
  bool blockHolds(std::size_t c, std::int64_t ring, const float* q, float d2) const;
  static void insertK(std::vector<std::pair<float, int>>& best, std::size_t k, float d2, int id) {
    if (best.size() == k) {
      if (!(d2 < best.back().first)) return;  // FLANN's KNNSimpleResultSet: strictly closer
      best.pop_back();
    }
    auto it = best.end();
    while (it != best.begin() && (it - 1)->first > d2) --it;
    best.insert(it, {d2, id});
  }
  // The run of points [begin, end) in the cells (i, j, l0..l1), or begin == end when empty.
  void columnRange(std::int64_t i, std::int64_t j, std::int64_t l0, std::int64_t l1, std::uint32_t& begin,
                   std::uint32_t& end) const;

  double cell_ = 1.0, inv_ = 1.0, slack_ = 0.0;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  std::int64_t dims_[3] = {1, 1, 1};
  std::vector<std::uint64_t> cell_key_;     // occupied cells, sorted
  std::vector<std::uint32_t> cell_start_;   // first point of each cell; size cells + 1
  std::vector<std::uint32_t> col_first_cell_;  // first cell of each (i, j) column; size columns + 1
  std::vector<std::uint32_t> slots_;        // open-addressing table of columns: index + 1, 0 = empty
  std::uint64_t slot_mask_ = 0;
  int slot_shift_ = 60;
  std::vector<float> pos_;                  // xyz in cell order
  std::vector<int> ids_;                    // cloud index in cell order
};

template <class F>
void NeighbourGrid::radiusForAll(float r2, int threads, F&& f) const {
  if (!(r2 > 0.0f)) return;
  const std::int64_t ring = searchRing(r2);
  parallelFor(static_cast<std::int64_t>(cell_key_.size()), threads, [&](std::int64_t c) {
    thread_local std::vector<std::pair<std::uint32_t, std::uint32_t>> runs;
    thread_local std::vector<std::pair<float, int>> out;
    thread_local std::vector<std::uint64_t> keys;
    block(static_cast<std::size_t>(c), ring, runs);
    for (std::uint32_t s = cell_start_[c]; s < cell_start_[c + 1]; ++s) {
      const float* q = &pos_[3 * std::size_t(s)];
      std::size_t total = 0;
      for (const auto& [b, e] : runs) total += e - b;
      keys.resize(total);
      std::size_t found = 0;
      for (const auto& [b, e] : runs)
        for (std::uint32_t t = b; t < e; ++t) {
          const float d2 = dist2(q, &pos_[3 * std::size_t(t)]);
          // d2 >= +0, so its bits order as its value: (d2, index) as one integer. Written
          // always, kept when within the radius (no branch to mispredict).
          keys[found] = (std::uint64_t(floatBits(d2)) << 32) | static_cast<std::uint32_t>(ids_[t]);
          found += d2 < r2 ? 1 : 0;
        }
      keys.resize(found);
      std::sort(keys.begin(), keys.end());
      out.resize(keys.size());
      for (std::size_t k = 0; k < keys.size(); ++k)
        out[k] = {bitsFloat(static_cast<std::uint32_t>(keys[k] >> 32)), static_cast<int>(keys[k] & 0xffffffffu)};
      f(ids_[s], static_cast<const std::vector<std::pair<float, int>>&>(out));
    }
  });
}

template <class W, class F>
void NeighbourGrid::unsortedRadiusForSome(float r2, int threads, W&& want, F&& f) const {
  if (!(r2 > 0.0f)) return;
  const std::int64_t ring = searchRing(r2);
  parallelFor(static_cast<std::int64_t>(cell_key_.size()), threads, [&](std::int64_t c) {
    thread_local std::vector<std::pair<std::uint32_t, std::uint32_t>> runs;
    thread_local std::vector<std::pair<float, int>> out;
    bool any = false;
    for (std::uint32_t s = cell_start_[c]; s < cell_start_[c + 1] && !any; ++s) any = want(ids_[s]);
    if (!any) return;
    block(static_cast<std::size_t>(c), ring, runs);
    for (std::uint32_t s = cell_start_[c]; s < cell_start_[c + 1]; ++s) {
      if (!want(ids_[s])) continue;
      const float* q = &pos_[3 * std::size_t(s)];
      out.clear();
      for (const auto& [b, e] : runs)
        for (std::uint32_t t = b; t < e; ++t) {
          const float d2 = dist2(q, &pos_[3 * std::size_t(t)]);
          if (d2 < r2) out.emplace_back(d2, ids_[t]);
        }
      f(ids_[s], static_cast<const std::vector<std::pair<float, int>>&>(out));
    }
  });
}

template <class F>
void NeighbourGrid::nearestKDistancesForAll(int k, int threads, F&& f) const {
  if (k <= 0) return;
  const std::size_t want = static_cast<std::size_t>(k);
  parallelFor(static_cast<std::int64_t>(cell_key_.size()), threads, [&](std::int64_t c) {
    thread_local std::vector<std::pair<std::uint32_t, std::uint32_t>> runs;
    thread_local std::vector<float> d;
    thread_local std::vector<std::pair<float, int>> far;
    thread_local std::vector<float> all;
    block(static_cast<std::size_t>(c), 1, runs);
    std::size_t total = 0;
    for (const auto& [b, e] : runs) total += e - b;
    // The previous point's k-th distance in this cell, as a guess: the candidates within 1.5
    // times it (in d2) usually hold the k nearest, a fraction of all of them to select from.
    float guess = -1.0f;
    for (std::uint32_t s = cell_start_[c]; s < cell_start_[c + 1]; ++s) {
      const float* q = &pos_[3 * std::size_t(s)];
      all.resize(total);
      float* out = all.data();
      for (const auto& [b, e] : runs)
        for (std::uint32_t t = b; t < e; ++t) *out++ = dist2(q, &pos_[3 * std::size_t(t)]);
      // The k smallest values, ascending: from the candidates below the guess when at least k
      // are (then they include the k smallest), else from all (the same values either way).
      bool done = false;
      if (guess > 0.0f && total > want) {
        const float limit = guess * 1.5f;
        d.resize(total);
        std::size_t below = 0;
        for (std::size_t t = 0; t < total; ++t) {
          d[below] = all[t];
          below += all[t] <= limit ? 1 : 0;
        }
        if (below >= want) {
          d.resize(below);
          done = true;
        }
      }
      if (!done) d.assign(all.begin(), all.end());
      if (d.size() > want) {
        std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(want - 1), d.end());
        d.resize(want);
      }
      std::sort(d.begin(), d.end());
      if (d.size() == want) guess = d.back();
      // Rarely (a sparse spot), the k-th nearest may lie beyond the 3 x 3 x 3 cells: search
      // outward from the point instead.
      if (d.size() < want || !blockHolds(static_cast<std::size_t>(c), 1, q, d.back())) {
        nearestK(q, k, far);
        d.clear();
        for (const auto& n : far) d.push_back(n.first);
      }
      f(ids_[s], static_cast<const std::vector<float>&>(d));
    }
  });
}

}  // namespace dingdent::filters::detail
