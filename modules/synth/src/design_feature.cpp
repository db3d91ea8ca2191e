#include "dingdent/synth/design_feature.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace dingdent::synth {

const char* featureTypeName(FeatureType type) {
  switch (type) {
    case FeatureType::Crease: return "crease";
    case FeatureType::Fold: return "fold";
    case FeatureType::Step: return "step";
    case FeatureType::Handle: return "handle";
    case FeatureType::Emblem: return "emblem";
    case FeatureType::Cutout: return "cutout";
  }
  return "crease";
}

FeatureType parseFeatureType(const std::string& name) {
  if (name == "crease" || name == "character_line") return FeatureType::Crease;
  if (name == "fold") return FeatureType::Fold;
  if (name == "step" || name == "window_frame") return FeatureType::Step;
  if (name == "handle" || name == "door_handle") return FeatureType::Handle;
  if (name == "emblem") return FeatureType::Emblem;
  if (name == "cutout" || name == "cut_out") return FeatureType::Cutout;
  throw std::invalid_argument("unknown feature type '" + name + "' (crease, fold, step, handle, emblem, cutout)");
}

double roundedRectDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& size, double r) {
  const Eigen::Vector2d half = 0.5 * size;
  r = std::clamp(r, 0.0, std::min(half.x(), half.y()));
  const Eigen::Vector2d q = p.cwiseAbs() - half + Eigen::Vector2d(r, r);
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(std::max(q.x(), q.y()), 0.0);
  return outside + inside - r;
}

double smoothstep(double edge0, double edge1, double x) {
  if (edge1 <= edge0) return x < edge0 ? 0.0 : 1.0;
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

namespace {

// (x, y) in the feature's frame: origin at `point`, first axis along the direction.
// cos and sin of a feature's direction: a panel's height is evaluated millions of times per
// scan over the same few features, so the last few directions' values are kept (per thread;
// the same values as computing them again, so the same scans bit for bit).
void directionCosSin(double degrees, double& c, double& s) {
  constexpr int kSlots = 8;
  thread_local double key[kSlots] = {NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN}, cs[kSlots][2];
  thread_local int next = 0;
  for (int i = 0; i < kSlots; ++i)
    if (key[i] == degrees) {
      c = cs[i][0];
      s = cs[i][1];
      return;
    }
  const double a = degrees * M_PI / 180.0;
  c = std::cos(a);
  s = std::sin(a);
  key[next] = degrees;
  cs[next][0] = c;
  cs[next][1] = s;
  next = (next + 1) % kSlots;
}

Eigen::Vector2d localFrame(const DesignFeature& f, const Eigen::Vector2d& xy) {
  double c = 0.0, s = 0.0;
  directionCosSin(f.direction_deg, c, s);
  const Eigen::Vector2d d = xy - f.point;
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
}

// |d| with the kink rounded over `rounding`.
double softAbs(double d, double rounding) {
  if (rounding <= 0.0) return std::abs(d);
  return std::sqrt(d * d + rounding * rounding) - rounding;
}

// 1 well inside a rounded-rectangle recess, 0 outside, over a wall of width `wall`
// centred on the rim.
double recessMask(const Eigen::Vector2d& local, const Eigen::Vector2d& size, double corner, double wall) {
  const double sd = roundedRectDistance(local, size, corner);
  return 1.0 - smoothstep(-0.5 * wall, 0.5 * wall, sd);
}

}  // namespace

double DesignFeature::heightOffset(const Eigen::Vector2d& xy) const {
  const Eigen::Vector2d l = localFrame(*this, xy);
  switch (type) {
    case FeatureType::Crease: {
      const double w = std::max(half_width_mm, 1e-6);
      return height_mm * std::max(0.0, 1.0 - softAbs(l.y(), rounding_mm) / w);
    }
    case FeatureType::Fold:
      return -std::tan(0.5 * angle_deg * M_PI / 180.0) * softAbs(l.y(), rounding_mm);
    case FeatureType::Step:
      return height_mm * smoothstep(-0.5 * width_mm, 0.5 * width_mm, l.y());
    case FeatureType::Handle: {
      const double pocket = -depth_mm * recessMask(l, size_mm, corner_radius_mm, wall_mm);
      const double grip_corner = 0.5 * std::min(grip_size_mm.x(), grip_size_mm.y());
      const double grip = recessMask(l - grip_offset_mm, grip_size_mm, grip_corner, wall_mm);
      return pocket + (grip_height_mm - pocket) * grip;
    }
    case FeatureType::Emblem:
      return -depth_mm * recessMask(l, size_mm, corner_radius_mm, wall_mm);
    case FeatureType::Cutout:
      return 0.0;
  }
  return 0.0;
}

double DesignFeature::cutoutDistance(const Eigen::Vector2d& xy) const {
  if (type != FeatureType::Cutout) return std::numeric_limits<double>::infinity();
  return roundedRectDistance(localFrame(*this, xy), size_mm, corner_radius_mm);
}

double DesignFeature::distanceTo(const Eigen::Vector2d& xy) const {
  const Eigen::Vector2d l = localFrame(*this, xy);
  switch (type) {
    case FeatureType::Crease:
    case FeatureType::Fold:
    case FeatureType::Step:
      return std::abs(l.y());
    case FeatureType::Handle:
    case FeatureType::Emblem:
    case FeatureType::Cutout:
      return std::abs(roundedRectDistance(l, size_mm, corner_radius_mm));
  }
  return 0.0;
}

}  // namespace dingdent::synth
