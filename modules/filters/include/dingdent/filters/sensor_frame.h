#pragma once
// Whether a cloud is in its sensor's own frame: the rays from the origin through its points
// fall on a pixel grid. Used to tell which side is outside when nothing else in the input
// says where the scanner stood (docs/design.md, "Orientation: which side is outside").
//
// Why it is evidence: a stereo, structured-light or time-of-flight camera computes each point
// from its pixel, x = (column - cx) z / f and y = (row - cy) z / f, in its own frame. So x / z
// takes one value per pixel column and y / z one per row, whatever the surface, and that holds
// after the invalid pixels are dropped and the grid is written as a loose list of points
// (PCL's default VIEWPOINT 0 0 0 then says nothing). Seen from any other point, or after the
// cloud was moved into a car's frame, the ratios spread continuously (but for a degenerate
// case: a plane whose depth is constant along the image's columns, moved along them).
//
// The test, on at most max_points points picked with a fixed stride: nearly all points in
// front of the origin along z (98%); x / z and y / z each sorted and grouped where neighbours
// differ by at most `tolerance`; a grid when each has at least 8 groups, at least 3 points per
// group on average, and the groups together cover at most 5% of the ratios' span (a pixel's
// group is a point, a pitch of 1e-3 to 1e-2 from the next; continuous ratios, however many,
// run together into groups that cover most of it: a car-frame scan of 1.6 M points read 0.89
// and 0.94, where a test by the mean pitch alone had taken it for a camera's).
#include <cstddef>

#include "dingdent/geometry/cloud_fwd.h"

namespace dingdent::filters {

struct SensorFrameSettings {
  std::size_t max_points = 200000;
  double tolerance = 1e-5;  // of x / z and y / z: float coordinates keep a pixel's ratio to ~1e-7
};

bool raysFromOriginOnPixelGrid(const Cloud& cloud, const SensorFrameSettings& settings = {});

}  // namespace dingdent::filters
