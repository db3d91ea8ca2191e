#pragma once
// Forward declarations of the one PCL cloud type dingdent passes between stages, so that
// widely included headers need not pull in PCL. Include <pcl/point_types.h> and
// <pcl/point_cloud.h> in the .cpp files that touch points.
#include <memory>

namespace pcl {
struct PointNormal;
template <typename PointT> class PointCloud;
}  // namespace pcl

namespace dingdent {
// Points in millimetres with (possibly not yet estimated) normals; curvature is unused.
using Cloud = pcl::PointCloud<pcl::PointNormal>;
using CloudPtr = std::shared_ptr<Cloud>;
using CloudConstPtr = std::shared_ptr<const Cloud>;
}  // namespace dingdent
