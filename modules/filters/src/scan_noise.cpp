#include "dingdent/filters/scan_noise.h"

#include <pcl/common/point_tests.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "neighbour_grid.h"
#include "neighbour_plane.h"

namespace dingdent::filters {

double scanWhiteNoise(const Cloud& cloud, const ScanNoiseSettings& settings) {
  const int k = std::max(3, settings.neighbours);
  const auto finite = static_cast<std::size_t>(std::count_if(cloud.begin(), cloud.end(), [](const auto& p) { return pcl::isFinite(p); }));
  if (finite < static_cast<std::size_t>(k) + 1) return 0.0;
  const detail::NeighbourGrid grid(cloud, detail::NeighbourGrid::cellForK(cloud, k + 1));
  // Every stride-th point of the cloud (a non-finite one is not measured): no index list of a
  // 10 M-point scan's finite points is built for it.
  const std::size_t stride = std::max<std::size_t>(1, cloud.size() / std::max<std::size_t>(1, settings.sample));
  const std::size_t samples = (cloud.size() + stride - 1) / stride;
  std::vector<double> off(samples, -1.0);
  detail::parallelFor(static_cast<std::int64_t>(samples), 0, [&](std::int64_t s) {
    thread_local std::vector<std::pair<float, int>> nn;
    const auto& p = cloud[static_cast<std::size_t>(s) * stride];
    if (!pcl::isFinite(p)) return;
    grid.nearestK(p.data, k + 1, nn);
    if (nn.size() != static_cast<std::size_t>(k) + 1) return;
    if (const auto plane = detail::neighboursPlane(cloud, nn)) off[static_cast<std::size_t>(s)] = plane->distance(p.getVector3fMap().cast<double>());
  });
  off.erase(std::remove_if(off.begin(), off.end(), [](double d) { return d < 0.0; }), off.end());
  if (off.empty()) return 0.0;
  auto mid = off.begin() + static_cast<long>(off.size() / 2);
  std::nth_element(off.begin(), mid, off.end());
  return 1.4826 * *mid / std::sqrt(1.0 + 1.0 / k);
}

}  // namespace dingdent::filters
