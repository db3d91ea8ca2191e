#pragma once
// The points of one connected component of a labelled cloud (PanelSelection's labels), in
// input order. Internal to the filters module.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstddef>
#include <memory>
#include <vector>

#include "dingdent/geometry/cloud_fwd.h"

namespace dingdent::filters::detail {

inline CloudPtr componentCloud(const Cloud& cloud, const std::vector<int>& label, std::size_t c, std::size_t points) {
  auto part = std::make_shared<Cloud>();
  part->reserve(points);
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (label[i] == static_cast<int>(c)) part->push_back(cloud[i]);
  return part;
}

}  // namespace dingdent::filters::detail
