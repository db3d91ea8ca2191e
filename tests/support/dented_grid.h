#pragma once
// A flat grid mesh with cosine-bell deformations: the simplest panel whose truth is known.
#include <cmath>
#include <random>
#include <vector>

#include "bump.h"
#include "test_support.h"

namespace dingdent::test {

// n x n vertices at spacing h over z = 0, wound to face +z, displaced by the bumps and by
// Gaussian noise of sigma; vertex normals left empty.
inline geometry::TriangleMesh makeDeformedGrid(int n, float h, const std::vector<Bump>& bumps, float sigma = 0.0f,
                                               unsigned seed = 3) {
  geometry::TriangleMesh mesh = makeGridMesh(n, h);
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, sigma > 0 ? sigma : 1.0f);
  for (auto& v : mesh.vertices) {
    for (const auto& b : bumps) v.z() += bumpHeightAt(b, std::hypot(v.x() - b.cx, v.y() - b.cy));
    if (sigma > 0) v.z() += noise(rng);
  }
  return mesh;
}

}  // namespace dingdent::test
