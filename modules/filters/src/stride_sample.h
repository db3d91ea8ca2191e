#pragma once
// At most max_points of a cloud's finite points, a fixed stride apart in input order: a
// deterministic sample for the whole-scan readings (the crown, the camera-frame test, the
// stray ranges). Internal to the filters module.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "dingdent/geometry/cloud_fwd.h"

namespace dingdent::filters::detail {

inline std::vector<Eigen::Vector3f> strideSample(const Cloud& cloud, std::size_t max_points) {
  const auto finite = [](const pcl::PointNormal& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); };
  const auto count = static_cast<std::size_t>(std::count_if(cloud.begin(), cloud.end(), finite));
  const std::size_t stride = std::max<std::size_t>(1, (count + max_points - 1) / std::max<std::size_t>(1, max_points));
  std::vector<Eigen::Vector3f> out;
  out.reserve(count / stride + 1);
  std::size_t k = 0;
  for (const auto& p : cloud)
    if (finite(p) && k++ % stride == 0) out.emplace_back(p.x, p.y, p.z);
  return out;
}

}  // namespace dingdent::filters::detail
