#include <gtest/gtest.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "dingdent/filters/panel_crown.h"

using namespace dingdent;

namespace {
// A panel of w x h mm at `spacing`, height `crown` x the sag of a sphere of radius r (crown
// +1: bulging toward +z, -1: toward -z, 0: flat), Gaussian noise `sigma`, then rotated by
// `pose` about the origin. `pocket_depth` > 0 presses a handle-like pocket 60 x 25 mm into
// the convex side off the centre.
struct PanelSpec {
  double w = 300, h = 200, spacing = 2.0, r = 2500, sigma = 0.05;
  int crown = 1;
  double pocket_depth = 0.0;
  Eigen::Matrix3f pose = Eigen::Matrix3f::Identity();
};

CloudPtr makePanel(const PanelSpec& s) {
  auto cloud = std::make_shared<Cloud>();
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, s.sigma);
  for (double x = -s.w / 2; x <= s.w / 2; x += s.spacing) {
    for (double y = -s.h / 2; y <= s.h / 2; y += s.spacing) {
      double z = s.crown * (std::sqrt(s.r * s.r - x * x - y * y) - s.r) + noise(rng);
      if (s.pocket_depth > 0 && std::abs(x - 60) < 30 && std::abs(y - 40) < 12.5) z -= s.crown * s.pocket_depth;
      pcl::PointNormal p;
      p.getVector3fMap() = s.pose * Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
      cloud->push_back(p);
    }
  }
  return cloud;
}

// A door-like pose: the panel's normal along +x (z -> x), its length along y, height along z.
Eigen::Matrix3f doorPose() {
  Eigen::Matrix3f m;
  m.col(0) = Eigen::Vector3f::UnitY();  // panel x: along the car
  m.col(1) = Eigen::Vector3f::UnitZ();  // panel y: up
  m.col(2) = Eigen::Vector3f::UnitX();  // panel z (its crown's side): +x
  return m;
}
}  // namespace

TEST(PanelCrown, ACrownedPanelsOutsideIsItsConvexSideWhicheverWayItBulges) {
  for (int crown : {1, -1}) {
    SCOPED_TRACE(crown);
    PanelSpec spec;
    spec.crown = crown;
    const filters::PanelCrown c = filters::estimatePanelCrown(*makePanel(spec));
    ASSERT_TRUE(c.decided) << c.describe();
    EXPECT_GT(crown * c.outside.z(), 0.99f) << c.describe();
    // The sag of a 300 x 200 mm cap of radius 2500 mm about its mean plane: (Sxx + Syy) / 2R.
    EXPECT_NEAR(std::abs(c.sagitta_mm), (150.0 * 150 / 3 + 100.0 * 100 / 3) / (2 * 2500), 0.1) << c.describe();
    EXPECT_NEAR(c.noise_mm, 0.05, 0.02) << c.describe();
    // The viewpoint it offers lies on that side, clear of the panel.
    EXPECT_GT(crown * c.viewpoint().z(), 500.0f);
  }
}

TEST(PanelCrown, ADoorLikeVerticalPanelFacesAlongXTowardItsCrown) {
  for (int crown : {1, -1}) {  // +1: a right-hand door (outside +x), -1: a left-hand one (-x)
    SCOPED_TRACE(crown);
    PanelSpec spec;
    spec.w = 900, spec.h = 500, spec.spacing = 4.0, spec.r = 4000, spec.crown = crown;
    spec.pose = doorPose();
    spec.pocket_depth = 20.0;  // the handle pocket is local: it must not decide
    const filters::PanelCrown c = filters::estimatePanelCrown(*makePanel(spec));
    ASSERT_TRUE(c.decided) << c.describe();
    EXPECT_GT(crown * c.outside.x(), 0.99f) << c.describe();
  }
}

TEST(PanelCrown, AFlatPanelIsLeftUndecided) {
  PanelSpec spec;
  spec.crown = 0;
  spec.sigma = 0.1;
  const filters::PanelCrown c = filters::estimatePanelCrown(*makePanel(spec));
  EXPECT_FALSE(c.decided) << c.describe();
  EXPECT_LT(std::abs(c.sagitta_mm), 0.05) << c.describe();
  EXPECT_NE(c.describe().find("crown sagitta"), std::string::npos);
}

TEST(PanelCrown, AShallowCrownUnderStrongNoiseIsLeftUndecided) {
  PanelSpec spec;
  spec.r = 50000;  // sag about 0.1 mm
  spec.sigma = 0.5;
  const filters::PanelCrown c = filters::estimatePanelCrown(*makePanel(spec));
  EXPECT_FALSE(c.decided) << c.describe();
}

TEST(PanelCrown, TooFewPointsDecideNothing) {
  Cloud cloud;
  for (int i = 0; i < 5; ++i) {
    pcl::PointNormal p;
    p.x = static_cast<float>(i);
    cloud.push_back(p);
  }
  EXPECT_FALSE(filters::estimatePanelCrown(cloud).decided);
}
