#include "spatial_grid.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <utility>

#include "dingdent/common/error.h"

namespace dingdent::surface::detail {

void SpatialGrid::build(const std::vector<float>& pos, double cell, const Eigen::Vector3d& bb_min,
                        const Eigen::Vector3d& bb_max, const ParallelLoops& par) {
  const std::size_t n = pos.size() / 3;
  cell_ = cell;
  inv_ = 1.0 / cell;
  origin_ = bb_min - Eigen::Vector3d::Constant(cell);
  const Eigen::Vector3d ext = bb_max - bb_min;
  // Longest axis first: it is the most significant in the key and the slab direction.
  axis_[0] = 0; axis_[1] = 1; axis_[2] = 2;
  std::sort(axis_, axis_ + 3, [&](int x, int y) { return ext[x] > ext[y] || (ext[x] == ext[y] && x < y); });
  std::int64_t dims[3];
  for (int k = 0; k < 3; ++k) {
    const double d = std::floor((bb_max[axis_[k]] - origin_[axis_[k]]) * inv_) + 2.0;
    if (!(d < double(kMaxCoord)))
      throw InputError("ball pivoting", "the cloud spans " + std::to_string(ext[axis_[k]]) +
                                            " mm, too many cells of " + std::to_string(cell) +
                                            " mm (is the radius far too small, or the cloud not in mm?)");
    dims[k] = static_cast<std::int64_t>(d);
  }

  // Counting sort by the major coordinate, then each column sorted by full key.
  std::vector<std::uint64_t> keys(n);
  std::vector<std::uint32_t> col(n);
  par.forEach(static_cast<std::int64_t>(n), 8192, [&](std::int64_t i) {
    std::int64_t c[3];
    for (int k = 0; k < 3; ++k)
      c[k] = clampCoord(static_cast<std::int64_t>((double(pos[3 * i + axis_[k]]) - origin_[axis_[k]]) * inv_));
    keys[i] = makeKey(c[0], c[1], c[2]);
    col[i] = static_cast<std::uint32_t>(c[0]);
  });
  const std::size_t ncol = static_cast<std::size_t>(dims[0]) + 1;
  col_start_.assign(ncol + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++col_start_[col[i] + 1];
  for (std::size_t c = 0; c < ncol; ++c) col_start_[c + 1] += col_start_[c];
  std::vector<std::pair<std::uint64_t, std::uint32_t>> sorted(n);
  {
    std::vector<std::uint32_t> fill(col_start_.begin(), col_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) sorted[fill[col[i]]++] = {keys[i], static_cast<std::uint32_t>(i)};
  }
  par.forEach(n > 20000 ? static_cast<std::int64_t>(ncol) : 0, 4, [&](std::int64_t c) {
    std::sort(sorted.begin() + col_start_[c], sorted.begin() + col_start_[c + 1]);
  });
  if (n <= 20000)  // small: not worth waking threads
    for (std::size_t c = 0; c < ncol; ++c) std::sort(sorted.begin() + col_start_[c], sorted.begin() + col_start_[c + 1]);

  ids_.resize(n);
  cx_.resize(n);
  cy_.resize(n);
  cz_.resize(n);
  par.forEach(static_cast<std::int64_t>(n), 8192, [&](std::int64_t s) {
    const std::uint32_t id = sorted[s].second;
    ids_[s] = id;
    cx_[s] = pos[3 * id];
    cy_[s] = pos[3 * id + 1];
    cz_[s] = pos[3 * id + 2];
  });
  // Cells are the runs of equal keys; rows the runs of equal (i0, i1).
  cell_start_.clear();
  cell_i2_.clear();
  row_i1_.clear();
  row_first_cell_.clear();
  col_first_row_.assign(ncol + 1, 0);
  const std::uint64_t mask2 = (std::uint64_t(1) << kBits) - 1;
  std::uint64_t last_row = ~std::uint64_t(0);
  for (std::size_t s = 0; s < n; ++s) {
    const std::uint64_t key = sorted[s].first;
    if (s > 0 && key == sorted[s - 1].first) continue;
    const std::uint64_t row = key >> kBits;
    if (row != last_row) {
      const auto i0 = static_cast<std::size_t>(row >> kBits);
      ++col_first_row_[i0 + 1];
      row_i1_.push_back(static_cast<std::uint32_t>(row & mask2));
      row_first_cell_.push_back(static_cast<std::uint32_t>(cell_i2_.size()));
      last_row = row;
    }
    cell_start_.push_back(static_cast<std::uint32_t>(s));
    cell_i2_.push_back(static_cast<std::uint32_t>(key & mask2));
  }
  cell_start_.push_back(static_cast<std::uint32_t>(n));
  row_first_cell_.push_back(static_cast<std::uint32_t>(cell_i2_.size()));
  for (std::size_t c = 0; c < ncol; ++c) col_first_row_[c + 1] += col_first_row_[c];
}

void SpatialGrid::setIdentityOrder() { std::iota(ids_.begin(), ids_.end(), 0u); }

}  // namespace dingdent::surface::detail
