#pragma once
// Ding or dent, with a certainty, and the size (chapter 5.2): a least-squares plane (or
// quadric, see reference_surface.h) through the points around the segment, normal toward
// the panel's outside, and the segment's points measured against it.
//
// Two ways to decide, side by side:
//  - point_count (the chapter's): one answer per segment, the fraction of the segment's
//    points on the majority side. Noise and the undamaged surface inside the segment pull it
//    toward 0.5.
//  - weighted (ours): the reference is refitted without the ring points that lie off it (a
//    character line in the ring), the heights are smoothed over the mesh (a Gaussian of
//    `smoothing` mm, so depth is not the noise's largest spike) and the noise is measured on
//    the ring's smoothed heights the same way. Inside the segment, the regions standing out
//    of the noise band (noise_band x that noise) are found by flooding from the deepest point
//    down (a persistence segmentation): two regions stay apart where the surface between
//    them rises above half the depth of both, so two dents side by side, or a ding beside a
//    dent, are two answers. Each region is weighted by area x height; certainty
//    0.5 + 0.5 * D * (1 - exp(-z^2 / 2)), with D = |V_own - V_opposite| / (V_own + V_opposite)
//    the dominance of its side within its own width and z = depth / noise.
#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

#include "dingdent/classification/plane_fit.h"
#include "dingdent/classification/reference_surface.h"
#include "dingdent/geometry/triangle_mesh.h"
#include "dingdent/geometry/vertex_adjacency.h"
#include "dingdent/report/deformation.h"
#include "dingdent/segmentation/segment_set.h"

namespace dingdent::classification {

enum class CertaintyMethod { PointCount, Weighted };

struct SegmentMeasurement {
  int id = 0;                 // 1..n over all measurements (a segment may give several)
  int segment_id = 0;         // the segment it was found in
  std::string problem;        // non-empty when the segment could not be measured
  PlaneFit plane;             // normal toward the outside
  ReferenceKind reference = ReferenceKind::Plane;  // what the heights were measured against
  // Robust noise of the surrounding points about the reference (weighted: of their smoothed
  // heights, the quantity depth is measured on).
  double noise_mm = 0.0;
  // Weighted: the scatter of the unsmoothed mesh about the reference around it (noise_mm is
  // of the smoothed heights, which averaging makes small): a depth within a few of these is
  // a noise blob however smooth the field it was read on.
  double surface_noise_mm = 0.0;
  std::size_t points_above = 0, points_below = 0;
  report::DeformationType point_count_type = report::DeformationType::Dent;
  double point_count_certainty = 0.5;
  report::DeformationType weighted_type = report::DeformationType::Dent;
  double weighted_certainty = 0.5;
  double depth_mm = 0.0;      // largest (weighted: smoothed) height on the deciding side
  // Weighted: the depth reported, the smoothing's attenuation undone (depth_mm, which the
  // bounds and the certainty read, is of the smoothed heights: a cosine dent of --min-size
  // reads 14% shallow there, a creased one more). 0: depth_mm is reported.
  double reported_depth_mm = 0.0;
  double reportedDepth() const { return reported_depth_mm > 0.0 ? reported_depth_mm : depth_mm; }
  // The diameters along the footprint's in-plane principal axes (width >= height): twice
  // the full width at half depth, exact for a cosine-bell profile (a Gaussian reads ~0.8x,
  // a flat-bottomed hammer blow ~1.25x its footprint diameter).
  double width_mm = 0.0;
  double height_mm = 0.0;
  // Weighted: the diameters reported (width_mm and height_mm are what the size bounds and the
  // certainty read): of the cosine bell whose footprint at the lowest level the noise allows
  // (classification.weighted extent_level of the depth, at least the noise band) has the
  // region's extents; a profile other than a cosine bell reads nearer its diameter there than
  // at half depth. 0: width_mm and height_mm are reported.
  double diameter_mm = 0.0;
  double minor_diameter_mm = 0.0;
  double reportedWidth() const { return diameter_mm > 0.0 ? diameter_mm : width_mm; }
  double reportedHeight() const { return diameter_mm > 0.0 ? minor_diameter_mm : height_mm; }
  // Share of the directions around the segment (12 sectors in its plane) in which the
  // surrounding surface was scanned: below 1 at the scan's border or beside a large hole.
  double surround_coverage = 0.0;
  // Weighted: how far the surface just around it (the annulus its reference was fitted on)
  // keeps its depth on two opposite sides, as a share of that depth: of each of the six pairs
  // of opposite 30-degree sectors the smaller of the two sectors' third-highest heights
  // (toward its side), the largest pair. A design line through it continues both ways, a thin
  // strip of a sector at its depth (~1); a dent beside a line reaches one side, an isolated
  // one neither (the noise's extremes over the depth).
  double continuation = 0.0;
  // The method whose type and certainty the report carries (the other is kept beside it).
  bool weighted = false;
  // Weighted: the share of the ellipse spanned by the half-depth footprint's extents that the
  // footprint's own vertices cover (~1 for a bowl, small for a ragged path of noise).
  double footprint_fill = 1.0;
  std::size_t footprint_points = 0;  // weighted: vertices above half the depth
  // Weighted: the region's 90th-percentile slope over pi x depth / height, the largest slope
  // of a cosine bell as narrow and deep: ~1 for a cosine or Gaussian dent, ~2.3 for a hammer
  // blow's steeper wall (measured on the sweep set: at most 2.7 on a real deformation); the
  // wall of an emblem recess reads 4.7.
  double steepness = 0.0;
  double area_mm2 = 0.0;      // triangle area of the segment (weighted: of the region)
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

struct RegionScratch;  // per-thread marks of the weighted measurement (src/region_scratch.h)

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
  // Weighted only: the standard deviation (mm) of the Gaussian the heights are smoothed
  // with, applied as repeated averaging over mesh neighbours; 0 = none.
  void setSmoothing(double sigma_mm) { smoothing_mm_ = sigma_mm; }
  // Weighted only: regions wider than this (mm) are not measured again against the surface
  // around them (it would be most of the scan); they keep the segment's reference.
  void setMaxWidth(double mm) { max_width_mm_ = mm; }
  // Weighted only: where nothing stands out of the surface just around a seed, measure again
  // around its centre with rims of 2, 4, 8 ... mesh edges, up to half the largest width
  // (deformation_regions.cpp, measureAtGrowingScales).
  void setGrowingScales(bool on) { growing_scales_ = on; }
  // The share of a region's depth at which its footprint gives the reported diameters
  // (SegmentMeasurement::diameter_mm); 0.5: the half-depth footprint's (width_mm). 0.15 by
  // default: on the corpus's train split the width error's median 3.57 -> 2.78 mm and its 90th
  // percentile 11.7 -> 7.9 mm (0.25: 2.87 / 9.2; 0.1: 2.72 / 7.9, reading wider on average).
  void setExtentLevel(double share) { extent_level_ = share; }
  static constexpr double kDefaultExtentLevel = 0.15;
  // Weighted only: the input mesh's vertex adjacency, when the caller has it already
  // (geometry::buildVertexAdjacency of its triangles); otherwise compute() builds it.
  void setAdjacency(geometry::VertexAdjacencyPtr adjacency) { adjacency_ = std::move(adjacency); }

  void compute(std::vector<SegmentMeasurement>& out) const;

private:
  SegmentMeasurement measureWhole(const segmentation::Segment& segment) const;
  std::vector<SegmentMeasurement> measureRegions(const segmentation::Segment& segment,
                                                 const geometry::VertexAdjacency& adjacency,
                                                 RegionScratch& scratch) const;
  geometry::TriangleMesh::ConstPtr mesh_;
  std::shared_ptr<const segmentation::SegmentSet> segments_;
  double noise_band_ = 3.0;
  std::size_t min_boundary_points_ = 8;
  CertaintyMethod method_ = CertaintyMethod::Weighted;
  ReferenceKind reference_ = ReferenceKind::Quadric;
  double smoothing_mm_ = 0.0;
  double max_width_mm_ = 1e9;
  bool growing_scales_ = false;
  double extent_level_ = kDefaultExtentLevel;
  geometry::VertexAdjacencyPtr adjacency_;
};

}  // namespace dingdent::classification
