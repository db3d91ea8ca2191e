#pragma once
// A cosine-bell deformation, the one shape and sign convention of the synthetic panels in the
// tests (dented_grid.h's meshes, synthetic_panels.h's panels).
#include <cmath>

namespace dingdent::test {

struct Bump {
  float cx, cy;      // centre, mm
  float diameter;    // mm
  float height;      // mm: > 0 a ding (toward +z, the outside), < 0 a dent
};

// The bump's displacement along +z at distance r (mm) from its centre: height at the centre,
// falling as a cosine bell to 0 at r = diameter / 2, and 0 beyond.
inline float bumpHeightAt(const Bump& b, float r) {
  if (!(r < 0.5f * b.diameter)) return 0.0f;
  return b.height * 0.5f * (1.0f + std::cos(2.0f * static_cast<float>(M_PI) * r / b.diameter));
}

}  // namespace dingdent::test
