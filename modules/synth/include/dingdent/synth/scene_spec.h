#pragma once
// One scan to synthesize: the panel, its design features and deformations, how it is
// sampled (scanner or exact), what is done to the result (smoothing, pose) and how it is
// written. Read from YAML by loadSceneSpecs (scene_spec_loader.h).
#include <Eigen/Geometry>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dingdent/synth/deformation.h"
#include "dingdent/synth/design_feature.h"
#include "dingdent/synth/panel_surface.h"
#include "dingdent/synth/scanner_model.h"

namespace dingdent::synth {

enum class Sampling { Scanner, Exact };

struct SmoothingSpec {
  int iterations = 0;   // 0: no smoothing (the output is then a mesh, since smoothing needs one)
  double lambda = 0.5;
  double mu = 0.0;      // < 0: Taubin lambda|mu smoothing
};

struct OutputSpec {
  std::string format = "ply";  // ply, pcd, xyz (points); ply, obj, stl (mesh)
  bool mesh = false;           // write the organised grid's triangles (implied by obj and stl)
  bool normals = false;        // write normals (true surface normals for points; face-derived for meshes)
  std::string units = "mm";    // "m": coordinates written in metres (the truth stays in mm)
  bool shuffle = false;        // points in a random order instead of the scanner's
  bool organised = false;      // pcd only: the scanner's grid, NaN where a ray found nothing
};

// A second pass from another viewpoint, registered to the first with a small error, as a
// panel scanned in two overlapping views and merged is.
struct PassesSpec {
  int count = 1;
  Eigen::Vector3d viewpoint_offset_mm{120.0, 0.0, 0.0};
  double misregistration_mm = 0.0;   // translation error of the second pass
  double misregistration_deg = 0.0;  // rotation error about a random axis through the panel centre
};

// What a raw scan holds besides the panel: a wall behind it, and a neighbouring panel across
// a gap. Their points carry the scanner's noise and no deformation: anything found on them is
// a false alarm.
struct BackgroundSpec {
  double wall_distance_mm = 0.0;  // a plane this far behind the panel centre, facing the scanner (0: none)
  double wall_margin = 0.4;       // the wall extends this share of the panel's size beyond it
  bool neighbour = false;
  std::string neighbour_side = "+x";
  double neighbour_gap_mm = 4.0;
  double neighbour_width_mm = 60.0;
  double neighbour_step_mm = 0.0;  // flushness: the neighbour stands this much above (+) or below
  bool any() const { return wall_distance_mm > 0.0 || neighbour; }
};

// Defects pushed into a real scan instead of a synthesized panel (real_scan_injection.h).
struct RealScanSpec {
  std::string file;            // resolved like model files (npz_model.h: resolveDataFile)
  int count = 3;
  bool organised = true;       // keep the sensor's grid with its NaNs
  std::string units = "m";     // the written file's units
};

struct SceneSpec {
  std::string name;
  std::uint64_t seed = 1;
  std::string description;

  PanelShape shape;
  PanelOutline outline;
  std::vector<DesignFeature> features;
  std::vector<Deformation> deformations;

  Sampling sampling = Sampling::Scanner;
  ScannerParams scanner;
  double exact_spacing_mm = 1.0;
  Eigen::Vector3d exact_viewpoint{0.0, 0.0, 1000.0};  // recorded in the truth for exact samples

  SmoothingSpec smoothing;
  OutputSpec output;
  PassesSpec passes;
  BackgroundSpec background;
  std::optional<RealScanSpec> real_scan;
  double min_size_mm = 5.0;   // the operator's size range for this panel (diameters)
  double max_size_mm = 50.0;
  // Placed into the scanner's world after sampling: rotate (x, then y, then z, degrees about
  // the panel origin), then translate. Applies to points, normals, truth and viewpoint.
  Eigen::Vector3d rotate_deg = Eigen::Vector3d::Zero();
  Eigen::Vector3d translate_mm = Eigen::Vector3d::Zero();

  // Corpus scenes: the split, the condition labels and the drawn parameters (JSON text),
  // carried into the truth file.
  std::string split;
  std::map<std::string, std::string> conditions;
  std::string drawn_json;

  Eigen::Isometry3d pose() const;
  bool writesMesh() const { return output.mesh || smoothing.iterations > 0 || output.format == "obj" || output.format == "stl"; }
};

}  // namespace dingdent::synth
