#include <gtest/gtest.h>

#include <cmath>

#include "dingdent/synth/scanner_model.h"

using namespace dingdent::synth;

namespace {

PanelSurface flatPanel(double w, double h) {
  PanelOutline o;
  o.size_mm = {w, h};
  return PanelSurface(PanelShape{}, o, {}, {});
}

std::size_t countInWindow(const RangeGrid& g, const Eigen::Vector2d& c, double half) {
  std::size_t n = 0;
  for (std::size_t k = 0; k < g.size(); ++k)
    if (g.valid[k] && std::abs(g.points[k].x() - c.x()) < half && std::abs(g.points[k].y() - c.y()) < half) ++n;
  return n;
}

}  // namespace

TEST(ScannerModel, DensityAtNormalIncidenceIsOneOverSpacingSquared) {
  const PanelSurface s = flatPanel(300, 300);
  ScannerParams p;
  p.viewpoint = {0, 0, 500};
  p.spacing_mm = 1.25;
  ScannerModel m;
  m.setParams(p);
  const RangeGrid g = m.scan(s, 1);
  const double density = static_cast<double>(countInWindow(g, {0, 0}, 20.0)) / (40.0 * 40.0);
  EXPECT_NEAR(density, 1.0 / (1.25 * 1.25), 0.04 / (1.25 * 1.25));
  // Every point of the noise-free scan lies on the panel.
  for (std::size_t k = 0; k < g.size(); ++k)
    if (g.valid[k]) {
      ASSERT_NEAR(g.points[k].z(), 0.0, 1e-6);
    }
}

TEST(ScannerModel, DensityFollowsRangeAndIncidence) {
  // Oblique view: density ~ cos(incidence) / (range^2 cos^3(off-axis angle) pitch^2) for a
  // pinhole grid of rays. Compare two windows far apart.
  const PanelSurface s = flatPanel(400, 300);
  ScannerParams p;
  p.viewpoint = {-500, 0, 400};
  p.look_at = Eigen::Vector3d(0, 0, 0);
  p.spacing_mm = 1.0;
  ScannerModel m;
  m.setParams(p);
  const RangeGrid g = m.scan(s, 1);
  const Eigen::Vector3d vp = p.viewpoint;
  const Eigen::Vector3d forward = (Eigen::Vector3d(0, 0, 0) - vp).normalized();
  auto predicted = [&](const Eigen::Vector2d& c) {
    const Eigen::Vector3d q(c.x(), c.y(), 0);
    const Eigen::Vector3d ray = (q - vp).normalized();
    const double range = (q - vp).norm();
    const double cos_inc = std::abs(ray.z());
    const double cos_axis = ray.dot(forward);
    return cos_inc / (range * range * std::pow(cos_axis, 3));
  };
  const Eigen::Vector2d near(-150, 0), far(150, 0);
  const double measured = static_cast<double>(countInWindow(g, near, 15)) / countInWindow(g, far, 15);
  const double expected = predicted(near) / predicted(far);
  EXPECT_GT(expected, 2.0);  // the set-up really is uneven
  EXPECT_NEAR(measured, expected, 0.06 * expected);
}

TEST(ScannerModel, NoiseAlongTheRayHasTheRequestedSigma) {
  const PanelSurface s = flatPanel(300, 300);
  ScannerParams p;
  p.viewpoint = {30, -40, 600};
  p.spacing_mm = 1.0;
  p.noise_sigma_mm = 0.1;
  ScannerModel m;
  m.setParams(p);
  const RangeGrid g = m.scan(s, 9);
  double sum = 0, sum2 = 0, lateral = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < g.size(); ++k) {
    if (!g.valid[k]) continue;
    const Eigen::Vector3d e = g.points[k] - g.ideal[k];
    const double along = e.dot(g.rays[k]);
    sum += along;
    sum2 += along * along;
    lateral = std::max(lateral, (e - along * g.rays[k]).norm());
    ++n;
  }
  ASSERT_GT(n, 50000u);
  EXPECT_NEAR(sum / n, 0.0, 0.003);
  EXPECT_NEAR(std::sqrt(sum2 / n - (sum / n) * (sum / n)), 0.1, 0.003);
  EXPECT_LT(lateral, 1e-6);  // noise moves points along their ray only
}

TEST(ScannerModel, GrazingRaysDropOut) {
  PanelShape sphere;
  sphere.type = ShapeType::Sphere;
  sphere.radius_mm = 150;
  PanelOutline o;
  o.size_mm = {200, 200};
  const PanelSurface s(sphere, o, {}, {});
  ScannerParams p;
  p.viewpoint = {0, 0, 800};
  p.spacing_mm = 1.0;
  p.dropout_start_deg = 30;
  p.dropout_full_deg = 45;
  ScannerModel m;
  m.setParams(p);
  const RangeGrid g = m.scan(s, 2);
  std::size_t hit_between = 0, kept_between = 0, kept_low = 0, hit_low = 0;
  for (std::size_t k = 0; k < g.size(); ++k) {
    if (g.ideal[k].isZero()) continue;  // the ray missed the panel
    const double inc = std::acos(std::abs(g.normals[k].dot(g.rays[k]))) * 180.0 / M_PI;
    if (g.valid[k]) {
      ASSERT_LT(inc, 45.0);
    }
    if (inc < 30) {
      ++hit_low;
      kept_low += g.valid[k];
    } else if (inc < 45) {
      ++hit_between;
      kept_between += g.valid[k];
    }
  }
  EXPECT_EQ(kept_low, hit_low);
  ASSERT_GT(hit_between, 1000u);
  // Linear ramp: on average about half survive between start and full.
  const double f = static_cast<double>(kept_between) / hit_between;
  EXPECT_GT(f, 0.3);
  EXPECT_LT(f, 0.7);
}

TEST(ScannerModel, TargetPointsIsMetExactlyAndOutliersAreCounted) {
  const PanelSurface s = flatPanel(200, 150);
  ScannerParams p;
  p.viewpoint = {0, 0, 500};
  p.spacing_mm = 3.0;
  p.target_points = 14626;
  p.outliers = 7;
  p.outlier_min_mm = 5;
  p.outlier_max_mm = 20;
  p.holes = 4;
  p.holes_on_border = true;
  ScannerModel m;
  m.setParams(p);
  const RangeGrid g = m.scan(s, 5);
  EXPECT_EQ(g.validCount(), 14626u);
  std::size_t outliers = 0;
  for (std::size_t k = 0; k < g.size(); ++k)
    if (g.valid[k] && g.outlier[k]) {
      ++outliers;
      const double off = (g.points[k] - g.ideal[k]).norm();
      EXPECT_GE(off, 5.0 - 1e-9);
      EXPECT_LE(off, 20.0 + 1e-9);
    }
  EXPECT_EQ(outliers, 7u);
}

TEST(ScannerModel, HolesRoughBordersAndSparsePatchesRemovePoints) {
  const PanelSurface s = flatPanel(200, 150);
  ScannerParams clean;
  clean.viewpoint = {0, 0, 500};
  clean.spacing_mm = 1.0;
  ScannerModel m;
  m.setParams(clean);
  const std::size_t full = m.scan(s, 3).validCount();

  ScannerParams rough = clean;
  rough.border_roughness_mm = 3.0;
  m.setParams(rough);
  const RangeGrid g = m.scan(s, 3);
  EXPECT_LT(g.validCount(), full);
  for (std::size_t k = 0; k < g.size(); ++k)
    if (g.valid[k]) {
      ASSERT_GE(s.edgeDistance({g.ideal[k].x(), g.ideal[k].y()}), 0.0);
    }
  // Jagged: the lost strip's width varies along the edge.
  double lo = 1e9, hi = 0;
  for (double x = -90; x <= 90; x += 2) {
    double first = 1e9;
    for (std::size_t k = 0; k < g.size(); ++k)
      if (g.valid[k] && std::abs(g.points[k].x() - x) < 0.5) first = std::min(first, g.points[k].y() + 75.0);
    lo = std::min(lo, first);
    hi = std::max(hi, first);
  }
  EXPECT_GT(hi - lo, 1.0);

  ScannerParams patchy = clean;
  patchy.density_patches = 3;
  patchy.patch_keep_fraction = 0.3;
  m.setParams(patchy);
  EXPECT_LT(m.scan(s, 3).validCount(), full);

  ScannerParams holes = clean;
  holes.holes = 5;
  holes.hole_radius_min_mm = holes.hole_radius_max_mm = 5.0;
  m.setParams(holes);
  const std::size_t with_holes = m.scan(s, 3).validCount();
  EXPECT_LT(with_holes, full);
  EXPECT_GT(with_holes, full - 5 * static_cast<std::size_t>(M_PI * 25 * 1.1) - 1);
}

TEST(ScannerModel, BordersAreNoisierThanTheInterior) {
  const PanelSurface s = flatPanel(200, 150);
  ScannerParams p;
  p.viewpoint = {0, 0, 500};
  p.spacing_mm = 0.8;
  p.noise_sigma_mm = 0.05;
  p.border_band_mm = 6;
  p.border_sigma_mm = 0.5;
  p.border_dropout = 0.0;
  ScannerModel m;
  m.setParams(p);
  const RangeGrid g = m.scan(s, 8);
  double edge2 = 0, inner2 = 0;
  std::size_t edge_n = 0, inner_n = 0;
  for (std::size_t k = 0; k < g.size(); ++k) {
    if (!g.valid[k]) continue;
    const double e = (g.points[k] - g.ideal[k]).dot(g.rays[k]);
    const double d = s.edgeDistance({g.ideal[k].x(), g.ideal[k].y()});
    if (d < 1.5) {
      edge2 += e * e;
      ++edge_n;
    } else if (d > 10) {
      inner2 += e * e;
      ++inner_n;
    }
  }
  ASSERT_GT(edge_n, 500u);
  EXPECT_NEAR(std::sqrt(inner2 / inner_n), 0.05, 0.003);
  // Within 1.5 mm of the edge the extra sigma is 0.5 x (0.75..1): well above 0.3 mm.
  EXPECT_GT(std::sqrt(edge2 / edge_n), 0.3);
}

TEST(ScannerModel, SparsePatchesKeepTheirFractionAndHolesAreEmpty) {
  const PanelSurface s = flatPanel(300, 300);
  ScannerParams p;
  p.viewpoint = {0, 0, 500};
  p.spacing_mm = 0.7;
  p.density_patches = 3;
  p.patch_radius_min_mm = p.patch_radius_max_mm = 30;
  p.patch_keep_fraction = 0.4;
  p.holes = 3;
  p.hole_radius_min_mm = p.hole_radius_max_mm = 8;
  ScannerModel m;
  m.setParams(p);
  const RangeGrid g = m.scan(s, 12);
  ASSERT_EQ(g.sparse_patches.size(), 3u);
  ASSERT_EQ(g.holes.size(), 3u);
  auto inside = [](const std::vector<RangeGrid::Region>& regions, const Eigen::Vector2d& xy) {
    for (const auto& r : regions)
      if ((xy - r.center).norm() < r.radius) return true;
    return false;
  };
  // Count the rays that hit the sheet inside patches (clear of holes) and the points kept there.
  std::size_t rays_in = 0, kept_in = 0;
  for (std::size_t k = 0; k < g.size(); ++k) {
    if (g.ideal[k].isZero()) continue;
    const Eigen::Vector2d xy(g.ideal[k].x(), g.ideal[k].y());
    if (inside(g.holes, xy)) {
      ASSERT_FALSE(g.valid[k]);
      continue;
    }
    if (!inside(g.sparse_patches, xy) || s.edgeDistance(xy) < 2) continue;
    // Overlapping patches multiply their fractions; count only single-patch rays.
    int n = 0;
    for (const auto& r : g.sparse_patches) n += (xy - r.center).norm() < r.radius;
    if (n != 1) continue;
    ++rays_in;
    kept_in += g.valid[k];
  }
  ASSERT_GT(rays_in, 3000u);
  EXPECT_NEAR(static_cast<double>(kept_in) / rays_in, 0.4, 0.03);
}
