#pragma once
// NAME.truth.json, written by `dingdent synth` beside each scan:
//   {"deformations": [{"type": "ding"|"dent", "center": [x,y,z], "radius_mm": r, "depth_mm": d, ...}],
//    "operator": {"min_size_mm": a, "max_size_mm": b}, "viewpoint": [x,y,z], "noise_sigma_mm": s}
// center is the point at the middle of the deformed surface, radius the footprint radius
// (the major semi-axis for elliptical ones), depth positive. Extra keys are kept for people
// (profile, minor radius, orientation) and ignored by the evaluator. noise_sigma_mm is the
// scanner's nominal range noise (scanner.noise_sigma_mm; 0 for exact samples); optional.
// Corpus scenes (scans/corpus.yaml) add, all optional: "split" (train, test or sealed),
// "units" ("m" when the scan file is in metres; the truth itself is always in mm),
// "conditions" (the scene's labels for per-condition tables: spacing band, noise band, ...),
// each deformation's own "conditions" (profile, distance to the nearest design feature, ...),
// and "drawn" (every parameter the corpus drew for the scene, for people and for rebuilding it).
#include <Eigen/Core>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace dingdent::evaluation {

struct TruthDeformation {
  std::string type;  // "ding" or "dent"
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius_mm = 0.0;
  double depth_mm = 0.0;
  // Descriptive, optional.
  std::string profile;
  double minor_radius_mm = 0.0;
  double orientation_deg = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // outward surface normal at the centre; zero if unknown
  std::map<std::string, std::string> conditions;     // per-deformation labels (corpus scenes)
};

struct GroundTruth {
  std::vector<TruthDeformation> deformations;  // may be empty: a clean panel
  double min_size_mm = 0.0;
  double max_size_mm = 0.0;
  std::optional<Eigen::Vector3d> viewpoint;
  std::string scan;  // the scan file's name beside it, when the synthesizer wrote one
  double noise_sigma_mm = 0.0;  // the scanner's noise sigma; 0: unknown (absent) or noiseless
  // The amplitude of the scanner's ripple (fringe or stereo, tens of mm long): "ripple_amplitude_mm",
  // or the corpus's drawn scanner.ripple.amplitude_mm; 0: none or unknown.
  double ripple_amplitude_mm = 0.0;
  // The scanner's point spacing on the panel: "spacing_mm", or the corpus's drawn
  // scanner.spacing_mm; 0: unknown. Issue 15's location target holds at spacing <= 1 mm.
  double spacing_mm = 0.0;
  std::string split;            // corpus scenes: "train", "test" or "sealed"; empty otherwise
  std::string units = "mm";     // the scan file's units: "mm" or "m" (run it with --units m)
  std::map<std::string, std::string> conditions;  // the scene's labels (corpus scenes)
  std::string drawn_json;       // the corpus's drawn parameters, as a JSON text ("" when none)
};

// The detection target (recall, precision >= 0.95, type accuracy >= 0.98) is stated
// for deformations at least this many times deeper than the scanner's noise sigma...
constexpr double kTargetDepthToNoise = 5.0;
// ...and at least this many times deeper than the scanner's ripple amplitude (issue 15: a
// dent no deeper than the ripple's own hills and valleys is not one a scan can show)...
constexpr double kTargetDepthToRipple = 1.5;

// ...and inside the operator's range: a truth deformation is in the target scope when its
// diameter (2 x radius_mm) lies within [min_size_mm, max_size_mm], depth_mm >=
// kTargetDepthToNoise x noise_sigma_mm and depth_mm >= kTargetDepthToRipple x ripple_amplitude_mm. An unknown noise (0) cannot exclude a deformation,
// nor can an unknown operator range (max_size_mm 0, no "operator" in the file). Both bounds
// are inclusive, with a relative slack of 1e-9 so that decimal values exactly on a bound
// (depth 0.35 mm at sigma 0.07 mm) count as inside despite binary rounding.
bool inTargetScope(const TruthDeformation& deformation, const GroundTruth& truth);
// The rule as applied to this truth, for people: "diameter 8-50 mm, depth >= 5 x noise 0.05 mm".
std::string describeTargetScope(const GroundTruth& truth);

// Throws dingdent::InputError("<path>", ...) when the file is missing, empty, not JSON, or
// lacks "deformations" / a field of one, or has a type other than ding/dent.
GroundTruth readGroundTruth(const std::string& path);
void writeGroundTruth(const std::string& path, const GroundTruth& truth);

}  // namespace dingdent::evaluation
