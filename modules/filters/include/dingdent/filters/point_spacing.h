#pragma once
#include "dingdent/geometry/cloud_fwd.h"

namespace dingdent::filters {

// Mean distance from a point to its nearest neighbour (mm), over an evenly strided sample
// of at most `sample` points, so it stays cheap on millions of points. 0 for < 2 points.
// Exactly what pcl::KdTreeFLANN's nearest neighbours give (tests/filters); non-finite points
// are left out.
double meanPointSpacing(const Cloud& cloud, std::size_t sample = 20000);

}  // namespace dingdent::filters
