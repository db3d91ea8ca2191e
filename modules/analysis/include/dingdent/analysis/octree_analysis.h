#pragma once
// Octree surface shape analysis (ALGORITHM.md section 2, chapter section 4).
//
// Octree: the root is the axis-aligned cube centred on the bounding box of all mesh
// vertices, its edge the box's largest side (1 mm when the box is a single point). Level k
// has 2^k cells per axis (root = level 0); a point p is in cell i = floor((p.x - origin.x) *
// (2^k / edge)) along x (likewise j, l along y, z), clamped to 0..2^k-1, so points on the
// cube's far faces belong to the last cell. A triangle belongs to the
// cell holding its centroid; in the point_uniform variant each vertex belongs to the cell
// holding it.
//
// Per occupied node: element count, total weight W = sum w_i, weighted mean normal
// m = sum w_i n_i / W, sigma = sqrt(sum w_i |n_i - m|^2 / W) = sqrt(1 - |m|^2) for unit
// normals (clamped at 0), and at the analysis levels the aggregate (eq. 7)
//   s = (sigma_parent + sigma_node + mean sigma of the non-empty children) / 3
// (at level 0, which has no parent: the mean of the other two terms).
//
// Implementation: one Morton key per element at the finest level needed, a stable parallel
// radix sort, then a bottom-up reduction of (W, sum w n, sum w |n|^2) over the runs of
// equal keys, level by level. No recursion, no per-node allocation; results do not depend
// on the number of threads.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross(), used by TriangleMesh::faceNormalScaled

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "dingdent/analysis/morton.h"
#include "dingdent/analysis/threshold_selection.h"
#include "dingdent/geometry/triangle_mesh.h"

namespace dingdent::analysis {

enum class Variant {
  TriangleArea,     // the chapter: unit triangle normals, weight = triangle area
  TriangleUniform,  // unit triangle normals, weight 1
  PointUniform,     // Woo et al. 2002: vertex normals (area-weighted average of the incident
                    // face normals), weight 1, each vertex in the cell holding it
};
enum class Metric { S, Sigma };
enum class ThresholdMode { Value, Bin, Percentile, Auto };

const char* variantName(Variant v);    // "triangle_area", "triangle_uniform", "point_uniform"
const char* metricName(Metric m);      // "s", "sigma"
const char* thresholdModeName(ThresholdMode m);  // "value", "bin", "percentile", "auto"
// Parse the names above; throw std::invalid_argument for anything else.
Variant parseVariant(const std::string& name);
Metric parseMetric(const std::string& name);
ThresholdMode parseThresholdMode(const std::string& name);

struct OctreeNode {
  std::uint64_t key = 0;        // Morton key at the node's level (mortonDecode gives i, j, l)
  std::uint32_t count = 0;      // elements (triangles, or vertices for point_uniform)
  float weight = 0.0f;          // W: total area (mm^2) or number of elements with a normal
  Eigen::Vector3f mean_normal = Eigen::Vector3f::Zero();  // m, |m| <= 1 (0 when W = 0)
  float sigma = 0.0f;
  float s = 0.0f;               // NaN at levels that are not analysis levels

  CellCoord cell() const { return mortonDecode(key); }
};

struct OctreeLevel {
  int level = 0;
  double cell_size = 0.0;          // mm
  bool has_s = false;              // s computed here (an analysis level)
  std::vector<OctreeNode> nodes;   // occupied nodes, ascending key

  // Index of the node with this key, or -1.
  long find(std::uint64_t key) const;
};

struct ChosenThreshold {
  ThresholdMode mode = ThresholdMode::Auto;
  std::string method;   // auto method name, or the mode's name
  double value = 0.0;   // feature nodes: metric >= value
  int bin = 257;        // the histogram bin holding value (1..256; 257 = above max)
};

struct OctreeAnalysisResult {
  Variant variant = Variant::TriangleArea;
  Metric metric = Metric::S;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // root cube's minimum corner, mm
  double root_size = 0.0;                             // root cube's edge, mm
  int analysis_level = 0;                             // L
  bool level_derived = false;                         // L came from the size range
  std::vector<OctreeLevel> levels;                    // every computed level, ascending

  Histogram histogram;                     // of the metric over level L's nodes with W > 0
  ChosenThreshold threshold;
  std::vector<std::uint32_t> feature_nodes;  // indices into level(L)->nodes, ascending

  std::vector<float> triangle_s;  // s of the level-L node of each triangle (point_uniform:
                                  // mean of its vertices' s)
  std::vector<float> vertex_s;    // the highest s of the incident triangles (point_uniform:
                                  // s of the vertex's node); 0 for vertices of no triangle

  std::size_t peak_bytes = 0;     // the analysis's own buffers at their largest (results included)
  std::vector<std::pair<std::string, double>> phase_seconds;      // wall time per phase, for benchmarks
  std::vector<std::pair<std::string, double>> phase_cpu_seconds;  // CPU time of the calling thread

  const OctreeLevel* level(int k) const;
  double cellSize(int k) const { return root_size / static_cast<double>(1ull << k); }
  // Morton key at level k of the cell holding p (clamped into the root cube).
  std::uint64_t cellKey(const Eigen::Vector3f& p, int k) const;
};

namespace detail {
class OctreeRun;
}

class OctreeAnalysis {
public:
  using Ptr = std::shared_ptr<OctreeAnalysis>;
  using ConstPtr = std::shared_ptr<const OctreeAnalysis>;

  void setInputMesh(geometry::TriangleMesh::ConstPtr mesh) { mesh_ = std::move(mesh); }
  void setVariant(Variant v) { variant_ = v; }
  void setMetric(Metric m) { metric_ = m; }
  // L, the level thresholded; < 0 (the default) derives it from the size range.
  void setAnalysisLevel(int level) { analysis_level_ = level; }
  // More levels to report with s (e.g. 4..10 for a comparison across levels); the analysis
  // level is always one of them. Every level k listed also computes k-1 and k+1.
  void setLevels(std::vector<int> levels) { extra_levels_ = std::move(levels); }
  // The operator's expected deformation diameters, mm.
  void setSizeRange(double min_mm, double max_mm) { min_size_ = min_mm; max_size_ = max_mm; }
  // Derived L: the coarsest level whose cell edge is <= cell_fraction * min size.
  void setCellFraction(double f) { cell_fraction_ = f; }
  void setThresholdMode(ThresholdMode m) { threshold_mode_ = m; }
  void setThresholdValue(double v) { threshold_value_ = v; }
  void setThresholdBin(int b) { threshold_bin_ = b; }
  void setThresholdPercentile(double p) { threshold_percentile_ = p; }
  void setAutoMethod(std::string name) { auto_method_ = std::move(name); }
  // 0 = dingdent::threadCount()'s default (dingdent/common/parallel.h).
  void setNumberOfThreads(int n) { threads_ = n; }

  Variant variant() const { return variant_; }
  Metric metric() const { return metric_; }

  // Throws dingdent::InputError for an empty mesh, non-finite vertices, bad indices or a
  // bad parameter.
  void compute(OctreeAnalysisResult& result);

  // The derived level: ceil(log2(root_size / (fraction * min_size))), clamped to 1..20,
  // then lowered (never below 1) until a level-L cell edge is >= 4 * the mean edge length
  // (sqrt(2 * mean triangle area), the mean taken over at most
  // 65536 evenly spaced triangles) when that is > 0, so level L+1 cells still hold several
  // triangles.
  static int deriveLevel(double root_size, double min_size_mm, double fraction, double mean_edge_mm);

  static constexpr double kDefaultCellFraction = 1.0;

private:
  friend class detail::OctreeRun;  // compute()'s phases, in octree_analysis.cpp
  geometry::TriangleMesh::ConstPtr mesh_;
  Variant variant_ = Variant::TriangleArea;
  Metric metric_ = Metric::S;
  int analysis_level_ = -1;
  std::vector<int> extra_levels_;
  double min_size_ = 5.0;
  double max_size_ = 50.0;
  double cell_fraction_ = kDefaultCellFraction;
  ThresholdMode threshold_mode_ = ThresholdMode::Auto;
  double threshold_value_ = 0.0;
  int threshold_bin_ = 128;
  double threshold_percentile_ = 90.0;
  std::string auto_method_;  // empty = kDefaultAutoMethod
  int threads_ = 0;
};

}  // namespace dingdent::analysis
