#pragma once
// A uniform hash grid over a point set: points sorted by cell (the longest bounding-box axis
// most significant), a hash table from cell key to its run of points, and the points' float
// coordinates copied in cell order so a neighbourhood scan reads contiguous memory.
// Internal to the surface module.
#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace dingdent::surface::detail {

class SpatialGrid {
public:
  static constexpr int kBits = 21;
  static constexpr std::int64_t kMaxCoord = (std::int64_t(1) << kBits) - 1;

  // pos: 3 floats per point. bb_min/bb_max: their bounding box. Throws dingdent::InputError
  // when the cell is so small the grid would need more than 2^21 cells along an axis.
  void build(const std::vector<float>& pos, double cell, const Eigen::Vector3d& bb_min,
             const Eigen::Vector3d& bb_max, int threads);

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
    std::int64_t a[3], b[3];
    for (int k = 0; k < 3; ++k) {
      const int ax = axis_[k];
      a[k] = clampCoord(static_cast<std::int64_t>((lo[ax] - origin_[ax]) * inv_));
      b[k] = clampCoord(static_cast<std::int64_t>((hi[ax] - origin_[ax]) * inv_));
    }
    for (std::int64_t i0 = a[0]; i0 <= b[0]; ++i0)
      for (std::int64_t i1 = a[1]; i1 <= b[1]; ++i1)
        for (std::int64_t i2 = a[2]; i2 <= b[2]; ++i2) {
          const std::uint32_t c = find(makeKey(i0, i1, i2));
          if (c == kNoCell) continue;
          const std::uint32_t end = cell_start_[c + 1];
          for (std::uint32_t s = cell_start_[c]; s < end; ++s) f(ids_[s], &cpos_[3 * std::size_t(s)]);
        }
  }

private:
  static constexpr std::uint32_t kNoCell = 0xffffffffu;
  static std::int64_t clampCoord(std::int64_t c) { return c < 0 ? 0 : (c > kMaxCoord ? kMaxCoord : c); }
  static std::uint64_t makeKey(std::int64_t i0, std::int64_t i1, std::int64_t i2) {
    return (std::uint64_t(i0) << (2 * kBits)) | (std::uint64_t(i1) << kBits) | std::uint64_t(i2);
  }
  std::uint32_t find(std::uint64_t key) const {
    std::uint64_t h = (key * 0x9E3779B97F4A7C15ull) >> shift_;
    while (true) {
      const std::uint64_t k = hkeys_[h];
      if (k == key) return hval_[h];
      if (k == kEmptyKey) return kNoCell;
      h = (h + 1) & mask_;
    }
  }
  static constexpr std::uint64_t kEmptyKey = ~std::uint64_t(0);

  double cell_ = 1.0, inv_ = 1.0;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  int axis_[3] = {0, 1, 2};
  std::vector<std::uint64_t> hkeys_;
  std::vector<std::uint32_t> hval_;
  std::uint64_t mask_ = 0;
  int shift_ = 63;
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> ids_;
  std::vector<float> cpos_;
  std::vector<std::uint32_t> col_start_;
};

}  // namespace dingdent::surface::detail
