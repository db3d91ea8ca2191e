#pragma once
// Thin, checked wrappers over PCL's filters on dingdent::Cloud. Each returns a new cloud
// (the input is never modified: see RunContext). Parameters are millimetres.
#include <Eigen/Core>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dingdent/geometry/cloud_fwd.h"

namespace dingdent::filters {

// Keeps the points inside (or, with negative, outside) the axis-aligned box.
CloudPtr cropBox(const Cloud& cloud, const Eigen::Vector3f& min, const Eigen::Vector3f& max, bool negative);

// Keeps the points whose field ("x", "y", "z") lies in [min, max] (or outside, with negative).
CloudPtr passThrough(const Cloud& cloud, const std::string& field, float min, float max, bool negative);

// pcl::StatisticalOutlierRemoval: drops points whose mean distance to their mean_k nearest
// neighbours is more than stddev_mul standard deviations above the cloud's mean. progress, when
// given, is called now and then (from any thread) with the fraction of the points judged.
// With rescue.ratio > 0, a point so judged stays when it belongs to a sparsely sampled patch of
// the surface, not a stray point (SparsePatchRescue; ratio 0: PCL's test alone).
struct SparsePatchRescue {
  // That distance is at most ratio x the median of its neighbours' own...
  double ratio = 0.0;
  // ...and their plane is seen at most this far from head-on (degrees): a patch facing the
  // scanner is one it sampled sparsely (a dark or glossy spot), while a wall seen near grazing
  // incidence is where a scanner's data is least sure, and what PCL's test drops there stays
  // dropped (90: any incidence).
  double max_incidence_deg = 90.0;
  // Where the scanner stood; none: the cloud's least principal axis is the line of sight.
  std::optional<Eigen::Vector3f> viewpoint;
};
CloudPtr statisticalOutlierRemoval(const Cloud& cloud, int mean_k, double stddev_mul,
                                   const std::function<void(double)>& progress = {},
                                   const SparsePatchRescue& rescue = {});
// The same test's verdict as indices (ascending) of the points it drops: for a cloud whose
// points are something else's too (a mesh's vertices, which take their triangles along).
std::vector<int> statisticalOutliers(const Cloud& cloud, int mean_k, double stddev_mul,
                                    const std::function<void(double)>& progress = {},
                                    const SparsePatchRescue& rescue = {});

// Indices (ascending) of the points lying off the plane of their k nearest neighbours by more
// than half their mean distance to them (the sparse-patch rescue's plane test, failed): a
// spike, not a sample of the surface its neighbours span. For a mesh's vertices, whose stray
// samples sit close above the surface (a 3 mm spike at 1.7 mm spacing is only 1.3 x as far
// from its neighbours as they are from theirs, inside PCL's global threshold); on a cloud it
// would also take a bump one sample wide (the chapter's car door dings).
std::vector<int> offNeighboursPlane(const Cloud& cloud, int k);

// A mesh's vertices that are stray samples (ascending): those statisticalOutliers drops and
// those offNeighboursPlane finds (k = mean_k), judged on one neighbour grid.
std::vector<int> strayMeshVertices(const Cloud& vertices, int mean_k, double stddev_mul,
                                   const std::function<void(double)>& progress = {},
                                   const SparsePatchRescue& rescue = {});

// pcl::RadiusOutlierRemoval: drops points with fewer than min_neighbors within radius.
CloudPtr radiusOutlierRemoval(const Cloud& cloud, double radius, int min_neighbors);

// pcl::VoxelGrid: one point (the centroid, normals averaged) per occupied leaf.
CloudPtr voxelGrid(const Cloud& cloud, double leaf_size);

// pcl::MovingLeastSquares surface smoothing (projects points onto a local polynomial);
// also yields normals, which are oriented toward `viewpoint` afterwards.
CloudPtr movingLeastSquares(const Cloud& cloud, double search_radius, int polynomial_order,
                            const Eigen::Vector3f& viewpoint);

}  // namespace dingdent::filters
