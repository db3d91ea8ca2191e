#pragma once
// One scan to synthesize: the panel, its design features and deformations, how it is
// sampled (scanner or exact), what is done to the result (smoothing, pose) and how it is
// written. Read from YAML by loadSceneSpecs (scene_spec_loader.h).
#include <Eigen/Geometry>

#include <cstdint>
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
  double min_size_mm = 5.0;   // the operator's size range for this panel (diameters)
  double max_size_mm = 50.0;
  // Placed into the scanner's world after sampling: rotate (x, then y, then z, degrees about
  // the panel origin), then translate. Applies to points, normals, truth and viewpoint.
  Eigen::Vector3d rotate_deg = Eigen::Vector3d::Zero();
  Eigen::Vector3d translate_mm = Eigen::Vector3d::Zero();

  Eigen::Isometry3d pose() const;
  bool writesMesh() const { return output.mesh || smoothing.iterations > 0 || output.format == "obj" || output.format == "stl"; }
};

}  // namespace dingdent::synth
