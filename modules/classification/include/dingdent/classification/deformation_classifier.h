#pragma once
// Ding or dent, with a certainty, and the segment's size (chapter 5.2): a least-squares plane
// (or quadric, see reference_surface.h) through the points around the segment, normal toward
// the panel's outside, and the segment's points measured against it.
//
// Two certainties are computed side by side:
//  - point_count (the chapter's): the fraction of the segment's points on the majority side.
//    Noise and the undamaged surface inside the segment pull it toward 0.5.
//  - weighted (ours): points within the noise band around the plane (noise_band x the robust
//    noise of the surrounding points) are ignored; the rest are weighted by their area and
//    their distance from the plane, so the deformation's volume decides. Certainty
//    0.5 + 0.5 * D * (1 - exp(-z^2 / 2)), with D = |V+ - V-| / (V+ + V-) the dominance of
//    one side and z = depth / noise the depth's significance.
#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

#include "dingdent/classification/plane_fit.h"
#include "dingdent/classification/reference_surface.h"
#include "dingdent/geometry/triangle_mesh.h"
#include "dingdent/report/deformation.h"
#include "dingdent/segmentation/segment_set.h"

namespace dingdent::classification {

enum class CertaintyMethod { PointCount, Weighted };

struct SegmentMeasurement {
  int segment_id = 0;
  std::string problem;        // non-empty when the segment could not be measured
  PlaneFit plane;             // normal toward the outside
  ReferenceKind reference = ReferenceKind::Plane;  // what the heights were measured against
  double noise_mm = 0.0;      // robust noise of the surrounding points about the plane
  std::size_t points_above = 0, points_below = 0;
  report::DeformationType point_count_type = report::DeformationType::Dent;
  double point_count_certainty = 0.5;
  report::DeformationType weighted_type = report::DeformationType::Dent;
  double weighted_certainty = 0.5;
  double depth_mm = 0.0;      // largest distance from the plane on the deciding side
  // The diameters along the footprint's in-plane principal axes (width >= height): twice
  // the full width at half depth, exact for a cosine-bell profile (a Gaussian reads ~0.8x,
  // a flat-bottomed hammer blow ~1.25x its footprint diameter).
  double width_mm = 0.0;
  double height_mm = 0.0;
  // Share of the directions around the segment (12 sectors in its plane) in which the
  // surrounding surface was scanned: below 1 at the scan's border or beside a large hole.
  double surround_coverage = 0.0;
  double area_mm2 = 0.0;      // the segment's triangle area
  // Where the robot marks: the depth^2-weighted mean of the footprint's points, the deepest
  // part (measured: 0.27 mm mean error on the sweep set, against 0.54 mm for the footprint
  // vertex nearest to it).
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  // The deformation's axis-aligned box: the half-depth footprint's box doubled about the
  // centroid (the segment's own box when nothing stands out of the noise).
  Eigen::Vector3d bbox_min = Eigen::Vector3d::Zero(), bbox_max = Eigen::Vector3d::Zero();
  bool touches_mesh_border = false;

  // The report's view, with the type and certainty of `method`.
  report::Deformation toDeformation(CertaintyMethod method) const;
};

class DeformationClassifier {
public:
  void setInputMesh(geometry::TriangleMesh::ConstPtr mesh) { mesh_ = std::move(mesh); }
  void setSegments(std::shared_ptr<const segmentation::SegmentSet> segments) { segments_ = std::move(segments); }
  void setNoiseBand(double factor) { noise_band_ = factor; }
  void setMinBoundaryPoints(std::size_t n) { min_boundary_points_ = n; }
  // The deciding side of the type (and so depth, width, centroid) follows this method.
  void setCertaintyMethod(CertaintyMethod m) { method_ = m; }
  // The surface heights are measured from: the chapter's plane, or a quadric that follows the
  // panel's curvature (reference_surface.h).
  void setReference(ReferenceKind kind) { reference_ = kind; }

  void compute(std::vector<SegmentMeasurement>& out) const;

private:
  SegmentMeasurement measure(const segmentation::Segment& segment) const;
  geometry::TriangleMesh::ConstPtr mesh_;
  std::shared_ptr<const segmentation::SegmentSet> segments_;
  double noise_band_ = 3.0;
  std::size_t min_boundary_points_ = 8;
  CertaintyMethod method_ = CertaintyMethod::Weighted;
  ReferenceKind reference_ = ReferenceKind::Quadric;
};

}  // namespace dingdent::classification
