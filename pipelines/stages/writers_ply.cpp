#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>

#include "dingdent/analysis/octree_analysis.h"
#include "dingdent/analysis/residual_detector.h"
#include "dingdent/common/error.h"
#include "dingdent/geometry/mesh_topology.h"
#include "dingdent/io/scan_writer.h"
#include "dingdent/segmentation/segment_set.h"
#include "stage_support.h"

namespace dingdent::pipeline::stages {
namespace {

// A perceptually ordered blue -> green -> yellow -> red ramp for t in [0, 1].
std::array<unsigned char, 3> ramp(double t) {
  t = std::clamp(t, 0.0, 1.0);
  static const double stops[5][3] = {{0.19, 0.25, 0.62}, {0.13, 0.57, 0.55}, {0.37, 0.79, 0.38}, {0.99, 0.85, 0.22}, {0.84, 0.15, 0.16}};
  const double x = t * 4.0;
  const int i = std::min(3, static_cast<int>(x));
  const double f = x - i;
  std::array<unsigned char, 3> c{};
  for (int k = 0; k < 3; ++k) c[k] = static_cast<unsigned char>(std::lround(255.0 * ((1 - f) * stops[i][k] + f * stops[i + 1][k])));
  return c;
}

// The deviation map: each vertex's signed height above its local reference (mm, + toward the
// outside, the ding side), what analysis.residual measured on this mesh or, when the chain
// had no such stage, the same robust local quadric fitted here over the same auto radius.
// Written only beside s (a mesh the analysis has looked at). 0 where no reference could be
// fitted (a scrap too small for a quadric): viewers need no NaN case.
std::vector<float> vertexDeviation(const RunContext& context) {
  const auto& mesh = context.data.mesh;
  std::vector<float> deviation;
  if (context.data.vertex_deviation && context.data.deviation_of.lock() == mesh &&
      context.data.vertex_deviation->size() == mesh->vertices.size()) {
    deviation = *context.data.vertex_deviation;
  } else {
    analysis::ResidualDetector detector;
    detector.setInputMesh(mesh);
    detector.setFitRadius(autoResidualFitRadius(context, geometry::meanEdgeLength(*mesh)));
    std::vector<std::uint32_t> above, below;
    detector.compute(above, below);
    deviation.assign(detector.residuals().begin(), detector.residuals().end());
  }
  for (float& d : deviation)
    if (!std::isfinite(d)) d = 0.0f;
  return deviation;
}

// The mesh with what the analysis and segmentation found on it, for viewers: per-vertex s,
// the deviation, the segment id (an int property; 0: none) and colours by s from 0 to twice the threshold.
io::MeshExtras meshExtras(const RunContext& context) {
  io::MeshExtras extras;
  const auto& mesh = *context.data.mesh;
  const std::size_t n = mesh.vertices.size();
  if (context.data.analysis && context.data.analysis->vertex_s.size() == n) {
    const auto& a = *context.data.analysis;
    extras.scalars.push_back({"s", a.vertex_s});
    const double top = a.threshold.value > 0 ? 2.0 * a.threshold.value : std::max(1e-9, a.histogram.max);
    extras.colors.resize(n);
    for (std::size_t v = 0; v < n; ++v) extras.colors[v] = ramp(a.vertex_s[v] / top);
    extras.scalars.push_back({"deviation", vertexDeviation(context)});
  }
  if (context.data.segments && context.data.segments->triangle_segment.size() == mesh.triangles.size()) {
    std::vector<float> label(n, 0.0f);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
      if (const int s = context.data.segments->triangle_segment[t])
        for (int k = 0; k < 3; ++k) label[static_cast<std::size_t>(mesh.triangles[t][k])] = static_cast<float>(s);
    extras.scalars.push_back({"segment", std::move(label), /*integer=*/true});
  }
  return extras;
}

struct WritePly {
  std::string filename, what;
  explicit WritePly(const Parameters& p) : filename(p.getString("filename")), what(p.getString("what")) {}
  void run(RunContext& context) {
    const std::string name = checkedOutputName(filename, "writers.ply");
    const std::string path = (context.output_dir / name).string();
    const bool mesh = what == "mesh" || (what == "auto" && context.data.mesh && !context.data.mesh->triangles.empty());
    if (mesh) {
      if (!context.data.mesh) throw InputError("writers.ply", "what: mesh, but no stage before it made a mesh");
      io::writeMesh(path, *context.data.mesh, meshExtras(context));
    } else {
      io::writeCloud(path, requireCloud(context), context.data.has_normals);
    }
    context.written_files.push_back(name);
    context.stageReport()["file"] = name;
    context.stageReport()["what"] = mesh ? "mesh" : "cloud";
  }
};
}  // namespace

void registerWritersPly(StageRegistry& registry) {
  registry.add(makeStageInfo<WritePly>(
      "writers.ply",
      "Writes the current mesh (or cloud) as binary PLY into the output folder. After the analysis, the mesh carries "
      "per-vertex s, the deviation (mm above the local reference quadric, + toward the outside), the segment id (an int "
      "property; 0: none) and colours by s (blue 0 .. red 2 x the threshold).",
      {ParamSpec::text("filename", "processed.ply", "file name inside the output folder"),
       ParamSpec::choice("what", "auto", {"auto", "cloud", "mesh"}, "auto: the mesh when there is one, else the cloud")},
      bits(DataKind::Points), 0, false));
}

}  // namespace dingdent::pipeline::stages
