#pragma once
// Helpers shared by the stage adapters in this folder (not part of the public interface).
#include <Eigen/Core>

#include <memory>
#include <string>
#include <utility>

#include "dingdent/geometry/cloud_fwd.h"
#include "dingdent/geometry/triangle_mesh.h"
#include "dingdent/pipeline/stage.h"
#include "dingdent/pipeline/stage_registry.h"

namespace dingdent::segmentation {
struct SegmentSet;
}

namespace dingdent::pipeline::stages {

// The context's cloud; throws InputError when there is none or it is empty.
const Cloud& requireCloud(const RunContext& context);

// The context's mesh; throws InputError(stage, "there is no mesh " + purpose) when there is
// none or it has no triangles (purpose: "to analyse", "to smooth: ...").
const geometry::TriangleMesh& requireMesh(const RunContext& context, const char* stage, const char* purpose);

// Puts a stage's result cloud into the context; an empty result is an InputError
// ("no points left").
void setCloud(RunContext& context, CloudPtr cloud, bool has_normals);

// Where the scanner stood: what the input said (--viewpoint, the file's VIEWPOINT, its
// normals), else (logged once) the panel's crown or, when it is too flat, the documented
// heuristic (dingdent/pipeline/outside.h), which is then remembered in the context.
Eigen::Vector3f resolveViewpoint(RunContext& context);

// A stage whose run() is a member function of a small parameter struct: keeps each
// adapter file down to its parameter list and the call into the module.
template <typename Impl>
class AdapterStage : public Stage {
public:
  explicit AdapterStage(const Parameters& params) : impl_(params) {}
  void run(RunContext& context) override { impl_.run(context); }

private:
  Impl impl_;
};

template <typename Impl>
StageInfo makeStageInfo(std::string type, std::string summary, std::vector<ParamSpec> params, DataSet needs,
                        DataSet produces, bool skip_for_mesh_input) {
  StageInfo info;
  info.type = std::move(type);
  info.summary = std::move(summary);
  info.params = std::move(params);
  info.needs = needs;
  info.produces = produces;
  info.skip_for_mesh_input = skip_for_mesh_input;
  info.create = [](const Parameters& p) -> std::unique_ptr<Stage> { return std::make_unique<AdapterStage<Impl>>(p); };
  return info;
}

// Puts a segmentation into the context; measurements of an earlier segmentation no longer apply.
void setSegments(RunContext& context, std::shared_ptr<const segmentation::SegmentSet> segments);

// The baselines' smallest segment when min_cluster_size is auto: a tenth of the vertices a
// --min-size disc holds at the mesh's mean edge length, at least 5.
double autoMinClusterSize(const RunContext& context, double mean_edge_mm);

// Samples the context's mesh has on the upper half of a --min-size bell (its half-depth disc,
// pi --min-size^2 / 16) per the area its triangles' vertices cover; 0 unknown (no mesh).
double minSizeSamples(const RunContext& context);

// How a per-vertex detector (analysis.curvature, analysis.residual) clusters its flagged
// vertices into segments: the parameters both declare (clusteringParams(), last among theirs
// but for what follows them) and their values, auto ones derived from the mesh's mean edge.
struct VertexClustering {
  double mean_edge_mm = 0.0;
  double tolerance_mm = 0.0;   // cluster_tolerance; auto: 2 mean mesh edges
  double min_points = 0.0;     // min_cluster_size; auto: autoMinClusterSize
  int ring_steps = 3;
};
std::vector<ParamSpec> clusteringParams();
// Requires the context's mesh (InputError "there is no mesh to analyse" from `stage`).
VertexClustering vertexClustering(const RunContext& context, const Parameters& p, const char* stage);

// analysis.residual's reference radius when fit_radius is auto (and the deviation writers.ply
// fits when the chain had no residual stage): --max-size, at least 10 mean mesh edges.
double autoResidualFitRadius(const RunContext& context, double mean_edge_mm);

// A file name for a writer: plain, relative, inside the output folder.
std::string checkedOutputName(const std::string& name, const std::string& stage_type);

}  // namespace dingdent::pipeline::stages
