#include "dingdent/synth/scanner_model.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

namespace dingdent::synth {
namespace {

struct Circle {
  Eigen::Vector2d center;
  double radius;
};

// A point on the outline's perimeter (the rectangle; corners are close enough).
Eigen::Vector2d perimeterPoint(const PanelOutline& outline, double t) {
  const double w = outline.size_mm.x(), h = outline.size_mm.y();
  t = std::fmod(t, 2.0 * (w + h));
  if (t < w) return {-0.5 * w + t, -0.5 * h};
  t -= w;
  if (t < h) return {0.5 * w, -0.5 * h + t};
  t -= h;
  if (t < w) return {0.5 * w - t, 0.5 * h};
  t -= w;
  return {-0.5 * w, 0.5 * h - t};
}

Eigen::Vector2d randomOnSheet(const PanelSurface& s, Random& rng) {
  const Eigen::Vector2d half = 0.5 * s.outline().size_mm;
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Vector2d p(rng.uniform(-half.x(), half.x()), rng.uniform(-half.y(), half.y()));
    if (s.contains(p)) return p;
  }
  return Eigen::Vector2d::Zero();
}

bool clearOfDeformations(const PanelSurface& s, const Eigen::Vector2d& c, double r) {
  for (const Deformation& d : s.deformations())
    if ((d.position - c).norm() < r + d.majorRadius() + 1.0) return false;
  return true;
}

// A smooth random field in [0, 1] over the panel: a few plane waves of random direction,
// wavelength and phase. Used for the jagged data edge.
class WaveField {
public:
  WaveField(Random& rng, int waves, double min_wavelength, double max_wavelength) {
    for (int k = 0; k < waves; ++k) {
      const double angle = rng.uniform(0.0, 2.0 * M_PI);
      const double wavelength = rng.uniform(min_wavelength, max_wavelength);
      k_.push_back(Eigen::Vector2d(std::cos(angle), std::sin(angle)) * (2.0 * M_PI / wavelength));
      phase_.push_back(rng.uniform(0.0, 2.0 * M_PI));
    }
  }
  double operator()(const Eigen::Vector2d& p) const {
    if (k_.empty()) return 0.0;
    double s = 0.0;
    for (std::size_t i = 0; i < k_.size(); ++i) s += std::sin(k_[i].dot(p) + phase_[i]);
    return 0.5 + 0.5 * s / static_cast<double>(k_.size());
  }

private:
  std::vector<Eigen::Vector2d> k_;
  std::vector<double> phase_;
};

// The scanner's camera: at the viewpoint, looking at look_at (the panel's centre by default).
struct Camera {
  Eigen::Vector3d vp, target, forward, right, up;
};

Camera cameraFor(const ScannerParams& p, const PanelSurface& surface) {
  Camera c;
  c.vp = p.viewpoint;
  c.target = p.look_at ? *p.look_at : surface.point(Eigen::Vector2d::Zero());
  c.forward = (c.target - c.vp).normalized();
  if (!c.forward.allFinite()) throw std::invalid_argument("scanner viewpoint and look_at coincide");
  Eigen::Vector3d up_hint = Eigen::Vector3d::UnitY();
  if (std::abs(c.forward.dot(up_hint)) > 0.99) up_hint = Eigen::Vector3d::UnitX();
  c.right = c.forward.cross(up_hint).normalized();
  c.up = c.right.cross(c.forward);
  return c;
}

// The rays: tangents on the image plane from (tx_min, ty_min) in steps of the pitch.
struct RayLattice {
  double tx_min = 1e300, tx_max = -1e300, ty_min = 1e300, ty_max = -1e300;
  double pitch_x = 0.0, pitch_y = 0.0;
  int nx = 0, ny = 0;
};

// The rays covering the outline at every height it can take: rays_x x rays_y across it when
// given, otherwise a pitch of spacing_mm at the target's distance with a margin.
RayLattice rayLattice(const ScannerParams& p, const PanelSurface& surface, const Camera& cam, double spacing_mm) {
  RayLattice g;
  const PanelOutline& outline = surface.outline();
  const double perimeter = 2.0 * (outline.size_mm.x() + outline.size_mm.y());
  for (int k = 0; k < 512; ++k) {
    const Eigen::Vector2d xy = perimeterPoint(outline, perimeter * k / 512.0);
    for (double z : {surface.minHeight(), surface.maxHeight(), surface.undeformedHeight(xy)}) {
      const Eigen::Vector3d d = Eigen::Vector3d(xy.x(), xy.y(), z) - cam.vp;
      const double depth = d.dot(cam.forward);
      if (depth <= 0.0) throw std::invalid_argument("the panel is not entirely in front of the scanner");
      g.tx_min = std::min(g.tx_min, d.dot(cam.right) / depth);
      g.tx_max = std::max(g.tx_max, d.dot(cam.right) / depth);
      g.ty_min = std::min(g.ty_min, d.dot(cam.up) / depth);
      g.ty_max = std::max(g.ty_max, d.dot(cam.up) / depth);
    }
  }
  const double distance = (cam.target - cam.vp).norm();
  g.pitch_x = spacing_mm / distance;
  g.pitch_y = g.pitch_x;
  if (p.rays_x > 1 && p.rays_y > 1) {
    g.nx = p.rays_x;
    g.ny = p.rays_y;
    g.pitch_x = (g.tx_max - g.tx_min) / (g.nx - 1);
    g.pitch_y = (g.ty_max - g.ty_min) / (g.ny - 1);
  } else {
    if (!(spacing_mm > 0.0)) throw std::invalid_argument("scanner spacing_mm must be positive");
    const double mx = 0.01 * (g.tx_max - g.tx_min) + g.pitch_x, my = 0.01 * (g.ty_max - g.ty_min) + g.pitch_y;
    g.tx_min -= mx; g.tx_max += mx; g.ty_min -= my; g.ty_max += my;
    g.nx = static_cast<int>(std::floor((g.tx_max - g.tx_min) / g.pitch_x)) + 1;
    g.ny = static_cast<int>(std::floor((g.ty_max - g.ty_min) / g.pitch_y)) + 1;
  }
  if (static_cast<double>(g.nx) * g.ny > 4.0e7)
    throw std::invalid_argument("scanner ray grid of " + std::to_string(g.nx) + " x " + std::to_string(g.ny) +
                                " rays is too large; raise spacing_mm");
  return g;
}

// What the scan's layout stream draws before any ray: holes (clear of the deformations),
// sparse patches, the data edge's roughness and the ripple's phase.
struct ScanLayout {
  std::vector<Circle> holes, patches;
  WaveField roughness;
  Eigen::Vector2d ripple_k;
  double ripple_phase;
};

ScanLayout drawLayout(const ScannerParams& p, const PanelSurface& surface, Random& layout) {
  const PanelOutline& outline = surface.outline();
  const double perimeter = 2.0 * (outline.size_mm.x() + outline.size_mm.y());
  std::vector<Circle> holes, patches;
  for (int k = 0; k < p.holes; ++k) {
    for (int attempt = 0; attempt < 200; ++attempt) {
      const double r = layout.uniform(p.hole_radius_min_mm, p.hole_radius_max_mm);
      const Eigen::Vector2d c = p.holes_on_border ? perimeterPoint(outline, layout.uniform(0.0, perimeter))
                                                  : randomOnSheet(surface, layout);
      if (clearOfDeformations(surface, c, r)) {
        holes.push_back({c, r});
        break;
      }
    }
  }
  for (int k = 0; k < p.density_patches; ++k)
    patches.push_back({randomOnSheet(surface, layout), layout.uniform(p.patch_radius_min_mm, p.patch_radius_max_mm)});
  for (const RangeGrid::Region& r : p.sparse_patches_at) patches.push_back({r.center, r.radius});
  const WaveField roughness(layout, p.border_roughness_mm > 0.0 ? 7 : 0, 4.0, 40.0);
  const double ripple_angle = p.ripple_direction_deg * M_PI / 180.0;
  const Eigen::Vector2d ripple_k = Eigen::Vector2d(std::cos(ripple_angle), std::sin(ripple_angle)) *
                                   (2.0 * M_PI / std::max(p.ripple_wavelength_mm, 1e-6));
  const double ripple_phase = layout.uniform(0.0, 2.0 * M_PI);
  return ScanLayout{std::move(holes), std::move(patches), roughness, ripple_k, ripple_phase};
}

// The measured range along `ray` of a hit at incidence cos_inc, or none when the point is
// not measured: dropped at grazing incidence, in a hole, in a sparse patch, or eaten by the
// rough data edge. Noise grows with incidence and near the edge (with mixed pixels there);
// the ripple is added last.
std::optional<double> measuredRange(const ScannerParams& p, const PanelSurface& surface, const ScanLayout& layout,
                                    Random& measure, const SurfaceHit& hit, double cos_inc) {
  const double incidence_deg = std::acos(std::min(1.0, cos_inc)) * 180.0 / M_PI;
  if (incidence_deg > p.dropout_start_deg) {
    const double f = (incidence_deg - p.dropout_start_deg) / (p.dropout_full_deg - p.dropout_start_deg);
    if (measure.chance(f)) return std::nullopt;
  }
  const Eigen::Vector2d xy(hit.point.x(), hit.point.y());
  bool in_hole = false;
  for (const Circle& h : layout.holes) in_hole = in_hole || (xy - h.center).norm() < h.radius;
  if (in_hole) return std::nullopt;
  bool dropped = false;
  for (const Circle& c : layout.patches)
    if ((xy - c.center).norm() < c.radius && !measure.chance(p.patch_keep_fraction)) dropped = true;
  if (dropped) return std::nullopt;

  double range = hit.range;
  double sigma = p.noise_sigma_mm * (1.0 + p.noise_incidence_gain * (1.0 / std::max(cos_inc, 0.05) - 1.0));
  if (p.border_roughness_mm > 0.0 || p.border_band_mm > 0.0) {
    const double edge = surface.edgeDistance(xy);
    const double eaten = p.border_roughness_mm * (0.8 * layout.roughness(xy) + 0.2 * measure.uniform());
    if (edge < eaten) return std::nullopt;
    const double inside = edge - eaten;
    if (p.border_band_mm > 0.0 && inside < p.border_band_mm) {
      const double closeness = 1.0 - inside / p.border_band_mm;  // 1 at the data edge
      if (measure.chance(p.border_dropout * closeness)) return std::nullopt;
      sigma = std::hypot(sigma, p.border_sigma_mm * closeness);
      if (measure.chance(p.mixed_pixel_fraction)) range += measure.uniform(0.0, p.mixed_pixel_mm) * closeness;
    }
  }
  if (sigma > 0.0) range += measure.normal(0.0, sigma);
  if (p.ripple_amplitude_mm > 0.0) range += p.ripple_amplitude_mm * std::sin(layout.ripple_k.dot(xy) + layout.ripple_phase);
  return range;
}

// Outliers: `p.outliers` distinct valid points pushed along their ray by a random offset.
void addOutliers(const ScannerParams& p, Random& extra, RangeGrid& grid) {
  std::vector<std::size_t> candidates;
  for (std::size_t k = 0; k < grid.size(); ++k)
    if (grid.valid[k]) candidates.push_back(k);
  const int n = std::min<int>(p.outliers, static_cast<int>(candidates.size()));
  for (int k = 0; k < n; ++k) {
    // Partial Fisher-Yates: a distinct point each time.
    const std::size_t pick = k + extra.index(candidates.size() - k);
    std::swap(candidates[k], candidates[pick]);
    const std::size_t idx = candidates[k];
    const double offset = extra.uniform(p.outlier_min_mm, p.outlier_max_mm) * (extra.chance(0.5) ? 1.0 : -1.0);
    grid.points[idx] += offset * grid.rays[idx];
    grid.outlier[idx] = 1;
  }
}

}  // namespace

RangeGrid ScannerModel::scanWithSpacing(const PanelSurface& surface, std::uint64_t seed, double spacing_mm) const {
  const ScannerParams& p = params_;
  const Camera cam = cameraFor(p, surface);
  const RayLattice rays = rayLattice(p, surface, cam, spacing_mm);
  RangeGrid grid;
  grid.resize(rays.nx, rays.ny);
  grid.origin = cam.vp;
  grid.footprint_per_mm = std::max(rays.pitch_x, rays.pitch_y);

  Random rng(seed);
  Random layout_rng = rng.fork(1), measure = rng.fork(2), extra = rng.fork(3);
  const ScanLayout layout = drawLayout(p, surface, layout_rng);
  for (const Circle& h : layout.holes) grid.holes.push_back({h.center, h.radius});
  for (const Circle& c : layout.patches) grid.sparse_patches.push_back({c.center, c.radius});

  const double cos_full = std::cos(p.dropout_full_deg * M_PI / 180.0);
  for (int j = 0; j < rays.ny; ++j)
    for (int i = 0; i < rays.nx; ++i) {
      const std::size_t idx = grid.index(i, j);
      const double tx = rays.tx_min + i * rays.pitch_x, ty = rays.ty_min + j * rays.pitch_y;
      const Eigen::Vector3d ray = (cam.forward + tx * cam.right + ty * cam.up).normalized();
      grid.rays[idx] = ray;
      const auto hit = surface.intersect(cam.vp, ray);
      if (!hit) continue;
      grid.ideal[idx] = hit->point;
      grid.normals[idx] = hit->normal;
      const double cos_inc = std::abs(hit->normal.dot(ray));
      if (cos_inc <= cos_full) continue;
      const std::optional<double> range = measuredRange(p, surface, layout, measure, *hit, cos_inc);
      if (!range) continue;
      grid.points[idx] = cam.vp + *range * ray;
      grid.valid[idx] = 1;
    }
  if (p.outliers > 0) addOutliers(p, extra, grid);
  return grid;
}

RangeGrid ScannerModel::scan(const PanelSurface& surface, std::uint64_t seed) const {
  if (params_.target_points == 0) return scanWithSpacing(surface, seed, params_.spacing_mm);
  const double target = static_cast<double>(params_.target_points);
  double spacing = params_.spacing_mm;
  RangeGrid grid;
  for (int attempt = 0; attempt < 12; ++attempt) {
    grid = scanWithSpacing(surface, seed, spacing);
    const double n = static_cast<double>(grid.validCount());
    if (n >= target && n <= target * 1.05) break;
    if (n <= 0.0) {
      spacing *= 0.5;
      continue;
    }
    spacing *= std::sqrt(n / (target * 1.02));
  }
  std::size_t n = grid.validCount();
  if (n < params_.target_points)
    throw std::invalid_argument("the scanner could not reach target_points = " + std::to_string(params_.target_points) +
                                " (got " + std::to_string(n) + ")");
  // Drop random regular points down to exactly the target.
  Random trim = Random(seed).fork(4);
  std::vector<std::size_t> candidates;
  for (std::size_t k = 0; k < grid.size(); ++k)
    if (grid.valid[k] && !grid.outlier[k]) candidates.push_back(k);
  std::size_t excess = n - params_.target_points;
  for (std::size_t k = 0; k < excess && k < candidates.size(); ++k) {
    const std::size_t pick = k + trim.index(candidates.size() - k);
    std::swap(candidates[k], candidates[pick]);
    grid.valid[candidates[k]] = 0;
  }
  return grid;
}

}  // namespace dingdent::synth
