#include <gtest/gtest.h>

#include <cmath>

#include "dingdent/synth/deformation.h"

using namespace dingdent::synth;

TEST(DeformationProfile, EveryProfileIsOneAtTheCentreZeroAtTheRimAndFlatThere) {
  for (auto p : {DeformationProfile::CosineBell, DeformationProfile::Gaussian, DeformationProfile::HammerBlow}) {
    SCOPED_TRACE(deformationProfileName(p));
    EXPECT_NEAR(profileValue(p, 0.0), 1.0, 1e-12);
    EXPECT_EQ(profileValue(p, 1.0), 0.0);
    EXPECT_EQ(profileValue(p, 1.5), 0.0);
    // Zero slope at the rim: no crease where the deformation meets the panel.
    const double slope = (profileValue(p, 1.0) - profileValue(p, 1.0 - 1e-4)) / 1e-4;
    EXPECT_NEAR(slope, 0.0, 1e-2);
  }
}

TEST(DeformationProfile, CosineAndGaussianFallMonotonically) {
  for (auto p : {DeformationProfile::CosineBell, DeformationProfile::Gaussian}) {
    double prev = 1.0;
    for (double r = 0.01; r < 1.0; r += 0.01) {
      const double v = profileValue(p, r);
      EXPECT_LE(v, prev + 1e-12);
      EXPECT_GE(v, 0.0);
      prev = v;
    }
  }
}

TEST(DeformationProfile, HammerHasAFlatterBottomSteeperWallAndAnOppositeRim) {
  const auto H = DeformationProfile::HammerBlow, C = DeformationProfile::CosineBell;
  EXPECT_GT(profileValue(H, 0.4), profileValue(C, 0.4));  // flatter bottom
  double hammer_slope = 0, cosine_slope = 0;
  for (double r = 0.0; r < 1.0; r += 0.001) {
    hammer_slope = std::max(hammer_slope, profileValue(H, r) - profileValue(H, r + 0.001));
    cosine_slope = std::max(cosine_slope, profileValue(C, r) - profileValue(C, r + 0.001));
  }
  EXPECT_GT(hammer_slope, 1.2 * cosine_slope);
  EXPECT_LT(profileValue(H, 0.9, 0.08), 0.0);  // the rim is pushed the other way
  EXPECT_NEAR(profileValue(H, 0.5, 0.0), std::pow(1 - std::pow(0.5 / 0.85, 4), 2), 1e-12);
  EXPECT_EQ(profileValue(H, 0.9, 0.0), 0.0);
}

TEST(Deformation, SignFollowsTypeAndEllipseFollowsOrientation) {
  Deformation d;
  d.diameter_mm = 20;
  d.depth_mm = 2;
  d.type = DeformationType::Dent;
  EXPECT_NEAR(d.displacement({0, 0}), -2.0, 1e-12);
  d.type = DeformationType::Ding;
  EXPECT_NEAR(d.displacement({0, 0}), 2.0, 1e-12);

  d.ellipticity = 0.5;  // 20 x 10 mm
  d.orientation_deg = 0;
  EXPECT_GT(d.displacement({7, 0}), 0.1);
  EXPECT_EQ(d.displacement({0, 7}), 0.0);
  d.orientation_deg = 90;  // now the long axis is y
  EXPECT_EQ(d.displacement({7, 0}), 0.0);
  EXPECT_GT(d.displacement({0, 7}), 0.1);
  EXPECT_NEAR(d.displacement({0, 7}), d.displacementLocal(7, 0), 1e-12);
}

TEST(Deformation, NamesRoundTripAndUnknownNamesThrow) {
  EXPECT_EQ(parseDeformationType("ding"), DeformationType::Ding);
  EXPECT_EQ(parseDeformationType("dent"), DeformationType::Dent);
  EXPECT_THROW(parseDeformationType("bump"), std::invalid_argument);
  for (auto p : {DeformationProfile::CosineBell, DeformationProfile::Gaussian, DeformationProfile::HammerBlow})
    EXPECT_EQ(parseDeformationProfile(deformationProfileName(p)), p);
  EXPECT_THROW(parseDeformationProfile("square"), std::invalid_argument);
}
