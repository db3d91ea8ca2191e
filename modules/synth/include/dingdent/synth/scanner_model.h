#pragma once
// A structured-light / laser scanner seen as a pinhole with a regular grid of rays: the
// density on the panel follows range and incidence, and the measurement carries the
// artifacts of real sensor data (noise along the ray, grazing dropouts, holes, rough and
// noisy borders, mixed pixels, outliers, uneven density, low-frequency ripple).
#include <Eigen/Core>

#include <optional>
#include <vector>

#include "dingdent/synth/panel_surface.h"
#include "dingdent/synth/random.h"
#include "dingdent/synth/range_grid.h"

namespace dingdent::synth {

struct ScannerParams {
  Eigen::Vector3d viewpoint{0.0, 0.0, 600.0};
  std::optional<Eigen::Vector3d> look_at;  // default: the panel's centre point
  // Ray grid: explicit size, or the ray spacing in mm at the look-at distance. The grid's
  // angular extent covers the panel's outline with a small margin.
  int rays_x = 0, rays_y = 0;
  double spacing_mm = 1.0;
  std::size_t target_points = 0;  // > 0: refine the spacing, then drop random points down to exactly this

  double noise_sigma_mm = 0.0;      // Gaussian noise along the ray
  double noise_incidence_gain = 0.0;  // sigma * (1 + gain (1/cos(incidence) - 1))
  double dropout_start_deg = 72.0;  // incidence where points start to go missing...
  double dropout_full_deg = 86.0;   // ...and beyond which none come back

  int holes = 0;                    // random circular holes in the data
  double hole_radius_min_mm = 2.0, hole_radius_max_mm = 6.0;
  bool holes_on_border = false;     // centred on the sheet's edge instead of anywhere

  double border_roughness_mm = 0.0;     // how far the jagged data edge eats into the sheet
  double border_band_mm = 0.0;          // band along the edge with edge artifacts
  double border_sigma_mm = 0.0;         // extra noise there
  double border_dropout = 0.3;          // chance to lose a point at the very edge (falls to 0 across the band)
  double mixed_pixel_fraction = 0.0;    // of the band's points, pushed along the ray...
  double mixed_pixel_mm = 3.0;          // ...by up to this much

  int outliers = 0;                      // points moved far along their ray
  double outlier_min_mm = 3.0, outlier_max_mm = 30.0;

  int density_patches = 0;               // circular patches where only keep_fraction of the points survive
  double patch_radius_min_mm = 15.0, patch_radius_max_mm = 40.0;
  double patch_keep_fraction = 0.4;
  // Sparse patches at given places (panel x-y centre, radius; mm), besides the random ones:
  // the corpus puts them over a defect.
  std::vector<RangeGrid::Region> sparse_patches_at;

  double ripple_amplitude_mm = 0.0;      // sinusoidal range error across the image (fringe systems)
  double ripple_wavelength_mm = 25.0;
  double ripple_direction_deg = 0.0;
};

class ScannerModel {
public:
  void setParams(const ScannerParams& params) { params_ = params; }
  const ScannerParams& params() const { return params_; }

  // One scan of the surface; every random choice comes from `seed`.
  RangeGrid scan(const PanelSurface& surface, std::uint64_t seed) const;

private:
  RangeGrid scanWithSpacing(const PanelSurface& surface, std::uint64_t seed, double spacing_mm) const;
  ScannerParams params_;
};

}  // namespace dingdent::synth
