#pragma once
// A body panel's crown: the side it bulges toward, which is its outside. Used to decide ding
// versus dent when nothing in the input says where the scanner stood (docs/design.md,
// "Orientation: which side is outside").
//
// Why the crown: body panels are drawn with crown (a door, a bonnet, a wing bulge outward
// over their whole extent, so that they stay stiff and reflect smoothly); deformations,
// design lines and handle pockets are local. A heuristic on the coordinate axes cannot know
// that a left door faces -x; the panel's own shape can.
//
// The method, on at most `max_points` points picked with a fixed stride (deterministic):
//   1. the local frame: centroid and principal axes of the points kept (all at first); the
//      least principal axis n is the panel's normal, u and v span its plane;
//   2. a least-squares quadric height over that plane, h(x, y) = a x^2 + b xy + c y^2 + d x +
//      e y + f, in coordinates centred on the kept points;
//   3. trimming: the points whose |residual| is within the `keep_fraction` quantile are kept
//      and steps 1-2 are repeated (`rounds` times), so that a wall, a table or a neighbouring
//      panel in the scan, and the panel's own features, weigh less;
//   4. the sagitta s = -mean over the kept points of the quadric part a x^2 + b xy + c y^2: how
//      far the panel's middle stands out of the plane fitted through it, along n (with centred
//      coordinates the plane's value at the centre is that mean). s > 0: the panel bulges
//      toward +n, so +n is the outside; s < 0: -n;
//   5. the noise: 1.4826 x the median |residual| over all sampled points (robust: holds with
//      up to half of them off the panel). It includes the sensor noise, waviness and features.
//   The crown decides when |s| >= min_sagitta_to_noise x noise and |s| >= min_sagitta_mm.
//   A flat panel (s near 0, or a saddle whose two curvatures cancel) is left undecided: the
//   caller falls back to another rule and says so.
// Cost: two 3x3 eigen-solves and three 6x6 solves per round over at most max_points points.
#include <Eigen/Core>

#include <cstddef>
#include <string>

#include "dingdent/geometry/cloud_fwd.h"

namespace dingdent::filters {

struct PanelCrownSettings {
  std::size_t max_points = 20000;
  double keep_fraction = 0.75;  // of the sampled points, kept after each trimming round
  int rounds = 3;
  // |sagitta| over the residual noise needed to decide: the crown must stand out of what the
  // quadric does not explain (noise, waviness, features). Chosen on the corpus's train split
  // (docs/design.md): at 1 and above the convex side was the outside on all but the sills and
  // the scans with a wall behind the panel; below 0.3 it was a coin.
  double min_sagitta_to_noise = 1.0;
  double min_sagitta_mm = 0.05;  // below this no scan's crown is trusted, however quiet
};

struct PanelCrown {
  bool decided = false;                       // the crown says which side is outside
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();  // of the kept points, mm
  Eigen::Vector3f axis = Eigen::Vector3f::UnitZ();     // the panel's normal (least principal axis)
  Eigen::Vector3f outside = Eigen::Vector3f::UnitZ();  // the convex side: +-axis (when decided)
  double sagitta_mm = 0.0;   // signed along axis: > 0 bulges toward +axis
  double noise_mm = 0.0;     // robust sigma of the residuals about the quadric
  double extent_mm = 0.0;    // the sampled points' bounding-box diagonal
  std::size_t points = 0;    // sampled points used
  // The border's roll over the same fit (src/border_roll.h): hemmed edges drop toward the
  // inside all the way round, so the other side is the outside. For a panel too flat to decide.
  bool roll_decided = false;
  Eigen::Vector3f roll_outside = Eigen::Vector3f::UnitZ();
  double roll_drop_mm = 0.0;  // signed along axis: the band's mean height above the inner points'
  int roll_sectors = 0, roll_sectors_agreeing = 0;
  // One sentence for the log: the figures and what they decided.
  std::string describe() const;
  // A point on the outside, two extents from the centroid: where a scanner could have stood.
  Eigen::Vector3f viewpoint() const { return viewpointOn(outside); }
  // The same point on the side `side` (a unit vector) says is outside: the roll's, the stray
  // ranges' (pipeline/outside.h).
  Eigen::Vector3f viewpointOn(const Eigen::Vector3f& side) const;
  std::string describeRoll() const;
};

// Estimates the crown of the cloud's points (normals are ignored). Fewer than 10 finite
// points: undecided.
PanelCrown estimatePanelCrown(const Cloud& cloud, const PanelCrownSettings& settings = {});

}  // namespace dingdent::filters
