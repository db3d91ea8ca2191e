#include "dingdent/filters/point_spacing.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "neighbour_grid.h"

namespace dingdent::filters {

double meanPointSpacing(const Cloud& cloud, std::size_t sample) {
  if (cloud.size() < 2) return 0.0;
  // The nearest other point of each sampled point, found on a grid: the same distances as a
  // k-d tree's k = 2 search (the point itself, then its nearest neighbour), summed in the same
  // order. Exact duplicates give 0, which is the truth about such a cloud's spacing and is kept.
  const detail::NeighbourGrid grid(cloud, detail::NeighbourGrid::cellForK(cloud, 2));
  const std::size_t stride = std::max<std::size_t>(1, cloud.size() / std::max<std::size_t>(1, sample));
  std::vector<std::pair<float, int>> nn;
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < cloud.size(); i += stride) {
    const auto& p = cloud[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    grid.nearestK(p.data, 2, nn);
    if (nn.size() == 2) {
      sum += std::sqrt(static_cast<double>(nn[1].first));
      ++n;
    }
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}

}  // namespace dingdent::filters
