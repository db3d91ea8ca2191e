#include "dingdent/synth/deformation.h"

#include <cmath>
#include <stdexcept>

namespace dingdent::synth {

const char* deformationTypeName(DeformationType type) { return type == DeformationType::Ding ? "ding" : "dent"; }

const char* deformationProfileName(DeformationProfile profile) {
  switch (profile) {
    case DeformationProfile::CosineBell: return "cosine";
    case DeformationProfile::Gaussian: return "gaussian";
    case DeformationProfile::HammerBlow: return "hammer";
    case DeformationProfile::FlatBottom: return "flat";
    case DeformationProfile::Creased: return "creased";
  }
  return "cosine";
}

DeformationType parseDeformationType(const std::string& name) {
  if (name == "ding") return DeformationType::Ding;
  if (name == "dent") return DeformationType::Dent;
  throw std::invalid_argument("unknown deformation type '" + name + "' (ding, dent)");
}

DeformationProfile parseDeformationProfile(const std::string& name) {
  if (name == "cosine" || name == "cosine_bell") return DeformationProfile::CosineBell;
  if (name == "gaussian") return DeformationProfile::Gaussian;
  if (name == "hammer" || name == "hammer_blow") return DeformationProfile::HammerBlow;
  if (name == "flat" || name == "flat_bottom") return DeformationProfile::FlatBottom;
  if (name == "creased") return DeformationProfile::Creased;
  throw std::invalid_argument("unknown deformation profile '" + name + "' (cosine, gaussian, hammer, flat, creased)");
}

double profileValue(DeformationProfile profile, double r, double rim) {
  if (r < 0.0) r = -r;
  if (r >= 1.0) return 0.0;
  switch (profile) {
    case DeformationProfile::CosineBell:
    case DeformationProfile::Creased:
      return 0.5 * (1.0 + std::cos(M_PI * r));
    case DeformationProfile::FlatBottom: {
      const double r4 = r * r * r * r;
      return (1.0 - r4) * (1.0 - r4);
    }
    case DeformationProfile::Gaussian: {
      const double s = 1.0 / 3.0;
      const double tail = std::exp(-0.5 / (s * s));
      const double g = std::exp(-0.5 * r * r / (s * s));
      // Subtracting tail * (1 + 4.5 (1 - r^2)) makes both p(1) and p'(1) zero.
      return (g - tail * (1.0 + 4.5 * (1.0 - r * r))) / (1.0 - 5.5 * tail);
    }
    case DeformationProfile::HammerBlow: {
      // The pressed-in core ends at r = 0.85; the rim, pushed the other way, spans 0.7..1.
      const double q = r / 0.85;
      const double q4 = q * q * q * q;
      double p = q < 1.0 ? (1.0 - q4) * (1.0 - q4) : 0.0;
      if (r > 0.7) p -= rim * 0.5 * (1.0 - std::cos(2.0 * M_PI * (r - 0.7) / 0.3));
      return p;
    }
  }
  return 0.0;
}

double Deformation::displacementLocal(double a, double b) const {
  const double ra = majorRadius(), rb = minorRadius();
  if (ra <= 0.0 || rb <= 0.0) return 0.0;
  const double r = std::sqrt((a / ra) * (a / ra) + (b / rb) * (b / rb));
  const double sign = type == DeformationType::Ding ? 1.0 : -1.0;
  double p = profileValue(profile, r, rim);
  if (profile == DeformationProfile::Creased) p *= 0.5 + 0.5 * std::exp(-4.0 * std::abs(b) / rb);
  return sign * depth_mm * p;
}

double Deformation::displacement(const Eigen::Vector2d& d) const {
  const double c = std::cos(orientation_deg * M_PI / 180.0), s = std::sin(orientation_deg * M_PI / 180.0);
  return displacementLocal(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
}

}  // namespace dingdent::synth
