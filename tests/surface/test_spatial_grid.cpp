// The ball-pivoting grid's box scans (forEachRunInBox, which findCandidate filters four points
// at a time, and forEachInBox over the same runs) against every point: each point inside the
// box reported once, nothing from beyond the cells around it, in slot order, and the by-axis
// coordinates those of the input points.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "spatial_grid.h"

namespace {
using dingdent::ParallelLoops;
using dingdent::surface::detail::SpatialGrid;

TEST(SpatialGrid, BoxScansHoldEveryPointOfTheBoxOnceInSlotOrder) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-20.0f, 20.0f), h(-0.5f, 0.5f);
  for (int shape = 0; shape < 3; ++shape) {
    std::vector<float> pos;
    for (int i = 0; i < 20000; ++i) {
      const float x = u(rng), y = u(rng);
      const float z = shape == 0 ? h(rng) : shape == 1 ? 0.02f * x * x + h(rng) : u(rng);  // plane, curve, volume
      pos.insert(pos.end(), {x, y, z});
    }
    for (int i = 0; i < 200; ++i) pos.insert(pos.end(), {1.0f, 2.0f, 0.0f});  // duplicates in one cell
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e30), hi = Eigen::Vector3d::Constant(-1e30);
    for (std::size_t i = 0; i < pos.size(); i += 3)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], double(pos[i + k]));
        hi[k] = std::max(hi[k], double(pos[i + k]));
      }
    for (double cell : {0.3, 1.0, 3.0}) {
      SpatialGrid grid;
      grid.build(pos, cell, lo, hi, ParallelLoops(1));
      for (std::size_t s = 0; s < pos.size() / 3; ++s) {
        const std::uint32_t id = grid.ids()[s];
        ASSERT_EQ(grid.xs()[s], pos[3 * id]);
        ASSERT_EQ(grid.ys()[s], pos[3 * id + 1]);
        ASSERT_EQ(grid.zs()[s], pos[3 * id + 2]);
      }
      std::uniform_real_distribution<double> c(-25.0, 25.0), e(0.0, 4.0 * cell);
      for (int q = 0; q < 300; ++q) {
        const Eigen::Vector3d m(c(rng), c(rng), shape == 2 ? c(rng) : 0.0);
        const Eigen::Vector3d half(e(rng), e(rng), e(rng));
        using Seen = std::pair<std::uint32_t, std::array<float, 3>>;
        std::vector<Seen> by_point, by_run;
        std::vector<std::uint32_t> slots;
        grid.forEachInBox(m - half, m + half, [&](std::uint32_t id, const float* p) {
          by_point.push_back({id, {p[0], p[1], p[2]}});
        });
        grid.forEachRunInBox(m - half, m + half, [&](std::uint32_t b, std::uint32_t end) {
          ASSERT_LT(b, end);
          for (std::uint32_t s = b; s < end; ++s) {
            slots.push_back(s);
            by_run.push_back({grid.ids()[s], {grid.xs()[s], grid.ys()[s], grid.zs()[s]}});
          }
        });
        for (std::size_t k = 1; k < slots.size(); ++k) ASSERT_LT(slots[k - 1], slots[k]) << "slot order, each once";
        std::vector<char> reported(pos.size() / 3, 0);
        for (const auto& [id, xyz] : by_run) reported[id] = 1;
        for (std::size_t id = 0; id < reported.size(); ++id) {
          bool inside = true, near = true;
          for (int k = 0; k < 3; ++k) {
            const double v = pos[3 * id + k];
            inside = inside && v >= m[k] - half[k] && v <= m[k] + half[k];
            near = near && v >= m[k] - half[k] - cell - 1e-6 && v <= m[k] + half[k] + cell + 1e-6;
          }
          if (inside) {
            ASSERT_TRUE(reported[id]) << "point " << id << " inside the box not reported";
          }
          if (!near) {
            ASSERT_FALSE(reported[id]) << "point " << id << " beyond the box's cells reported";
          }
        }
        ASSERT_EQ(by_point, by_run) << "shape " << shape << ", cell " << cell << ", query " << q;
      }
    }
  }
}
}  // namespace
