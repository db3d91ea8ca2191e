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
  // > 0: the border rolls this far toward roll_side (a quarter circle of that radius at the
  // outline, as a hem); roll_edges: on all four edges, or on one only (a line along it).
  double roll = 0.0;
  int roll_side = -1;
  bool roll_all_edges = true;
  Eigen::Matrix3f pose = Eigen::Matrix3f::Identity();
};

double rollDrop(const PanelSpec& s, double x, double y) {
  if (!(s.roll > 0.0)) return 0.0;
  const double to_edge = s.roll_all_edges ? std::min(s.w / 2 - std::abs(x), s.h / 2 - std::abs(y)) : s.w / 2 - x;
  const double d = std::max(0.0, to_edge);
  if (d >= s.roll) return 0.0;
  return s.roll - std::sqrt(std::max(0.0, s.roll * s.roll - (s.roll - d) * (s.roll - d)));
}

CloudPtr makePanel(const PanelSpec& s) {
  auto cloud = std::make_shared<Cloud>();
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, s.sigma);
  for (double x = -s.w / 2; x <= s.w / 2; x += s.spacing) {
    for (double y = -s.h / 2; y <= s.h / 2; y += s.spacing) {
      double z = s.crown * (std::sqrt(s.r * s.r - x * x - y * y) - s.r) + noise(rng);
      if (s.pocket_depth > 0 && std::abs(x - 60) < 30 && std::abs(y - 40) < 12.5) z -= s.crown * s.pocket_depth;
      z += s.roll_side * rollDrop(s, x, y);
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

// A flat panel has no crown, but a hemmed border drops toward the inside all the way round:
// the outside is the other side, whichever way the hem turns and however the panel is posed.
// No roll, or a drop along one edge only (a line, a crop), decides nothing.
TEST(PanelCrown, AFlatPanelsRolledBorderTellsItsOutside) {
  for (int side : {-1, 1}) {
    SCOPED_TRACE(side);
    PanelSpec spec;
    spec.crown = 0;
    spec.spacing = 1.0;
    spec.sigma = 0.03;
    spec.roll = 4.0;
    spec.roll_side = side;
    spec.pose = doorPose();
    const filters::PanelCrown c = filters::estimatePanelCrown(*makePanel(spec));
    EXPECT_FALSE(c.decided) << c.describe();
    ASSERT_TRUE(c.roll_decided) << c.describeRoll();
    EXPECT_GT(-side * c.roll_outside.x(), 0.99f) << "the outside is away from the roll (along x in the door pose)";
    EXPECT_GE(c.roll_sectors_agreeing, c.roll_sectors - 1);
  }
  PanelSpec plain;
  plain.crown = 0;
  plain.spacing = 1.0;
  plain.sigma = 0.03;
  EXPECT_FALSE(filters::estimatePanelCrown(*makePanel(plain)).roll_decided);
  PanelSpec one_edge = plain;
  one_edge.roll = 4.0;
  one_edge.roll_all_edges = false;
  const filters::PanelCrown c = filters::estimatePanelCrown(*makePanel(one_edge));
  EXPECT_FALSE(c.roll_decided) << c.describeRoll();
}
