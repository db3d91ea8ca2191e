#pragma once
// One ding or dent: a smooth radial profile, stretched into an ellipse, pressed into (dent)
// or out of (ding) the panel along the surface normal at its centre.
#include <Eigen/Core>

#include <map>
#include <string>

namespace dingdent::synth {

enum class DeformationType { Ding, Dent };
enum class DeformationProfile { CosineBell, Gaussian, HammerBlow, FlatBottom, Creased };

const char* deformationTypeName(DeformationType type);          // "ding", "dent"
const char* deformationProfileName(DeformationProfile profile);  // "cosine", "gaussian", "hammer", "flat", "creased"
// Throw std::invalid_argument for unknown names.
DeformationType parseDeformationType(const std::string& name);
DeformationProfile parseDeformationProfile(const std::string& name);

// The profile p(r) on the footprint's normalised radius r (0 at the centre, 1 at the rim):
// p(0) = 1, p(r >= 1) = 0, continuous first derivative everywhere.
//  - cosine:   (1 + cos(pi r)) / 2
//  - gaussian: exp(-r^2 / (2 (1/3)^2)), less a small quadratic so that it reaches 0 with
//              zero slope at r = 1, rescaled to p(0) = 1
//  - hammer:   (1 - (r/0.85)^4)^2 (flat bottom, steep wall, ending at r = 0.85) with a
//              rim of `rim` x depth pushed the other way between r = 0.7 and 1 (peak at
//              0.85), as a hammer blow leaves
//  - flat:     (1 - r^4)^2: a flat bottom and a steep wall, no rim (a dent pressed by a
//              blunt, wide object)
//  - creased:  the cosine bell; Deformation::displacementLocal adds the crease, a sharp
//              V line along the major axis (see there)
double profileValue(DeformationProfile profile, double r, double rim = 0.08);

struct Deformation {
  DeformationType type = DeformationType::Dent;
  DeformationProfile profile = DeformationProfile::CosineBell;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // on the panel, mm (panel x, y)
  double diameter_mm = 20.0;    // along the major axis
  double ellipticity = 1.0;     // minor / major axis, (0, 1]
  double orientation_deg = 0.0; // major axis direction in the panel's x-y plane
  double depth_mm = 1.0;        // positive; the direction comes from the type
  double rim = 0.08;            // hammer profile only: rim height as a fraction of depth
  std::map<std::string, std::string> conditions;  // corpus labels, copied into the truth

  double majorRadius() const { return 0.5 * diameter_mm; }
  double minorRadius() const { return 0.5 * diameter_mm * ellipticity; }
  // Signed displacement along the outward normal (+ for a ding) at in-plane offsets (a, b)
  // measured along the major and minor axes of the footprint, mm. A creased dent is the
  // cosine bell times (0.5 + 0.5 exp(-4 |b| / minor radius)): half its depth is a sharp
  // line along the major axis (continuous, with a slope discontinuity across b = 0), as a
  // dent from an edge leaves.
  double displacementLocal(double a, double b) const;
  // The same at an offset d = (dx, dy) from the centre in panel coordinates.
  double displacement(const Eigen::Vector2d& d) const;
  // Largest |offset| at which the displacement is non-zero (rim included).
  double reach() const { return majorRadius(); }
};

}  // namespace dingdent::synth
