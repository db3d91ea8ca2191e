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

#include "bulk_range.h"
#include "flann_distance.h"

namespace dingdent::filters {
namespace {
using detail::flannDist2;

std::size_t strideFor(std::size_t size, std::size_t sample) {
  return std::max<std::size_t>(1, size / std::max<std::size_t>(1, sample));
}

}  // namespace

// What pcl::KdTreeFLANN's 2 nearest of each sampled point gave (the point itself, then its
// nearest neighbour: FLANN's d2[1]), bit for bit, without a tree over every point: the points
// are counted into columns of a 2D grid across the two largest sides of their bounding box
// (one counting sort), and each sampled point's two smallest float squared distances (itself,
// 0, and its nearest neighbour, or 0 twice for a duplicate: FLANN's d2[1]) are found ring by
// ring of columns until no unseen column can hold anything closer. Summed in sample order.
// Non-finite points are left out and not sampled (the tree was handed them as if valid, and
// asserted on such a query).
double meanPointSpacing(const Cloud& cloud, std::size_t sample) {
  const std::size_t size = cloud.size();
  if (size < 2) return 0.0;
  auto finite = [](const pcl::PointNormal& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); };
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  std::size_t valid = 0;
  for (const auto& p : cloud) {
    if (!finite(p)) continue;
    const Eigen::Vector3d v(p.x, p.y, p.z);
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
    ++valid;
  }
  if (valid < 2) return 0.0;
  // The grid spans the box of the bulk of the points (0.5 % cut off at each end of each axis,
  // read on up to 65 536 of them), not of all: a few stray reflections metres away would
  // otherwise stretch it until the whole panel fell into a handful of columns. Points outside
  // are clamped into the edge columns, which only moves them inward, so the rings' bound on
  // what is left unseen still holds: the same two nearest, as exactly.
  for (int a = 0; a < 3; ++a) {
    const auto bulk = detail::bulkRange(size, [&](std::size_t i) -> std::optional<double> {
      if (!finite(cloud[i])) return std::nullopt;
      return static_cast<double>(cloud[i].getVector3fMap()[a]);
    });
    if (bulk) {
      lo[a] = std::max(lo[a], bulk->first);
      hi[a] = std::min(hi[a], bulk->second);
    }
  }
  const Eigen::Vector3d ext = hi - lo;
  // Column axes a0, a1: the two largest extents; the columns run along the third.
  std::array<int, 3> axes = {0, 1, 2};
  std::sort(axes.begin(), axes.end(), [&](int x, int y) { return ext[x] > ext[y] || (ext[x] == ext[y] && x < y); });
  const int a0 = axes[0], a1 = axes[1];
  // About 2 points per column on a surface spanning the two sides; at most ~2 columns a point.
  double cell = std::sqrt(std::max(ext[a0] * ext[a1], 1e-12) * 2.0 / static_cast<double>(valid));
  if (!(cell > 0.0) || !std::isfinite(cell)) cell = 1.0;
  auto dimFor = [&](double c, int a) { return static_cast<std::uint64_t>(std::floor(ext[a] / c)) + 1; };
  while (dimFor(cell, a0) * dimFor(cell, a1) > 2 * static_cast<std::uint64_t>(valid) + 16) cell *= 1.25;
  const double inv = 1.0 / cell;
  const auto n0 = static_cast<std::int64_t>(dimFor(cell, a0)), n1 = static_cast<std::int64_t>(dimFor(cell, a1));
  auto coordOf = [&](double v, int a, std::int64_t n) {
    const double c = std::floor((v - lo[a]) * inv);
    if (!(c > 0.0)) return std::int64_t(0);
    return std::min(static_cast<std::int64_t>(c), n - 1);
  };
  // A point's column comes from rounded double arithmetic: it may lie this far outside the
  // column's exact box (far below a float's resolution, far above the rounding).
  const double slack = 1e-9 * (lo.cwiseAbs().maxCoeff() + hi.cwiseAbs().maxCoeff() + cell) + 1e-12;

  const std::size_t columns = static_cast<std::size_t>(n0 * n1);
  constexpr std::uint32_t kLeftOut = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> col_of(size);
  std::vector<std::uint32_t> start(columns + 1, 0);
  for (std::size_t i = 0; i < size; ++i) {
    const auto& p = cloud[i];
    if (!finite(p)) {
      col_of[i] = kLeftOut;
      continue;
    }
    const float xyz[3] = {p.x, p.y, p.z};
    const auto c = static_cast<std::uint32_t>(coordOf(xyz[a0], a0, n0) * n1 + coordOf(xyz[a1], a1, n1));
    col_of[i] = c;
    ++start[c + 1];
  }
  for (std::size_t c = 0; c < columns; ++c) start[c + 1] += start[c];
  std::vector<float> pos(3 * valid);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < size; ++i) {
      if (col_of[i] == kLeftOut) continue;
      const std::uint32_t s = fill[col_of[i]]++;
      pos[3 * std::size_t(s)] = cloud[i].x;
      pos[3 * std::size_t(s) + 1] = cloud[i].y;
      pos[3 * std::size_t(s) + 2] = cloud[i].z;
    }
  }

  const std::size_t stride = strideFor(size, sample);
  double sum = 0.0;
  std::size_t n = 0;
  const std::int64_t last_ring = std::max(n0, n1);
  for (std::size_t i = 0; i < size; i += stride) {
    if (col_of[i] == kLeftOut) continue;
    const float q[3] = {cloud[i].x, cloud[i].y, cloud[i].z};
    const std::int64_t c0 = coordOf(q[a0], a0, n0), c1 = coordOf(q[a1], a1, n1);
    // The two smallest d2 so far, best[0] <= best[1].
    float best[2] = {std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity()};
    std::size_t seen = 0;
    for (std::int64_t r = 0;; ++r) {
      for (std::int64_t u = c0 - r; u <= c0 + r; ++u) {
        if (u < 0 || u >= n0) continue;
        const bool edge_row = u == c0 - r || u == c0 + r;
        for (std::int64_t w = c1 - r; w <= c1 + r; w += (edge_row || r == 0) ? 1 : 2 * r) {
          if (w < 0 || w >= n1) continue;
          const std::size_t c = static_cast<std::size_t>(u * n1 + w);
          for (std::uint32_t s = start[c]; s < start[c + 1]; ++s) {
            const float d2 = flannDist2(q, &pos[3 * std::size_t(s)]);
            ++seen;
            if (d2 < best[1]) {
              if (d2 < best[0]) {
                best[1] = best[0];
                best[0] = d2;
              } else {
                best[1] = d2;
              }
            }
          }
        }
      }
      if (r >= last_ring) break;
      if (seen >= 2) {
        // Every point outside rings 0..r is at least this far from q across the columns.
        const double lo0 = lo[a0] + static_cast<double>(c0 - r) * cell - slack;
        const double hi0 = lo[a0] + static_cast<double>(c0 + r + 1) * cell + slack;
        const double lo1 = lo[a1] + static_cast<double>(c1 - r) * cell - slack;
        const double hi1 = lo[a1] + static_cast<double>(c1 + r + 1) * cell + slack;
        double bound = std::numeric_limits<double>::infinity();
        if (c0 - r > 0) bound = std::min(bound, double(q[a0]) - lo0);
        if (c0 + r + 1 < n0) bound = std::min(bound, hi0 - double(q[a0]));
        if (c1 - r > 0) bound = std::min(bound, double(q[a1]) - lo1);
        if (c1 + r + 1 < n1) bound = std::min(bound, hi1 - double(q[a1]));
        // A float d2 is within a few ulps of the exact squared distance.
        if (bound > 0.0 && bound * bound * (1.0 - 1e-6) > double(best[1])) break;
      }
    }
    if (seen >= 2) {
      sum += std::sqrt(static_cast<double>(best[1]));
      ++n;
    }
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}

}  // namespace dingdent::filters
