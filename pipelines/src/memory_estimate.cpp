#include "dingdent/pipeline/memory_estimate.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "dingdent/common/error.h"

namespace dingdent::pipeline {

namespace {

// Measured: docs/performance.md, "Memory": the growth of the peak (VmHWM) over each stage of
// the default chain, per input point, between a 1 M and a 4 M point scan, with a margin of
// about 1.4 (the voxel leaf, and so what the later stages get, depends on --min-size). A stage
// whose work stayed below an earlier stage's peak is given a small figure, not 0. Stages not
// in the default chain were not measured: they get conservative guesses.
const std::map<std::string, double>& measuredStages() {
  static const std::map<std::string, double> table = {
      {"filters.statistical_outlier", 130.0},  // measured 89
      {"filters.voxel_grid", 40.0},            // 28
      {"filters.panel", 30.0},                 // not measured: a grid, labels and the kept copy, after the voxel grid
      {"filters.normals", 50.0},               // 36
      {"surface.ball_pivoting", 50.0},         // 34
      {"surface.laplacian", 10.0},             // below the peak
      {"surface.ripple", 15.0},                // not measured: a copy of the mesh and a residual per vertex
      {"analysis.octree", 10.0},               // below the peak
      {"segmentation.blobs", 5.0},             // below the peak
      {"classification.weighted", 5.0},        // below the peak
      {"classification.point_count", 5.0},     // as weighted
      {"classification.bounds", 5.0},          // below the peak
      {"writers.ply", 10.0},                   // below the peak
      {"writers.pcd", 10.0},                   // as writers.ply
      {"filters.radius_outlier", 130.0},       // as statistical_outlier (a kd-tree and the neighbours)
      {"filters.crop_box", 20.0},              // a copy of the kept points
      {"filters.passthrough", 20.0},
      {"filters.mls", 300.0},                  // not measured
      {"surface.greedy_projection", 300.0},    // not measured
  };
  return table;
}
constexpr double kUnknownStage = 300.0;
constexpr double kFixedBytes = 100e6;  // the process before any data: libraries, registry (measured 77 MB)

}  // namespace

double stageBytesPerPoint(const std::string& stage_type) {
  const auto& table = measuredStages();
  const auto it = table.find(stage_type);
  return it == table.end() ? kUnknownStage : it->second;
}

// Measured 66 for a cloud (the PLY blob and the cloud while both exist); a mesh adds its
// triangles (about 2 a vertex, 12 bytes each) and their copies: not measured.
double inputBytesPerPoint(bool mesh_input) { return mesh_input ? 200.0 : 90.0; }

std::uint64_t estimateRunBytes(std::uint64_t points, bool mesh_input, const std::vector<std::string>& stage_types) {
  double per_point = inputBytesPerPoint(mesh_input);
  for (const auto& type : stage_types) per_point += stageBytesPerPoint(type);
  return static_cast<std::uint64_t>(kFixedBytes + per_point * static_cast<double>(points));
}

std::uint64_t memTotalBytes(const std::string& meminfo_text) {
  std::istringstream in(meminfo_text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("MemTotal:", 0) != 0) continue;
    std::istringstream fields(line.substr(9));
    unsigned long long kb = 0;
    std::string unit;
    if (fields >> kb >> unit && unit == "kB") return static_cast<std::uint64_t>(kb) * 1024u;
    return 0;
  }
  return 0;
}

std::uint64_t defaultMaxMemoryBytes() {
  std::ifstream in("/proc/meminfo");
  if (!in) return 0;
  std::stringstream text;
  text << in.rdbuf();
  return memTotalBytes(text.str()) / 4 * 3;
}

std::uint64_t parseMemorySize(const std::string& text) {
  const auto bad = [&] {
    return InputError("--max-memory", "'" + text + "' is not a size (e.g. 16G, 800M, or 0 for no limit)");
  };
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    throw bad();
  }
  std::string unit = text.substr(used);
  for (auto& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (unit.size() == 2 && unit[1] == 'B') unit.pop_back();
  double scale = 1.0;
  if (unit == "K") scale = 1e3;
  else if (unit == "M") scale = 1e6;
  else if (unit == "G") scale = 1e9;
  else if (unit == "T") scale = 1e12;
  else if (!unit.empty() && unit != "B") throw bad();
  const double bytes = value * scale;
  if (!std::isfinite(bytes) || bytes < 0.0 || bytes > 1e18) throw bad();
  return static_cast<std::uint64_t>(bytes);
}

std::string formatBytes(std::uint64_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f GB", static_cast<double>(bytes) / 1e9);
  return text;
}

}  // namespace dingdent::pipeline
