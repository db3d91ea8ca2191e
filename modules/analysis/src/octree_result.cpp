// The octree analysis's names (variants, metrics, threshold modes) and the result's look-ups.
#include <algorithm>
#include <stdexcept>
#include <string>

#include "dingdent/analysis/octree_analysis.h"
#include "octree_work.h"

namespace dingdent::analysis {

const char* variantName(Variant v) {
  switch (v) {
    case Variant::TriangleArea: return "triangle_area";
    case Variant::TriangleUniform: return "triangle_uniform";
    case Variant::PointUniform: return "point_uniform";
  }
  return "?";
}
const char* metricName(Metric m) { return m == Metric::S ? "s" : "sigma"; }
const char* thresholdModeName(ThresholdMode m) {
  switch (m) {
    case ThresholdMode::Value: return "value";
    case ThresholdMode::Bin: return "bin";
    case ThresholdMode::Percentile: return "percentile";
    case ThresholdMode::Auto: return "auto";
  }
  return "?";
}
Variant parseVariant(const std::string& name) {
  for (Variant v : {Variant::TriangleArea, Variant::TriangleUniform, Variant::PointUniform})
    if (name == variantName(v)) return v;
  throw std::invalid_argument("unknown variant '" + name + "' (triangle_area, triangle_uniform, point_uniform)");
}
Metric parseMetric(const std::string& name) {
  if (name == "s") return Metric::S;
  if (name == "sigma") return Metric::Sigma;
  throw std::invalid_argument("unknown metric '" + name + "' (s, sigma)");
}
ThresholdMode parseThresholdMode(const std::string& name) {
  for (ThresholdMode m : {ThresholdMode::Value, ThresholdMode::Bin, ThresholdMode::Percentile, ThresholdMode::Auto})
    if (name == thresholdModeName(m)) return m;
  throw std::invalid_argument("unknown threshold mode '" + name + "' (value, bin, percentile, auto)");
}

long OctreeLevel::find(std::uint64_t key) const {
  auto it = std::lower_bound(nodes.begin(), nodes.end(), key,
                             [](const OctreeNode& n, std::uint64_t k) { return n.key < k; });
  if (it == nodes.end() || it->key != key) return -1;
  return static_cast<long>(it - nodes.begin());
}

const OctreeLevel* OctreeAnalysisResult::level(int k) const {
  for (const auto& l : levels)
    if (l.level == k) return &l;
  return nullptr;
}

std::uint64_t OctreeAnalysisResult::cellKey(const Eigen::Vector3f& p, int k) const {
  const double cells = static_cast<double>(1ull << k), scale = cells / root_size;
  using detail::cellIndex;
  return mortonEncode(cellIndex(p.x(), origin.x(), scale, cells - 1), cellIndex(p.y(), origin.y(), scale, cells - 1),
                      cellIndex(p.z(), origin.z(), scale, cells - 1));
}

}  // namespace dingdent::analysis
