#include "dingdent/synth/panel_surface.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace dingdent::synth {

const char* shapeTypeName(ShapeType type) {
  switch (type) {
    case ShapeType::Flat: return "flat";
    case ShapeType::Cylinder: return "cylinder";
    case ShapeType::Sphere: return "sphere";
    case ShapeType::Saddle: return "saddle";
    case ShapeType::Doubly: return "doubly";
    case ShapeType::Model: return "model";
  }
  return "flat";
}

ShapeType parseShapeType(const std::string& name) {
  if (name == "flat" || name == "plane") return ShapeType::Flat;
  if (name == "cylinder" || name == "cylindrical") return ShapeType::Cylinder;
  if (name == "sphere" || name == "sphere_cap") return ShapeType::Sphere;
  if (name == "saddle") return ShapeType::Saddle;
  if (name == "doubly" || name == "doubly_curved") return ShapeType::Doubly;
  if (name == "model") return ShapeType::Model;
  throw std::invalid_argument("unknown panel shape '" + name + "' (flat, cylinder, sphere, saddle, doubly, model)");
}

namespace {
constexpr double kDiffStep = 1e-3;  // mm, for central differences

// z of a circle of radius r, convex toward +z, 0 at the origin.
double circleSag(double r, double d2) {
  const double s = r * r - d2;
  return s > 0.0 ? std::sqrt(s) - r : -r;
}
}  // namespace

PanelSurface::PanelSurface(PanelShape shape, PanelOutline outline, std::vector<DesignFeature> features,
                           std::vector<Deformation> deformations)
    : shape_(shape), outline_(outline), features_(std::move(features)), deformations_(std::move(deformations)) {
  const Eigen::Vector2d half = 0.5 * outline_.size_mm;
  if (!(half.x() > 0.0 && half.y() > 0.0)) throw std::invalid_argument("panel size must be positive");
  const double reach = half.norm();
  if ((shape_.type == ShapeType::Cylinder || shape_.type == ShapeType::Sphere) && shape_.radius_mm <= reach)
    throw std::invalid_argument("panel radius_mm must exceed half the panel's diagonal");
  if ((shape_.type == ShapeType::Saddle || shape_.type == ShapeType::Doubly) &&
      (shape_.saddle_radii_mm.x() <= reach || shape_.saddle_radii_mm.y() <= reach))
    throw std::invalid_argument("saddle and doubly radii must exceed half the panel's diagonal");
  if (shape_.waviness_amplitude_mm != 0.0 && !(shape_.waviness_wavelength_mm > 0.0))
    throw std::invalid_argument("waviness needs a positive wavelength");
  // The waviness's direction and wave number, once (the height is evaluated millions of times).
  const double a = shape_.waviness_direction_deg * M_PI / 180.0;
  wave_c_ = std::cos(a);
  wave_s_ = std::sin(a);
  wave_k_ = 2.0 * M_PI / shape_.waviness_wavelength_mm;
  if (shape_.type == ShapeType::Model && !shape_.model) throw std::invalid_argument("a model panel needs its model");

  for (const Deformation& d : deformations_) {
    if (!(d.diameter_mm > 0.0) || !(d.depth_mm > 0.0) || !(d.ellipticity > 0.0 && d.ellipticity <= 1.0))
      throw std::invalid_argument("a deformation needs diameter_mm > 0, depth_mm > 0 and ellipticity in (0, 1]");
    if (!contains(d.position))
      throw std::invalid_argument("a deformation's position is not on the panel");
    DeformationFrame f;
    f.center = undeformedPoint(d.position);
    f.normal = undeformedNormal(d.position);
    const double a = d.orientation_deg * M_PI / 180.0;
    const Eigen::Vector3d dir(std::cos(a), std::sin(a), 0.0);
    f.major = (dir - dir.dot(f.normal) * f.normal).normalized();
    f.minor = f.normal.cross(f.major);
    frames_.push_back(f);
  }

  // Height range and a slope bound, sampled on a grid (the bound only sets the step size
  // when marching along a ray; a generous factor covers what the grid misses).
  const int n = 400;
  double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin, smax = 0.0;
  const Eigen::Vector2d step(outline_.size_mm.x() / n, outline_.size_mm.y() / n);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const Eigen::Vector2d xy(-half.x() + i * step.x(), -half.y() + j * step.y());
      const double z = height(xy);
      zmin = std::min(zmin, z);
      zmax = std::max(zmax, z);
      if (i > 0) smax = std::max(smax, std::abs(z - height(xy - Eigen::Vector2d(step.x(), 0))) / step.x());
      if (j > 0) smax = std::max(smax, std::abs(z - height(xy - Eigen::Vector2d(0, step.y()))) / step.y());
    }
  double extra = 0.0;
  for (const Deformation& d : deformations_) extra = std::max(extra, d.depth_mm);
  z_min_ = zmin - extra - 1.0;
  z_max_ = zmax + extra + 1.0;
  slope_bound_ = std::clamp(2.0 * smax + 0.5, 1.0, 40.0);
}

double PanelSurface::outlineDistance(const Eigen::Vector2d& xy) const {
  return -roundedRectDistance(xy, outline_.size_mm, outline_.corner_radius_mm);
}

double PanelSurface::edgeDistance(const Eigen::Vector2d& xy) const {
  double d = outlineDistance(xy);
  for (const DesignFeature& f : features_)
    if (f.type == FeatureType::Cutout) d = std::min(d, f.cutoutDistance(xy));
  if (shape_.type == ShapeType::Model) d = std::min(d, shape_.model->coverageDistance(xy));
  return d;
}

bool PanelSurface::contains(const Eigen::Vector2d& xy) const { return edgeDistance(xy) >= 0.0; }

double PanelSurface::baseHeight(const Eigen::Vector2d& xy) const {
  double wave = 0.0;
  if (shape_.waviness_amplitude_mm != 0.0)
    wave = shape_.waviness_amplitude_mm * std::sin(wave_k_ * (wave_c_ * xy.x() + wave_s_ * xy.y()));
  return wave + designedShapeHeight(xy);
}

double PanelSurface::designedShapeHeight(const Eigen::Vector2d& xy) const {
  switch (shape_.type) {
    case ShapeType::Flat: return 0.0;
    case ShapeType::Cylinder: {
      const double across = shape_.axis == 'x' ? xy.y() : xy.x();
      return circleSag(shape_.radius_mm, across * across);
    }
    case ShapeType::Sphere: return circleSag(shape_.radius_mm, xy.squaredNorm());
    case ShapeType::Saddle:
      return -xy.x() * xy.x() / (2.0 * shape_.saddle_radii_mm.x()) +
             xy.y() * xy.y() / (2.0 * shape_.saddle_radii_mm.y());
    case ShapeType::Doubly:
      return circleSag(shape_.saddle_radii_mm.x(), xy.x() * xy.x()) + circleSag(shape_.saddle_radii_mm.y(), xy.y() * xy.y());
    case ShapeType::Model: return shape_.model->height(xy);
  }
  return 0.0;
}

double PanelSurface::undeformedHeight(const Eigen::Vector2d& xy) const {
  double z = baseHeight(xy);
  if (outline_.border_roll_mm > 0.0) {
    const double r = outline_.border_roll_mm;
    const double d = std::max(0.0, outlineDistance(xy));
    if (d < r) z -= r - std::sqrt(std::max(0.0, r * r - (r - d) * (r - d)));
  }
  for (const DesignFeature& f : features_) z += f.heightOffset(xy);
  return z;
}

Eigen::Vector3d PanelSurface::undeformedNormal(const Eigen::Vector2d& xy) const {
  const double h = kDiffStep;
  const double gx = (undeformedHeight(xy + Eigen::Vector2d(h, 0)) - undeformedHeight(xy - Eigen::Vector2d(h, 0))) / (2 * h);
  const double gy = (undeformedHeight(xy + Eigen::Vector2d(0, h)) - undeformedHeight(xy - Eigen::Vector2d(0, h))) / (2 * h);
  return Eigen::Vector3d(-gx, -gy, 1.0).normalized();
}

double PanelSurface::deformationDisplacement(std::size_t i, const Eigen::Vector2d& xy) const {
  const Deformation& d = deformations_[i];
  if ((xy - d.position).norm() > d.reach()) return 0.0;
  const DeformationFrame& f = frames_[i];
  const Eigen::Vector3d v = undeformedPoint(xy) - f.center;
  return d.displacementLocal(v.dot(f.major), v.dot(f.minor));
}

double PanelSurface::height(const Eigen::Vector2d& xy) const {
  double z = undeformedHeight(xy);
  double along_normal = 0.0;
  for (std::size_t i = 0; i < deformations_.size(); ++i) along_normal += deformationDisplacement(i, xy);
  if (along_normal != 0.0) {
    // Moving a (locally planar) surface by delta along its normal n raises it by delta / n_z.
    const double nz = std::max(0.05, undeformedNormal(xy).z());
    z += along_normal / nz;
  }
  return z;
}

Eigen::Vector3d PanelSurface::normal(const Eigen::Vector2d& xy) const {
  const double h = kDiffStep;
  const double gx = (height(xy + Eigen::Vector2d(h, 0)) - height(xy - Eigen::Vector2d(h, 0))) / (2 * h);
  const double gy = (height(xy + Eigen::Vector2d(0, h)) - height(xy - Eigen::Vector2d(0, h))) / (2 * h);
  return Eigen::Vector3d(-gx, -gy, 1.0).normalized();
}

// Off the sheet the ray walks in small fixed steps, unless the sheet is a car model's crop:
// its gaps (openings, the part's edge) can be wide and the slab deep, so the ray strides by
// what it must cross before it can be over the model again (a lower bound), or the outline.
double PanelSurface::offSheetStep(const Eigen::Vector3d& p, double horizontal, double fixed_step) const {
  if (shape_.type != ShapeType::Model || horizontal < 1e-9) return fixed_step;
  const Eigen::Vector2d xy(p.x(), p.y());
  const double across = std::max(-outlineDistance(xy) - 0.5, shape_.model->uncoveredDistance(xy));
  return std::max(fixed_step, across / horizontal);
}

std::optional<SurfaceHit> PanelSurface::intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir_in) const {
  const Eigen::Vector3d dir = dir_in.normalized();
  if (std::abs(dir.z()) < 1e-9) return std::nullopt;
  // The part of the ray inside the slab z_min..z_max.
  double t0 = (z_max_ - origin.z()) / dir.z(), t1 = (z_min_ - origin.z()) / dir.z();
  if (t0 > t1) std::swap(t0, t1);
  t0 = std::max(t0, 0.0);
  if (t1 <= t0) return std::nullopt;

  const double horizontal = std::hypot(dir.x(), dir.y());
  const double rate = std::abs(dir.z()) + slope_bound_ * horizontal;  // max d(gap)/dt
  const double min_step = 0.02, off_sheet_step = 0.25;

  auto gap = [&](double t, bool& on_sheet) {
    const Eigen::Vector3d p = origin + t * dir;
    const Eigen::Vector2d xy(p.x(), p.y());
    on_sheet = contains(xy);
    return on_sheet ? p.z() - height(xy) : 0.0;
  };

  bool prev_on = false;
  double prev_t = t0;
  double prev_g = gap(t0, prev_on);
  if (prev_on && prev_g <= 0.0) return std::nullopt;  // starts below the sheet
  double t = t0;
  while (t < t1) {
    const double step = prev_on ? std::max(min_step, 0.9 * prev_g / rate) : offSheetStep(origin + t * dir, horizontal, off_sheet_step);
    t = std::min(t1, t + step);
    bool on = false;
    const double g = gap(t, on);
    if (on && g <= 0.0) {
      if (!prev_on) return std::nullopt;  // came in under the sheet's edge
      double lo = prev_t, hi = t;
      for (int k = 0; k < 60 && hi - lo > 1e-7; ++k) {
        const double mid = 0.5 * (lo + hi);
        bool mid_on = false;
        const double gm = gap(mid, mid_on);
        if (mid_on && gm <= 0.0) hi = mid; else lo = mid;
      }
      SurfaceHit hit;
      hit.range = hi;
      const Eigen::Vector3d p = origin + hi * dir;
      const Eigen::Vector2d xy(p.x(), p.y());
      hit.point = Eigen::Vector3d(p.x(), p.y(), height(xy));
      hit.normal = normal(xy);
      return hit;
    }
    prev_on = on;
    prev_t = t;
    prev_g = g;
  }
  return std::nullopt;
}

}  // namespace dingdent::synth
