#pragma once
// Synthetic clouds with exact normals for the surface tests.
#include <cstddef>

#include "dingdent/geometry/cloud_fwd.h"

namespace dingdent::test {

// n points spread evenly over a sphere of the given radius (Fibonacci lattice), outward normals.
CloudPtr makeSphereCloud(std::size_t n, double radius);

// n x n points on a regular grid of spacing h in the z = 0 plane, normals +z.
CloudPtr makeGridCloud(int n, double h);

// A curved panel (a cylinder section of the given bend radius, axis along y) over
// [0, width] x [0, height] in arc length x straight length: jittered grid whose spacing grows
// from `spacing` at x = 0 to `spacing * density_ratio` at x = width, Gaussian noise of `noise`
// mm along the normal, border points kept on the border. Normals are the exact surface normals
// (pointing away from the bend axis). Its true area is width * height.
CloudPtr makeCurvedPanelCloud(double width, double height, double spacing, double density_ratio, double noise,
                              double bend_radius, unsigned seed);

}  // namespace dingdent::test
