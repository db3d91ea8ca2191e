#pragma once
// NAME.truth.json, written by `dingdent synth` beside each scan:
//   {"deformations": [{"type": "ding"|"dent", "center": [x,y,z], "radius_mm": r, "depth_mm": d, ...}],
//    "operator": {"min_size_mm": a, "max_size_mm": b}, "viewpoint": [x,y,z]}
// center is the point at the middle of the deformed surface, radius the footprint radius
// (the major semi-axis for elliptical ones), depth positive. Extra keys are kept for people
// (profile, minor radius, orientation) and ignored by the evaluator.
#include <Eigen/Core>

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
};

struct GroundTruth {
  std::vector<TruthDeformation> deformations;  // may be empty: a clean panel
  double min_size_mm = 0.0;
  double max_size_mm = 0.0;
  std::optional<Eigen::Vector3d> viewpoint;
  std::string scan;  // the scan file's name beside it, when the synthesizer wrote one
};

// Throws dingdent::InputError("<path>", ...) when the file is missing, empty, not JSON, or
// lacks "deformations" / a field of one, or has a type other than ding/dent.
GroundTruth readGroundTruth(const std::string& path);
void writeGroundTruth(const std::string& path, const GroundTruth& truth);

}  // namespace dingdent::evaluation
