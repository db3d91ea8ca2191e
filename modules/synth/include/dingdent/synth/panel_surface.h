#pragma once
// A body panel as a height field z = height(x, y) over its outline in the panel's x-y plane
// (mm; the outside faces +z): a base shape, the border's rolled hem, design features, and
// the deformations, each pressed in along the undeformed surface normal at its centre.
#include <Eigen/Core>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dingdent/synth/deformation.h"
#include "dingdent/synth/design_feature.h"
#include "dingdent/synth/model_height_field.h"

namespace dingdent::synth {

enum class ShapeType { Flat, Cylinder, Sphere, Saddle, Doubly, Model };
const char* shapeTypeName(ShapeType type);         // "flat", "cylinder", "sphere", "saddle", "doubly", "model"
ShapeType parseShapeType(const std::string& name);  // throws std::invalid_argument

struct PanelShape {
  ShapeType type = ShapeType::Flat;
  double radius_mm = 1000.0;  // cylinder and sphere: convex toward +z
  char axis = 'y';            // cylinder: the axis direction ('x' or 'y'); it curves across the other
  Eigen::Vector2d saddle_radii_mm{1000.0, 1000.0};  // saddle: convex along x, concave along y;
                                                    // doubly: convex along both, these radii
  // Long-wave waviness of the sheet as designed and pressed (not a defect): a sinusoid of
  // this amplitude and wavelength across direction_deg, added to any shape.
  double waviness_amplitude_mm = 0.0;
  double waviness_wavelength_mm = 300.0;
  double waviness_direction_deg = 0.0;
  // model: a car model's surface (model_height_field.h); where it has no surface (openings,
  // the part's edge) is off the sheet, like a cut-out.
  ModelHeightField::ConstPtr model;
};

struct PanelOutline {
  Eigen::Vector2d size_mm{200.0, 150.0};  // centred on the origin
  double corner_radius_mm = 0.0;
  double border_roll_mm = 0.0;  // radius of the hem the sheet is rolled over at its edge (0: none)
};

struct SurfaceHit {
  Eigen::Vector3d point;
  Eigen::Vector3d normal;  // of the deformed surface, unit, +z side
  double range = 0.0;      // distance from the ray origin
};

class PanelSurface {
public:
  using Ptr = std::shared_ptr<PanelSurface>;
  using ConstPtr = std::shared_ptr<const PanelSurface>;

  PanelSurface(PanelShape shape, PanelOutline outline, std::vector<DesignFeature> features,
               std::vector<Deformation> deformations);

  const PanelShape& shape() const { return shape_; }
  const PanelOutline& outline() const { return outline_; }
  const std::vector<DesignFeature>& features() const { return features_; }
  const std::vector<Deformation>& deformations() const { return deformations_; }

  // Inside the outline and outside every cut-out.
  bool contains(const Eigen::Vector2d& xy) const;
  // Distance to the nearest edge of the sheet (outline or cut-out), positive on the sheet.
  double edgeDistance(const Eigen::Vector2d& xy) const;
  // Distance to the outline only (positive inside).
  double outlineDistance(const Eigen::Vector2d& xy) const;

  // The base shape and its waviness alone (no hem, no features): what a neighbouring panel
  // of the same surface continues.
  double shapeHeight(const Eigen::Vector2d& xy) const { return baseHeight(xy); }
  // Base shape, hem and design features: the panel as designed.
  double undeformedHeight(const Eigen::Vector2d& xy) const;
  // ... plus every deformation.
  double height(const Eigen::Vector2d& xy) const;
  Eigen::Vector3d point(const Eigen::Vector2d& xy) const { return {xy.x(), xy.y(), height(xy)}; }
  Eigen::Vector3d undeformedPoint(const Eigen::Vector2d& xy) const { return {xy.x(), xy.y(), undeformedHeight(xy)}; }
  // Unit normals by central differences (+z side).
  Eigen::Vector3d normal(const Eigen::Vector2d& xy) const;
  Eigen::Vector3d undeformedNormal(const Eigen::Vector2d& xy) const;
  // The displacement of deformation i alone at (x, y), along the undeformed normal.
  double deformationDisplacement(std::size_t i, const Eigen::Vector2d& xy) const;

  // The first intersection of the ray origin + t dir (t > 0) with the sheet, if any.
  std::optional<SurfaceHit> intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const;

  double minHeight() const { return z_min_; }
  double maxHeight() const { return z_max_; }

private:
  double baseHeight(const Eigen::Vector2d& xy) const;           // shape + waviness
  double designedShapeHeight(const Eigen::Vector2d& xy) const;  // the shape alone
  double offSheetStep(const Eigen::Vector3d& p, double horizontal, double fixed_step) const;
  struct DeformationFrame {
    Eigen::Vector3d center;  // on the undeformed surface
    Eigen::Vector3d normal;
    Eigen::Vector3d major;   // tangent, along the major axis
    Eigen::Vector3d minor;
  };

  PanelShape shape_;
  PanelOutline outline_;
  std::vector<DesignFeature> features_;
  std::vector<Deformation> deformations_;
  std::vector<DeformationFrame> frames_;
  double z_min_ = 0.0, z_max_ = 0.0;
  double slope_bound_ = 1.0;  // bound on |grad height| for stepping along rays
  double wave_c_ = 1.0, wave_s_ = 0.0, wave_k_ = 0.0;  // waviness: direction and 2 pi / wavelength
};

}  // namespace dingdent::synth
