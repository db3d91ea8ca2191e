#pragma once
#include <cstddef>

#include "dingdent/geometry/cloud_fwd.h"

namespace dingdent::filters {

// Which point counts as a sampled point's neighbour.
enum class SpacingNeighbour {
  // What pcl::KdTreeFLANN's 2 nearest give (its d2[1], float squared distances): a duplicate
  // of the point is its neighbour, at distance 0. The filters' and the context's spacing.
  KdTreeSecond,
  // The nearest point at another position (a duplicate is not a neighbour), squared distances
  // in double: the surface module's ball and search radii, as they always were measured.
  NearestDistinct,
};

struct PointSpacingSettings {
  std::size_t sample = 20000;  // at most this many points are measured (evenly strided)
  SpacingNeighbour neighbour = SpacingNeighbour::KdTreeSecond;
  bool operator==(const PointSpacingSettings& o) const { return sample == o.sample && neighbour == o.neighbour; }
};

// The surface module's measure (ball pivoting, greedy projection, `dingdent reconstruct`).
inline constexpr PointSpacingSettings kSurfaceSpacing{50000, SpacingNeighbour::NearestDistinct};

// Mean distance from a point to its neighbour (mm), over an evenly strided sample of at most
// `settings.sample` points (every stride-th index of the cloud, stride = size / sample), so it
// stays cheap on millions of points; summed in sample order. Non-finite points are neither
// sampled nor neighbours; a sampled point without a neighbour is left out. 0 for fewer than 2
// finite points (KdTreeSecond) or no two distinct ones (NearestDistinct). KdTreeSecond is
// exactly what pcl::KdTreeFLANN's nearest neighbours give (tests/filters).
double meanPointSpacing(const Cloud& cloud, const PointSpacingSettings& settings);
inline double meanPointSpacing(const Cloud& cloud, std::size_t sample = 20000) {
  return meanPointSpacing(cloud, PointSpacingSettings{sample, SpacingNeighbour::KdTreeSecond});
}

}  // namespace dingdent::filters
