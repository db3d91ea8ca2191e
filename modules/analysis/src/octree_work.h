#pragma once
// The octree analysis's working types (internal to octree_analysis.cpp): an element's w n,
// a node's running sums, one computed level while the reduction runs, and the cell index and
// Morton key of a coordinate.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "dingdent/analysis/morton.h"
#include "dingdent/common/parallel.h"

namespace dingdent::analysis::detail {

// One element's w * n, n its unit normal (zero: no normal). For area weights w = |w n| (half
// the cross product's length), for uniform weights w = 1.
struct WeightedNormal {
  float x, y, z;
};

// A node's running sums: W, sum w n, C = sum w |n|^2, and its element count. Keeping C (instead
// of assuming |n| = 1) makes sigma^2 = C/W - |B/W|^2 an identity for the stored normals: with
// area weights w = |w n| in double, C = W exactly; with uniform weights C = sum |n|^2.
struct Sums {
  double w = 0, bx = 0, by = 0, bz = 0, c = 0;
  std::uint32_t count = 0;
  void add(const WeightedNormal& e, bool area) {
    const double d2 = double(e.x) * e.x + double(e.y) * e.y + double(e.z) * e.z;
    if (!(d2 > 0.0)) return;
    const double we = area ? std::sqrt(d2) : 1.0;
    w += we;
    bx += e.x;
    by += e.y;
    bz += e.z;
    c += area ? we : d2;
    ++count;
  }
  void add(const Sums& o) {
    w += o.w;
    bx += o.bx;
    by += o.by;
    bz += o.bz;
    c += o.c;
    count += o.count;
  }
};

// One computed level while the reduction runs.
struct LevelWork {
  int level = 0;
  std::vector<std::uint64_t> keys;
  std::vector<Sums> sums;
  std::vector<std::uint32_t> child_begin;  // into the next finer computed level; size n + 1
  std::vector<std::uint32_t> elem_begin;   // into the sorted elements; size n + 1
  std::vector<float> sigma;
  std::vector<float> s;

  std::size_t bytes() const {
    return keys.capacity() * sizeof(std::uint64_t) + sums.capacity() * sizeof(Sums) +
           (child_begin.capacity() + elem_begin.capacity()) * sizeof(std::uint32_t) +
           (sigma.capacity() + s.capacity()) * sizeof(float);
  }
};

// Run starts of a non-decreasing group sequence g(0..n-1): starts[r] is the first index of
// run r, starts.back() == n. Two passes (count, write) over fixed chunks.
template <class GroupOf>
void runStarts(std::size_t n, const GroupOf& g, const ParallelLoops& par, std::vector<std::uint32_t>& starts) {
  starts.clear();
  if (n == 0) {
    starts.push_back(0);
    return;
  }
  const std::size_t chunks = std::clamp<std::size_t>(n / 32768, 1, 64);
  auto chunkBegin = [&](std::size_t c) { return n * c / chunks; };
  std::vector<std::size_t> counts(chunks + 1, 0);
  par.forEach(chunks, 1, [&](std::size_t c_index) {
    const std::ptrdiff_t c = static_cast<std::ptrdiff_t>(c_index);
    std::size_t k = 0;
    for (std::size_t i = chunkBegin(static_cast<std::size_t>(c)), e = chunkBegin(static_cast<std::size_t>(c) + 1); i < e; ++i)
      if (i == 0 || g(i) != g(i - 1)) ++k;
    counts[static_cast<std::size_t>(c) + 1] = k;
  });
  for (std::size_t c = 0; c < chunks; ++c) counts[c + 1] += counts[c];
  starts.resize(counts[chunks] + 1);
  starts.back() = static_cast<std::uint32_t>(n);
  par.forEach(chunks, 1, [&](std::size_t c_index) {
    const std::ptrdiff_t c = static_cast<std::ptrdiff_t>(c_index);
    std::size_t w = counts[static_cast<std::size_t>(c)];
    for (std::size_t i = chunkBegin(static_cast<std::size_t>(c)), e = chunkBegin(static_cast<std::size_t>(c) + 1); i < e; ++i)
      if (i == 0 || g(i) != g(i - 1)) starts[w++] = static_cast<std::uint32_t>(i);
  });
}

inline void computeSigma(LevelWork& lw, const ParallelLoops& par) {
  const std::size_t n = lw.keys.size();
  lw.sigma.assign(n, 0.0f);
  par.forEach(n, 2048, [&](std::size_t j_index) {
    const std::ptrdiff_t j = static_cast<std::ptrdiff_t>(j_index);
    const Sums& a = lw.sums[static_cast<std::size_t>(j)];
    if (!(a.w > 0.0)) return;
    const double mx = a.bx / a.w, my = a.by / a.w, mz = a.bz / a.w;
    const double var = a.c / a.w - (mx * mx + my * my + mz * mz);
    lw.sigma[static_cast<std::size_t>(j)] = static_cast<float>(std::sqrt(std::max(var, 0.0)));
  });
}

// Fixed-size chunks for reductions whose result must not depend on the thread count.
constexpr std::size_t kChunks = 64;

// with scale = 2^k / root, clamped. scale differs between levels by exact powers of two, so a
// cell's index at level k is its index at any finer level shifted right.
inline std::uint32_t cellIndex(double coord, double origin, double scale, double max_index) {
  const double u = (coord - origin) * scale;
  // For u >= 0 truncation is floor (and needs no libm call on the generic x86-64 target).
  if (!(u > 0.0)) return 0;
  return static_cast<std::uint32_t>(u >= max_index ? max_index : u);
}
// Morton encoding by table: the spread bits of every byte value, three lookups per axis.
struct SpreadTable {
  std::uint32_t t[256];
  constexpr SpreadTable() : t() {
    for (std::uint32_t v = 0; v < 256; ++v) t[v] = static_cast<std::uint32_t>(mortonSpread(v));
  }
};
constexpr SpreadTable kSpread{};
inline std::uint64_t spreadByTable(std::uint32_t v) {
  return std::uint64_t{kSpread.t[v & 255u]} | (std::uint64_t{kSpread.t[(v >> 8) & 255u]} << 24) |
         (std::uint64_t{kSpread.t[(v >> 16) & 31u]} << 48);
}
inline std::uint64_t mortonByTable(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  return spreadByTable(x) | (spreadByTable(y) << 1) | (spreadByTable(z) << 2);
}

}  // namespace dingdent::analysis::detail
