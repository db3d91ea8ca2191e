#pragma once
// Shapes a body panel is designed with, which an inspector must NOT report: character lines
// (a ridge or groove, or a fold between two faces), a window frame step, a door handle (a
// recessed pocket with a protruding grip over it), an emblem recess, and cut-outs (holes
// with no surface). Each is a height offset on the panel's x-y plane, in mm.
#include <Eigen/Core>

#include <string>

namespace dingdent::synth {

enum class FeatureType { Crease, Fold, Step, Handle, Emblem, Cutout };

const char* featureTypeName(FeatureType type);  // "crease", "fold", "step", "handle", "emblem", "cutout"
FeatureType parseFeatureType(const std::string& name);  // throws std::invalid_argument

struct DesignFeature {
  FeatureType type = FeatureType::Crease;
  // Lines (crease, fold, step): a point on the line and its direction; shapes (handle,
  // emblem, cutout): the centre and the direction of the long side.
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  double direction_deg = 0.0;

  // crease: a ridge (height > 0) or groove (< 0) of tent profile, sharp apex rounded by
  // rounding_mm, falling to zero at half_width_mm either side.
  // step: the side left of the direction is raised by height_mm over a transition width_mm.
  double height_mm = 2.0;
  double half_width_mm = 15.0;
  double rounding_mm = 1.0;
  double width_mm = 4.0;
  // fold: the panel bends by angle_deg along the line (both sides fall away: a convex edge).
  double angle_deg = 8.0;

  // handle / emblem / cutout: a rounded rectangle.
  Eigen::Vector2d size_mm{60.0, 30.0};   // pocket, emblem or cut-out extents
  double corner_radius_mm = 5.0;
  double depth_mm = 1.5;                  // pocket or emblem recess depth
  double wall_mm = 2.0;                   // width of the recess wall (its slope)
  Eigen::Vector2d grip_size_mm{150.0, 24.0};
  Eigen::Vector2d grip_offset_mm{0.0, 10.0};  // grip centre relative to the pocket centre (feature frame)
  double grip_height_mm = 6.0;                // grip top above the panel

  // Height offset at (x, y) (0 for cut-outs).
  double heightOffset(const Eigen::Vector2d& xy) const;
  // For cut-outs: signed distance to the hole's edge (negative inside the hole);
  // +infinity for every other type.
  double cutoutDistance(const Eigen::Vector2d& xy) const;
  // Distance from (x, y) to the feature's visible edges (the line, the pocket's or
  // emblem's rim): for docs and for placing defects "near" a feature.
  double distanceTo(const Eigen::Vector2d& xy) const;
};

// Signed distance from p to a rounded rectangle centred at the origin with full extents
// `size` and corner radius r (negative inside).
double roundedRectDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& size, double r);
// 0 below edge0, 1 above edge1, C1 cubic between.
double smoothstep(double edge0, double edge1, double x);

}  // namespace dingdent::synth
