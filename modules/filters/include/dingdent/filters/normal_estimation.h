#pragma once
// Oriented normals: pcl::NormalEstimationOMP by radius or by k neighbours, then every
// normal turned to face the scanner viewpoint (the side of the panel that is its outside).
#include <Eigen/Core>

#include "dingdent/geometry/cloud_fwd.h"

namespace dingdent::filters {

struct NormalEstimationSettings {
  double radius = 0.0;  // mm; used when > 0
  int k = 0;            // neighbours; used when radius == 0
  int threads = 0;      // 0 = dingdent::threadCount()'s default (dingdent/common/parallel.h)
};

// Returns a copy of the cloud with normals. Points whose neighbourhood gives no normal
// (too few neighbours) are dropped; the count dropped is stored in *dropped when given.
CloudPtr estimateNormals(const Cloud& cloud, const NormalEstimationSettings& settings,
                         const Eigen::Vector3f& viewpoint, std::size_t* dropped = nullptr);

// Flips each normal that points away from the viewpoint (in place on a copy).
CloudPtr orientNormalsToward(const Cloud& cloud, const Eigen::Vector3f& viewpoint);

// When nothing says where the scanner stood: a point on the side of the cloud's least
// principal axis that faces +z (or +x, +y when that axis lies in the xy plane), two
// bounding-box diagonals away from the centroid. Documented in docs/user-guide.md.
Eigen::Vector3f heuristicViewpoint(const Cloud& cloud);

}  // namespace dingdent::filters
