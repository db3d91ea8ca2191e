// analysis.curvature: the PCL user's baseline (analysis/curvature_detector.h), its flagged vertices
// clustered into segments (segmentation/vertex_clusters.h).
#include <algorithm>
#include <cmath>
#include <memory>

#include "dingdent/analysis/curvature_detector.h"
#include "dingdent/common/error.h"
#include "dingdent/segmentation/segment_set.h"
#include "dingdent/segmentation/vertex_clusters.h"
#include "stage_support.h"

namespace dingdent::pipeline::stages {
namespace {
struct CurvatureStage {
  Parameters p;
  explicit CurvatureStage(const Parameters& params) : p(params) {}
  void run(RunContext& context) {
    const VertexClustering clustering = vertexClustering(context, p, "analysis.curvature");
    const double edge = clustering.mean_edge_mm, min_points = clustering.min_points;
    const double radius = p.isAuto("radius") ? std::max(0.5 * context.min_size_mm, 2.5 * edge) : p.getDouble("radius");
    analysis::CurvatureDetector detector;
    detector.setInputMesh(context.data.mesh);
    detector.setRadius(radius);
    detector.setThresholdSigmas(p.getDouble("k"));
    std::vector<std::uint32_t> flagged;
    detector.compute(flagged);
    const auto clusters = segmentation::clusterVertices(*context.data.mesh, flagged, clustering.tolerance_mm,
                                                        static_cast<std::size_t>(min_points));
    auto segments = std::make_shared<segmentation::SegmentSet>(
        segmentation::segmentsFromClusters(*context.data.mesh, clusters, clustering.ring_steps));
    const auto& s = detector.stats();
    auto& report = context.stageReport();
    report["radius_mm"] = s.radius_mm;
    report["median"] = s.median;
    report["sigma"] = s.sigma;
    report["threshold"] = s.threshold;
    report["flagged_vertices"] = s.flagged;
    report["min_cluster_size"] = min_points;
    report["segments"] = segments->segments.size();
    setSegments(context, segments);
  }
};
}  // namespace

void registerAnalysisCurvature(StageRegistry& registry) {
  std::vector<ParamSpec> params = {
      ParamSpec::realAuto("radius", "neighbourhood radius, mm; auto: --min-size / 2, at least 2.5 mean mesh edges", 0.001, 1e6),
      ParamSpec::real("k", 4.0, "robust sigmas above the median surface variation", 0, 1000)};
  for (auto& c : clusteringParams()) params.push_back(std::move(c));
  registry.add(makeStageInfo<CurvatureStage>(
      "analysis.curvature",
      "Baseline: PCL's surface variation (NormalEstimation curvature) per mesh vertex at the operator's scale, vertices "
      "above median + k x 1.4826 MAD flagged, Euclidean clusters of them as segments (for classification.*).",
      std::move(params),
      bits(DataKind::Mesh), bits(DataKind::Segments), false));
}

}  // namespace dingdent::pipeline::stages
