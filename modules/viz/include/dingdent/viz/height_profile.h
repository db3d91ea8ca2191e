#pragma once
// The height profile across a deformation: the mesh sampled along a line through its
// centroid in its width direction, heights measured from its reference plane. No VTK here.
//
// The plane: report.json gives the normal n and the centroid c, which lies at the deepest
// part, not on the plane. The plane's offset along n is the median of (p - c).n over the
// mesh vertices in a ring around the deformation (outside its box, within twice its width
// of c), which is the undamaged surface the classifier fitted its plane to. The width
// direction is the in-plane principal axis of the vertices that deviate from the plane
// (weighted by the squared height), falling back to the box's longest in-plane extent.
#include <Eigen/Core>

#include <memory>
#include <vector>

#include "dingdent/geometry/triangle_mesh.h"
#include "dingdent/report/deformation.h"

namespace dingdent::viz {

struct ProfileSample {
  double t = 0.0;       // mm along the width direction, 0 at the centroid
  double height = 0.0;  // mm above (+, outside) or below (-) the reference plane
};

struct HeightProfileResult {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();     // the centroid projected onto the plane
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX(); // unit, in the plane: the width direction
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double plane_offset = 0.0;   // the plane is {p : (p - centroid).n = plane_offset}
  double half_length = 0.0;    // samples cover t in [-half_length, half_length]
  std::vector<ProfileSample> samples;  // ascending t; gaps where the line leaves the mesh
  // The line's ends on the mesh (for drawing it in the scene): origin +- half_length * direction,
  // lifted onto the surface.
  Eigen::Vector3d start = Eigen::Vector3d::Zero(), end = Eigen::Vector3d::Zero();
  double extreme() const;  // the height farthest from 0 (signed), 0 when no samples
};

class HeightProfile {
public:
  void setInputMesh(geometry::TriangleMesh::ConstPtr mesh) { mesh_ = std::move(mesh); }
  void setDeformation(const report::Deformation& d) { deformation_ = d; }
  // The line extends this many widths either side of the centroid.
  void setExtent(double widths) { extent_ = widths; }
  void setSampleCount(int n) { samples_ = n; }

  // Throws dingdent::InputError when there is no mesh.
  void compute(HeightProfileResult& out) const;

private:
  geometry::TriangleMesh::ConstPtr mesh_;
  report::Deformation deformation_;
  double extent_ = 1.25;
  int samples_ = 241;
};

}  // namespace dingdent::viz
