#pragma once
// A uniform hash grid over a point set: points sorted by cell (the longest bounding-box axis
// most significant), a hash table from cell key to its run of points, and the points' float
// coordinates copied in cell order (by axis) so a neighbourhood scan reads contiguous memory.
// Internal to the surface module.
#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "dingdent/common/parallel.h"

namespace dingdent::surface::detail {

class SpatialGrid {
public:
  static constexpr int kBits = 21;
  static constexpr std::int64_t kMaxCoord = (std::int64_t(1) << kBits) - 1;

  // pos: 3 floats per point. bb_min/bb_max: their bounding box. Throws dingdent::InputError
  // when the cell is so small the grid would need more than 2^21 cells along an axis.
  void build(const std::vector<float>& pos, double cell, const Eigen::Vector3d& bb_min,
             const Eigen::Vector3d& bb_max, const ParallelLoops& par);

  double cell() const { return cell_; }
  int majorAxis() const { return axis_[0]; }
  // Point ids in cell order (a permutation of 0..n-1).
  const std::vector<std::uint32_t>& order() const { return ids_; }
  // Makes ids() the identity after the caller reordered its points by order().
  void setIdentityOrder();
  // Start of every column along the major axis in order() (size columns()+1).
  const std::vector<std::uint32_t>& columnStarts() const { return col_start_; }

  // Calls f(id, const float* xyz) for every point in the cells overlapping the axis-aligned
  // box [lo, hi]. Order is deterministic (cell order, then point order).
  template <class F>
  void forEachInBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, F&& f) const {
    forEachRunInBox(lo, hi, [&](std::uint32_t begin, std::uint32_t end) {
      for (std::uint32_t s = begin; s < end; ++s) {
        const float q[3] = {cx_[s], cy_[s], cz_[s]};
        f(ids_[s], static_cast<const float*>(q));
      }
    });
  }

  // The points of the cells overlapping the box as runs of consecutive slots, in slot order:
  // f(begin, end) once per row of cells (the row's cells overlapping the box hold consecutive
  // points). forEachInBox walks these runs.
  // Slot s holds point ids()[s] at xs()[s], ys()[s], zs()[s].
  template <class F>
  void forEachRunInBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, F&& f) const {
    std::int64_t a[3], b[3];
    for (int k = 0; k < 3; ++k) {
      const int ax = axis_[k];
      a[k] = clampCoord(static_cast<std::int64_t>((lo[ax] - origin_[ax]) * inv_));
      b[k] = clampCoord(static_cast<std::int64_t>((hi[ax] - origin_[ax]) * inv_));
    }
    if (b[0] >= static_cast<std::int64_t>(col_first_row_.size()) - 1)
      b[0] = static_cast<std::int64_t>(col_first_row_.size()) - 2;
    const auto a1 = static_cast<std::uint32_t>(a[1]), b1 = static_cast<std::uint32_t>(b[1]);
    const auto a2 = static_cast<std::uint32_t>(a[2]), b2 = static_cast<std::uint32_t>(b[2]);
    for (std::int64_t i0 = a[0]; i0 <= b[0]; ++i0) {
      const std::uint32_t* rows_begin = row_i1_.data() + col_first_row_[i0];
      const std::uint32_t* rows_end = row_i1_.data() + col_first_row_[i0 + 1];
      for (const std::uint32_t* r = lowerBound(rows_begin, rows_end, a1); r != rows_end && *r <= b1; ++r) {
        const std::size_t row = static_cast<std::size_t>(r - row_i1_.data());
        const std::uint32_t cend = row_first_cell_[row + 1];
        std::uint32_t c = row_first_cell_[row];
        while (c < cend && cell_i2_[c] < a2) ++c;
        std::uint32_t d = c;
        while (d < cend && cell_i2_[d] <= b2) ++d;
        if (c < d) f(cell_start_[c], cell_start_[d]);
      }
    }
  }
  const std::uint32_t* ids() const { return ids_.data(); }
  const float* xs() const { return cx_.data(); }
  const float* ys() const { return cy_.data(); }
  const float* zs() const { return cz_.data(); }

private:
  static std::int64_t clampCoord(std::int64_t c) { return c < 0 ? 0 : (c > kMaxCoord ? kMaxCoord : c); }
  static std::uint64_t makeKey(std::int64_t i0, std::int64_t i1, std::int64_t i2) {
    return (std::uint64_t(i0) << (2 * kBits)) | (std::uint64_t(i1) << kBits) | std::uint64_t(i2);
  }
  static const std::uint32_t* lowerBound(const std::uint32_t* first, const std::uint32_t* last, std::uint32_t v) {
    // Rows per column are few: a short binary search, then the caller walks forward.
    std::size_t count = static_cast<std::size_t>(last - first);
    while (count > 0) {
      const std::size_t step = count / 2;
      const std::uint32_t* it = first + step;
      if (*it < v) {
        first = it + 1;
        count -= step + 1;
      } else {
        count = step;
      }
    }
    return first;
  }

  double cell_ = 1.0, inv_ = 1.0;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  int axis_[3] = {0, 1, 2};
  // Sorted cells, grouped in rows (same i0, i1), rows grouped in columns (same i0); every
  // array follows the sorted point order, so a neighbourhood query stays in a few cache lines.
  std::vector<std::uint32_t> col_first_row_;   // per i0 (dense), first row; size columns + 1
  std::vector<std::uint32_t> row_i1_;          // per row, its i1 (sorted within a column)
  std::vector<std::uint32_t> row_first_cell_;  // per row, first cell; size rows + 1
  std::vector<std::uint32_t> cell_i2_;         // per cell, its i2 (sorted within a row)
  std::vector<std::uint32_t> cell_start_;      // per cell, first point; size cells + 1
  std::vector<std::uint32_t> ids_;
  std::vector<float> cx_, cy_, cz_;  // coordinates in cell order, by axis (scans four at a time)
  std::vector<std::uint32_t> col_start_;
};

}  // namespace dingdent::surface::detail
