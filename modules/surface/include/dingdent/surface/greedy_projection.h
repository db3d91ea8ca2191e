#pragma once
// PCL's greedy projection triangulation (GP3, Marton, Rusu & Beetz 2009) behind dingdent's
// interface, as an alternative mesher to compare ball pivoting with. GP3 winds its triangles
// as it meets them; here every triangle is turned to agree with its points' normals, so the
// output follows the same convention as BallPivoting (counter-clockwise seen from the
// normals' side; vertices are all input points in input order).
#include <memory>

#include "dingdent/geometry/cloud_fwd.h"
#include "dingdent/geometry/triangle_mesh.h"

namespace dingdent::surface {

class GreedyProjection {
public:
  using Ptr = std::shared_ptr<GreedyProjection>;

  void setInputCloud(const CloudConstPtr& cloud) { cloud_ = cloud; }
  const CloudConstPtr& getInputCloud() const { return cloud_; }
  // Largest edge length (mm). 0 = search_radius_factor x the measured mean point spacing.
  void setSearchRadius(double mm) { search_radius_ = mm; }
  double getSearchRadius() const { return search_radius_; }
  void setSearchRadiusFactor(double factor) { search_radius_factor_ = factor; }
  double getSearchRadiusFactor() const { return search_radius_factor_; }
  // Neighbours farther than mu x the local nearest distance are not connected.
  void setMu(double mu) { mu_ = mu; }
  double getMu() const { return mu_; }
  void setMaximumNearestNeighbors(int k) { max_neighbors_ = k; }
  int getMaximumNearestNeighbors() const { return max_neighbors_; }
  // Degrees.
  void setMaximumSurfaceAngle(double deg) { max_surface_angle_deg_ = deg; }
  void setMinimumAngle(double deg) { min_angle_deg_ = deg; }
  void setMaximumAngle(double deg) { max_angle_deg_ = deg; }

  // Throws dingdent::InputError for a missing cloud, a point without normal or bad settings.
  void reconstruct(geometry::TriangleMesh& mesh);

  double usedSearchRadius() const { return used_radius_; }

private:
  CloudConstPtr cloud_;
  double search_radius_ = 0.0;
  double search_radius_factor_ = 3.0;
  double mu_ = 2.5;
  int max_neighbors_ = 100;
  double max_surface_angle_deg_ = 45.0;
  double min_angle_deg_ = 10.0;
  double max_angle_deg_ = 120.0;
  double used_radius_ = 0.0;
};

}  // namespace dingdent::surface
