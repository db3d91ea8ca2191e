#pragma once
// A run folder as `dingdent run` leaves it: report.json and the mesh a writers.ply stage wrote
// with the analysis's per-vertex "s", "deviation" and "segment" (see pipelines/stages/writers_ply.cpp).
// Everything the inspection tools show is read from here, never recomputed.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "dingdent/geometry/triangle_mesh.h"
#include "dingdent/report/deformation.h"

namespace dingdent::viz {

// What analysis.octree measured (its report.json stage entry).
struct AnalysisSummary {
  int level = 0;
  double cell_size_mm = 0.0;
  Eigen::Vector3d root_origin = Eigen::Vector3d::Zero();
  double root_size_mm = 0.0;
  std::string metric = "s";
  std::string threshold_method;   // e.g. "triangle_floor"
  double threshold = 0.0;         // feature nodes: metric >= threshold
  int threshold_bin = 257;        // 1..256, 257 = none
  double histogram_min = 0.0, histogram_max = 0.0;
  std::vector<double> histogram_counts;  // 256 bins over [min, max]
  std::size_t nodes = 0, feature_nodes = 0;
};

// One entry of "deformations" (kept) or "rejected".
struct InspectedDeformation {
  report::Deformation d;  // reason empty for kept ones
  bool kept = true;
  int segment = 0;        // the mesh's "segment" label that matches it, 0 when none does
};

struct RunFolder {
  std::filesystem::path dir;
  nlohmann::json report;
  std::filesystem::path mesh_file;          // empty when the run wrote no mesh with faces
  geometry::TriangleMesh::Ptr mesh;         // null when there is none
  std::vector<float> vertex_s;              // per vertex, empty when the file has no "s"
  std::vector<float> vertex_segment;        // per vertex, empty when the file has no "segment"
  // Per vertex, mm above the local reference surface (+ toward the outside, the ding side),
  // empty when the file has no "deviation" (runs written before it was).
  std::vector<float> vertex_deviation;
  std::optional<AnalysisSummary> analysis;  // absent when the chain had no analysis.octree
  std::vector<InspectedDeformation> deformations;  // kept ones first (report order), then rejected

  std::size_t keptCount() const;
  // Index into deformations of the kept deformation with this report id, or -1.
  int findKept(int id) const;
  // The scan path of report.json "input", made usable from here: as written if it exists,
  // else relative to the run folder's parent; empty when neither exists.
  std::filesystem::path inputScan() const;
  // "casing_panel_14626.ply": the input's file name.
  std::string inputName() const;
};

// Throws dingdent::InputError("<dir>", ...) when report.json is missing or is not a dingdent
// report. A missing or unreadable mesh is not an error: mesh stays null.
RunFolder loadRunFolder(const std::filesystem::path& dir);

}  // namespace dingdent::viz
