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

// Measured: see docs/performance.md, "Memory" (the slope between 1 M and 4 M points, rounded
// up). Stages absent here are priced at kUnknownStage.
const std::map<std::string, double>& measuredStages() {
  static const std::map<std::string, double> table = {
      {"filters.statistical_outlier", 120.0},
      {"filters.radius_outlier", 120.0},
      {"filters.voxel_grid", 60.0},
      {"filters.crop_box", 50.0},
      {"filters.passthrough", 50.0},
      {"filters.mls", 400.0},
      {"filters.normals", 120.0},
      {"surface.ball_pivoting", 400.0},
      {"surface.greedy_projection", 400.0},
      {"surface.laplacian", 80.0},
      {"analysis.octree", 200.0},
      {"segmentation.blobs", 40.0},
      {"classification.weighted", 20.0},
      {"classification.point_count", 20.0},
      {"classification.bounds", 10.0},
      {"writers.ply", 60.0},
      {"writers.pcd", 60.0},
  };
  return table;
}
constexpr double kUnknownStage = 400.0;
constexpr double kFixedBytes = 150e6;  // the process before any data: libraries, registry

}  // namespace

double stageBytesPerPoint(const std::string& stage_type) {
  const auto& table = measuredStages();
  const auto it = table.find(stage_type);
  return it == table.end() ? kUnknownStage : it->second;
}

double inputBytesPerPoint(bool mesh_input) { return mesh_input ? 250.0 : 150.0; }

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
