#include <gtest/gtest.h>

#include <cmath>

#include "dingdent/synth/panel_surface.h"

using namespace dingdent::synth;

namespace {

PanelOutline outline(double w, double h) {
  PanelOutline o;
  o.size_mm = {w, h};
  return o;
}

// The foot of the perpendicular from p onto the undeformed surface, by repeated tangential
// correction starting below p.
Eigen::Vector3d footOnUndeformed(const PanelSurface& s, const Eigen::Vector3d& p) {
  Eigen::Vector2d q(p.x(), p.y());
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d foot = s.undeformedPoint(q);
    const Eigen::Vector3d n = s.undeformedNormal(q);
    const Eigen::Vector3d r = p - foot;
    const Eigen::Vector3d tangential = r - r.dot(n) * n;
    q += Eigen::Vector2d(tangential.x(), tangential.y());
    if (tangential.norm() < 1e-9) break;
  }
  return s.undeformedPoint(q);
}

}  // namespace

TEST(PanelSurface, BaseShapesHaveTheirCurvature) {
  PanelShape cyl;
  cyl.type = ShapeType::Cylinder;
  cyl.radius_mm = 500;
  cyl.axis = 'y';
  PanelSurface c(cyl, outline(300, 200), {}, {});
  EXPECT_NEAR(c.undeformedHeight({0, 0}), 0.0, 1e-12);
  EXPECT_NEAR(c.undeformedHeight({100, 50}), std::sqrt(500.0 * 500 - 100 * 100) - 500, 1e-9);
  EXPECT_NEAR(c.undeformedHeight({0, 80}), 0.0, 1e-12);  // straight along the axis

  PanelShape sad;
  sad.type = ShapeType::Saddle;
  sad.saddle_radii_mm = {400, 600};
  PanelSurface s(sad, outline(200, 200), {}, {});
  EXPECT_LT(s.undeformedHeight({50, 0}), 0.0);
  EXPECT_GT(s.undeformedHeight({0, 50}), 0.0);

  PanelShape sph;
  sph.type = ShapeType::Sphere;
  sph.radius_mm = 300;
  PanelSurface p(sph, outline(200, 200), {}, {});
  EXPECT_NEAR(p.undeformedHeight({30, 40}), std::sqrt(300.0 * 300 - 2500) - 300, 1e-9);
  const Eigen::Vector3d n = p.undeformedNormal({30, 40});
  EXPECT_NEAR(n.dot(Eigen::Vector3d(30, 40, std::sqrt(300.0 * 300 - 2500)).normalized()), 1.0, 1e-6);
}

TEST(PanelSurface, DeformationCentreDisplacementEqualsDepthAlongTheNormal) {
  // On every shape, tilted places included: the deformed centre stands `depth` off the
  // undeformed surface, on the outside for a ding and the inside for a dent.
  for (auto type : {ShapeType::Flat, ShapeType::Cylinder, ShapeType::Sphere, ShapeType::Saddle}) {
    for (auto kind : {DeformationType::Ding, DeformationType::Dent}) {
      PanelShape shape;
      shape.type = type;
      shape.radius_mm = 400;
      shape.saddle_radii_mm = {500, 700};
      Deformation d;
      d.type = kind;
      d.position = {90, -60};
      d.diameter_mm = 30;
      d.depth_mm = 2.5;
      PanelSurface s(shape, outline(300, 250), {}, {d});
      const Eigen::Vector3d c = s.point(d.position);
      const Eigen::Vector3d foot = footOnUndeformed(s, c);
      const Eigen::Vector3d n = s.undeformedNormal({foot.x(), foot.y()});
      SCOPED_TRACE(std::string(shapeTypeName(type)) + " " + deformationTypeName(kind));
      EXPECT_NEAR((c - foot).norm(), 2.5, 2e-3);
      EXPECT_NEAR((c - foot).dot(n), kind == DeformationType::Ding ? 2.5 : -2.5, 2e-3);
      // Outside the footprint the panel is untouched.
      EXPECT_NEAR(s.height({90, -60 + 20}), s.undeformedHeight({90, -60 + 20}), 1e-12);
    }
  }
}

TEST(PanelSurface, DesignFeaturesShapeTheUndeformedPanel) {
  DesignFeature crease;
  crease.type = FeatureType::Crease;
  crease.point = {0, 30};
  crease.height_mm = 3;
  crease.half_width_mm = 10;
  crease.rounding_mm = 0.5;
  DesignFeature handle;
  handle.type = FeatureType::Handle;
  handle.point = {-50, -40};
  handle.size_mm = {80, 30};
  handle.depth_mm = 12;
  handle.grip_size_mm = {60, 10};
  handle.grip_offset_mm = {0, 5};
  handle.grip_height_mm = 5;
  handle.wall_mm = 2;
  DesignFeature cut;
  cut.type = FeatureType::Cutout;
  cut.point = {60, -40};
  cut.size_mm = {20, 20};
  cut.corner_radius_mm = 10;
  PanelSurface s(PanelShape{}, outline(200, 150), {crease, handle, cut}, {});
  EXPECT_NEAR(s.undeformedHeight({0, 30}), 3.0 - 0.0, 0.01);
  EXPECT_NEAR(s.undeformedHeight({0, 45}), 0.0, 1e-12);
  EXPECT_NEAR(s.undeformedHeight({-50 + 30, -40 - 10}), -12.0, 1e-9);  // in the pocket, off the grip
  EXPECT_NEAR(s.undeformedHeight({-50, -35}), 5.0, 1e-9);             // on the grip
  EXPECT_FALSE(s.contains({60, -40}));
  EXPECT_TRUE(s.contains({60, -25}));
  EXPECT_FALSE(s.contains({101, 0}));
  EXPECT_NEAR(s.edgeDistance({60, -25}), 5.0, 1e-9);
}

TEST(PanelSurface, RayHitsTheSurfaceAndPassesThroughCutouts) {
  DesignFeature cut;
  cut.type = FeatureType::Cutout;
  cut.point = {40, 0};
  cut.size_mm = {20, 20};
  Deformation d;
  d.type = DeformationType::Ding;
  d.position = {-30, 10};
  d.diameter_mm = 10;
  d.depth_mm = 10;  // tall and steep, like the door's paper dings
  PanelShape shape;
  shape.type = ShapeType::Cylinder;
  shape.radius_mm = 300;
  PanelSurface s(shape, outline(200, 100), {cut}, {d});
  const Eigen::Vector3d origin(0, 0, 500);
  for (const Eigen::Vector2d& target : {Eigen::Vector2d(-30, 10), Eigen::Vector2d(-32, 11), Eigen::Vector2d(70, -30)}) {
    const Eigen::Vector3d aim(target.x(), target.y(), s.height(target));
    const auto hit = s.intersect(origin, aim - origin);
    ASSERT_TRUE(hit.has_value());
    EXPECT_NEAR((hit->point - aim).norm(), 0.0, 1e-4);
    EXPECT_NEAR(hit->range, (aim - origin).norm(), 1e-4);
  }
  EXPECT_FALSE(s.intersect(origin, Eigen::Vector3d(40, 0, s.undeformedHeight({40, 0})) - origin).has_value());
  EXPECT_FALSE(s.intersect(origin, Eigen::Vector3d(400, 0, 0) - origin).has_value());
}

TEST(PanelSurface, RejectsImpossiblePanels) {
  PanelShape sph;
  sph.type = ShapeType::Sphere;
  sph.radius_mm = 50;
  EXPECT_THROW(PanelSurface(sph, outline(200, 150), {}, {}), std::invalid_argument);
  Deformation off;
  off.position = {500, 0};
  EXPECT_THROW(PanelSurface(PanelShape{}, outline(200, 150), {}, {off}), std::invalid_argument);
}
