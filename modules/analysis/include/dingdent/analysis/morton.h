#pragma once
// Morton (Z-order) keys of octree cells: the bits of the integer cell coordinates
// interleaved, x in bit 0, y in bit 1, z in bit 2, then x in bit 3, ... Up to 21 bits per
// axis fit a 64-bit key. A cell's parent at the next coarser level is key >> 3, so sorting
// by the finest key lists every coarser cell's content contiguously.
#include <cstdint>

namespace dingdent::analysis {

constexpr int kMaxMortonLevel = 21;

// 0b...abc -> 0b...a00b00c (21 bits in, 63 bits out).
constexpr std::uint64_t mortonSpread(std::uint64_t v) {
  v &= 0x1fffffULL;
  v = (v | (v << 32)) & 0x001f00000000ffffULL;
  v = (v | (v << 16)) & 0x001f0000ff0000ffULL;
  v = (v | (v << 8)) & 0x100f00f00f00f00fULL;
  v = (v | (v << 4)) & 0x10c30c30c30c30c3ULL;
  v = (v | (v << 2)) & 0x1249249249249249ULL;
  return v;
}

// The inverse of mortonSpread: picks every third bit.
constexpr std::uint32_t mortonCompact(std::uint64_t v) {
  v &= 0x1249249249249249ULL;
  v = (v | (v >> 2)) & 0x10c30c30c30c30c3ULL;
  v = (v | (v >> 4)) & 0x100f00f00f00f00fULL;
  v = (v | (v >> 8)) & 0x001f0000ff0000ffULL;
  v = (v | (v >> 16)) & 0x001f00000000ffffULL;
  v = (v | (v >> 32)) & 0x1fffffULL;
  return static_cast<std::uint32_t>(v);
}

constexpr std::uint64_t mortonEncode(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  return mortonSpread(x) | (mortonSpread(y) << 1) | (mortonSpread(z) << 2);
}

struct CellCoord {
  std::uint32_t x = 0, y = 0, z = 0;
};

constexpr CellCoord mortonDecode(std::uint64_t key) {
  return CellCoord{mortonCompact(key), mortonCompact(key >> 1), mortonCompact(key >> 2)};
}

}  // namespace dingdent::analysis
