#pragma once
// FLANN's L2_Simple in float, in its order: ((dx dx) + dy dy) + dz dz. The grids that replace
// PCL's k-d tree compute distances exactly so, to give its results bit for bit.
namespace dingdent::filters::detail {

inline float flannDist2(const float* q, const float* p) {
  const float dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2];
  float r = dx * dx;
  r += dy * dy;
  r += dz * dz;
  return r;
}

}  // namespace dingdent::filters::detail
