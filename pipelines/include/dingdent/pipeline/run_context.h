#pragma once
// Everything a chain works on. Stages never modify data they were given in place: they
// put new objects into the context. That keeps snapshots (for stages that name their
// `inputs` by tag) as cheap as copying a few shared pointers.
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dingdent/filters/point_spacing.h"
#include "dingdent/geometry/cloud_fwd.h"
#include "dingdent/geometry/triangle_mesh.h"
#include "dingdent/pipeline/data_kind.h"
#include "dingdent/report/deformation.h"

namespace dingdent::geometry {
struct VertexAdjacency;
}
namespace dingdent::analysis {
struct OctreeAnalysisResult;
}
namespace dingdent::segmentation {
struct SegmentSet;
}
namespace dingdent::classification {
struct SegmentMeasurement;
}

namespace dingdent::pipeline {

// The data that flows from stage to stage. Later stages' results (analysis, segments,
// deformations) get a slot here as they are added, declared by forward declaration so this
// header stays light.
struct ChainData {
  CloudPtr cloud;            // points in mm; normals valid only when has_normals
  bool has_normals = false;
  geometry::TriangleMesh::Ptr mesh;
  std::shared_ptr<const analysis::OctreeAnalysisResult> analysis;  // set by analysis.octree
  std::shared_ptr<const segmentation::SegmentSet> segments;        // set by segmentation.blobs
  // Set by the classification stages: every segment's plane, type, certainty and size.
  std::shared_ptr<const std::vector<classification::SegmentMeasurement>> measurements;
  // Set (possibly empty) by the classification stages; rejected segments carry a reason.
  std::shared_ptr<const report::DeformationList> deformations;
  std::shared_ptr<const report::DeformationList> rejected;
  // Set by analysis.residual: each vertex's signed height above its local reference quadric
  // (mm, + toward the outside; NaN where no reference could be fitted), for the deviation map
  // writers.ply writes. Valid for `mesh` only while deviation_of is `mesh`.
  std::shared_ptr<const std::vector<float>> vertex_deviation;
  std::weak_ptr<const geometry::TriangleMesh> deviation_of;
  // The vertex adjacency of adjacency_of's triangles, when a stage has asked for it
  // (RunContext::vertexAdjacency). Valid for `mesh` only while adjacency_of is `mesh`; the
  // runner keeps it across a stage that replaces the mesh with the same triangles.
  std::shared_ptr<const geometry::VertexAdjacency> adjacency;
  std::weak_ptr<const geometry::TriangleMesh> adjacency_of;

  DataSet available() const;
};

// Where the panel's outside is: decides ding versus dent.
struct Viewpoint {
  std::optional<Eigen::Vector3f> position;  // mm; empty when nothing said where the scanner was
  std::string source;                       // "--viewpoint", "PCD VIEWPOINT", "file normals", ...
};

struct RunContext {
  ChainData data;
  std::string input_path;          // for messages and the report
  Viewpoint viewpoint;
  // The scan's points as read (filters::rangeTailSample), kept when nothing in it said where
  // the scanner stood: where its stray ranges lie tells a flat panel's outside, read only when
  // nothing before decided (filters/range_tails.h).
  std::vector<Eigen::Vector3f> range_tail_sample;
  double min_size_mm = 5.0;        // the operator's expected deformation diameters
  double max_size_mm = 50.0;
  // The scanner's white noise as read, before any stage averaged points (filters::scanWhiteNoise,
  // mm); 0: not measured.
  double scan_noise_mm = 0.0;
  std::filesystem::path output_dir;  // where writers put files (a temporary folder during a run)
  std::vector<std::string> written_files;  // relative to output_dir

  // Mean distance from a point to its nearest neighbour (filters::meanPointSpacing with
  // `settings`: the filters' measure by default, filters::kSurfaceSpacing for the surface
  // stages' radii), measured on the current cloud the first time it is asked for with these
  // settings and whenever the cloud has changed since.
  double pointSpacing(const filters::PointSpacingSettings& settings = {});

  // The vertex adjacency of the current mesh (geometry::buildVertexAdjacency), built the
  // first time it is asked for and whenever the triangles have changed since; null without a
  // mesh. Stages hand it to the modules that need it instead of each building its own.
  std::shared_ptr<const geometry::VertexAdjacency> vertexAdjacency();
  // After a stage: when the mesh was replaced by one with the same triangles (the smoothing
  // moves vertices only), the adjacency of `before` is kept for the new mesh.
  void keepAdjacencyIfSameTriangles(const geometry::TriangleMesh::ConstPtr& before);

  // A long stage calls this at coarse steps with the fraction (0..1) of its work done: the
  // terminal and --progress json show it (dingdent/common/progress.h).
  void reportProgress(double fraction) const;

  // The JSON object of the stage now running, copied into report.json's "stages" entry.
  nlohmann::json& stageReport() { return current_stage_report; }
  nlohmann::json current_stage_report = nlohmann::json::object();

private:
  struct MeasuredSpacing {
    filters::PointSpacingSettings settings;
    double mm = 0.0;
  };
  std::vector<MeasuredSpacing> spacings_;  // of spacings_of_, one per settings asked for
  std::weak_ptr<const Cloud> spacings_of_;
};

}  // namespace dingdent::pipeline
