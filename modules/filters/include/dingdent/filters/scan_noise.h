#pragma once
// The scanner's white noise as scanned: how far a sample lies from the plane of its nearest
// neighbours, before any stage has averaged points (a voxel grid's centroid of n points has
// 1/sqrt(n) of it, the smoothing less still). A deformation shallower than this is within what
// the scanner cannot tell from its own noise, however flat the resampled mesh makes it look:
// on a 10 M-point panel at 0.1 mm the voxel grid's and the smoothing's patterns 0.03 mm deep
// stand out of the mesh's 0.005 mm while the scanner's sigma is 0.05 mm.
#include <cstddef>

#include "dingdent/geometry/cloud_fwd.h"

namespace dingdent::filters {

struct ScanNoiseSettings {
  int neighbours = 10;         // the plane is fitted to this many nearest points (not the sample)
  std::size_t sample = 20000;  // at most this many points are measured (evenly strided)
};

// 1.4826 x the median distance of the sampled points from their neighbours' least-squares
// plane, divided by sqrt(1 + 1 / neighbours) (the plane's own noise): the sigma of white
// noise on a smooth surface. A design line or a deformation touches few samples, so the
// median does not see them; on a coarse scan of a curved panel the plane's sagitta over the
// neighbours adds to it. 0 for fewer than neighbours + 1 finite points.
double scanWhiteNoise(const Cloud& cloud, const ScanNoiseSettings& settings = {});

}  // namespace dingdent::filters
