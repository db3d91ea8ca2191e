#pragma once
// Synthetic panels for the analysis tests: a regular grid over a flat or gently curved
// surface, cosine bumps (bump.h: height > 0 a ding, < 0 a dent) of known position and size,
// Gaussian noise along z.
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "bump.h"
#include "dingdent/geometry/triangle_mesh.h"
#include "grid_triangles.h"

namespace dingdent::test {

struct PanelSpec {
  float size_x = 200.0f, size_y = 200.0f;  // mm
  float spacing = 1.0f;                    // grid spacing, mm
  float curvature_radius = 0.0f;           // 0: flat; else a cylinder bent along x
  float noise = 0.0f;                      // sd along z, mm
  std::vector<Bump> bumps;
  // A character line: a smooth step of this height (mm) across x = crease_x, width crease_width.
  float crease_height = 0.0f, crease_x = 0.0f, crease_width = 4.0f;
  // Uneven density: grid columns at x = size_x * (u + (warp - 1) u^2) / warp (u uniform),
  // so the spacing grows from 1/warp to (2 warp - 1)/warp times the mean; 1 = even.
  float warp = 1.0f;
  unsigned seed = 1;
};

inline float panelHeight(const PanelSpec& spec, float x, float y) {
  float z = 0.0f;
  if (spec.curvature_radius > 0.0f) {
    const float dx = x - 0.5f * spec.size_x;
    z += spec.curvature_radius - std::sqrt(std::max(0.0f, spec.curvature_radius * spec.curvature_radius - dx * dx));
    z = -z;
  }
  if (spec.crease_height != 0.0f)
    z += spec.crease_height * 0.5f * (1.0f + std::tanh((x - spec.crease_x) / (0.5f * spec.crease_width)));
  for (const Bump& b : spec.bumps) z += bumpHeightAt(b, std::hypot(x - b.cx, y - b.cy));
  return z;
}

inline geometry::TriangleMesh makePanel(const PanelSpec& spec) {
  geometry::TriangleMesh mesh;
  const int nx = static_cast<int>(std::lround(spec.size_x / spec.spacing)) + 1;
  const int ny = static_cast<int>(std::lround(spec.size_y / spec.spacing)) + 1;
  std::mt19937 rng(spec.seed);
  std::normal_distribution<float> noise(0.0f, spec.noise > 0.0f ? spec.noise : 1.0f);
  mesh.vertices.reserve(static_cast<std::size_t>(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const float u = static_cast<float>(i) / static_cast<float>(nx - 1);
      const float x = spec.warp == 1.0f ? i * spec.spacing : spec.size_x * (u + (spec.warp - 1.0f) * u * u) / spec.warp;
      const float y = j * spec.spacing;
      float z = panelHeight(spec, x, y);
      if (spec.noise > 0.0f) z += noise(rng);
      mesh.vertices.emplace_back(x, y, z);
    }
  addGridTriangles(mesh, nx, ny);
  return mesh;
}

}  // namespace dingdent::test
