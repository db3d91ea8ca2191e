#pragma once
// Turns a SceneSpec into a scan and its ground truth, and writes both.
#include <memory>
#include <string>
#include <vector>

#include "dingdent/evaluation/ground_truth.h"
#include "dingdent/geometry/cloud_fwd.h"
#include "dingdent/geometry/triangle_mesh.h"
#include "dingdent/synth/panel_surface.h"
#include "dingdent/synth/range_grid.h"
#include "dingdent/synth/real_scan_injection.h"
#include "dingdent/synth/scene_spec.h"

namespace dingdent::synth {

struct GeneratedScene {
  std::string name;
  RangeGrid grid;                     // in the panel's frame, before the pose
  PanelSurface::ConstPtr surface;     // the panel as sampled (panel frame)
  // Points that are not on the first pass's grid: the second pass and the background
  // (panel frame, before the pose), with their true normals.
  std::vector<Eigen::Vector3d> extra_points, extra_normals;
  std::size_t background_points = 0;  // of extra_points, the last ones are the background's
  CloudPtr cloud;                     // the points as written (pose applied); normals set when asked for
  geometry::TriangleMesh::Ptr mesh;   // set when the spec writes a mesh (pose applied)
  evaluation::GroundTruth truth;      // pose applied
  std::shared_ptr<const InjectedScan> real;  // real-scan scenes: the file with its defects (no grid, no surface)
  Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero();  // pose applied
};

class SceneGenerator {
public:
  void setSpec(const SceneSpec& spec) { spec_ = spec; }
  const SceneSpec& spec() const { return spec_; }

  // Deterministic: the same spec (and seed) gives the same scene, bit for bit.
  // Throws dingdent::InputError naming the scan when the spec cannot be realised.
  GeneratedScene generate() const;

  // Writes DIR/NAME.<format> and DIR/NAME.truth.json (each atomically: a temporary file
  // renamed); returns the file names written.
  std::vector<std::string> write(const GeneratedScene& scene, const std::string& dir) const;

private:
  SceneSpec spec_;
};

// The truth of a surface's deformations in the panel frame (center on the deformed surface).
evaluation::GroundTruth truthFromSurface(const PanelSurface& surface);

}  // namespace dingdent::synth
