// analysis.residual: the surface-defect-map detector (analysis/residual_detector.h), its flagged
// vertices clustered per sign into segments (segmentation/vertex_clusters.h).
#include <algorithm>
#include <cmath>
#include <memory>

#include "dingdent/analysis/residual_detector.h"
#include "dingdent/common/error.h"
#include "dingdent/segmentation/segment_set.h"
#include "dingdent/segmentation/vertex_clusters.h"
#include "stage_support.h"

namespace dingdent::pipeline::stages {
namespace {
struct ResidualStage {
  Parameters p;
  explicit ResidualStage(const Parameters& params) : p(params) {}
  void run(RunContext& context) {
    const VertexClustering clustering = vertexClustering(context, p, "analysis.residual");
    const double min_points = clustering.min_points;
    const double radius =
        p.isAuto("fit_radius") ? autoResidualFitRadius(context, clustering.mean_edge_mm) : p.getDouble("fit_radius");
    analysis::ResidualDetector detector;
    detector.setInputMesh(context.data.mesh);
    detector.setFitRadius(radius);
    detector.setThresholdSigmas(p.getDouble("k"));
    detector.setMinDepth(p.getDouble("min_depth"));
    detector.setLocalNoise(p.getString("noise") != "global");
    detector.setNearNoise(p.getString("noise") == "local");
    detector.setFineScale(p.getDouble("fine_scale"));
    detector.setAdaptiveWindows(p.getBool("adaptive_windows"));
    std::vector<std::uint32_t> above, below;
    detector.compute(above, below);
    auto deviation = std::make_shared<std::vector<float>>(detector.residuals().begin(), detector.residuals().end());
    context.data.vertex_deviation = deviation;
    context.data.deviation_of = context.data.mesh;
    const auto clusters = segmentation::clusterVertexSets(*context.data.mesh, {above, below}, clustering.tolerance_mm,
                                                          static_cast<std::size_t>(min_points));
    auto segments = std::make_shared<segmentation::SegmentSet>(segmentation::segmentsFromClusters(
        *context.data.mesh, clusters, clustering.ring_steps, context.vertexAdjacency().get()));
    const auto& s = detector.stats();
    auto& report = context.stageReport();
    report["fit_radius_mm"] = s.fit_radius_mm;
    report["fits"] = s.fits;
    report["noise_sigma_mm"] = s.noise_sigma_mm;
    report["threshold_mm"] = s.threshold_mm;
    report["noise"] = p.getString("noise");
    report["local_noise_sigma_median_mm"] = s.local_sigma_median_mm;
    report["flagged_vertices"] = s.flagged;
    report["fine_reference_vertices"] = s.fine_vertices;
    report["cells"] = s.cells;
    report["cells_on_neighbour_disc"] = s.cells_on_neighbour_disc;
    report["min_cluster_size"] = min_points;
    report["segments"] = segments->segments.size();
    if (p.getBool("add") && context.data.segments) {
      auto both = std::make_shared<segmentation::SegmentSet>(*context.data.segments);
      segmentation::appendSegments(*both, *segments);
      report["segments_before"] = context.data.segments->segments.size();
      setSegments(context, both);
    } else {
      setSegments(context, segments);
    }
  }
};
}  // namespace

void registerAnalysisResidual(StageRegistry& registry) {
  std::vector<ParamSpec> params = {
      ParamSpec::realAuto("fit_radius", "radius of the reference fit, mm; auto: --max-size (twice the largest radius), at "
                                        "least 10 mean mesh edges", 0.001, 1e6),
      ParamSpec::real("k", 4.0, "threshold in robust noise sigmas (1.4826 MAD of the residuals)", 0, 1000),
      ParamSpec::real("fine_scale", 0.0,
                      "a second reference over this fraction of fit_radius, used where the large one scatters more than "
                      "twice as much (it does not follow the panel there: a design line, a recess); 0: none (the default: 0.5 found more on the corpus's train split but reported a real door's design line)", 0, 1),
      ParamSpec::boolean("adaptive_windows", false,
                         "measure each cell against the best-fitting of the reference discs centred within half the fit "
                         "radius of it (least scatter over the share of points kept; the own one unless another is 1.5 x "
                         "better), not only its own: beside a design line or a step, a disc on its own side (off by default: on the corpus it "
                         "found more on train and a second draw, but reported pieces of emblem strips on test)"),
      ParamSpec::choice("noise", "local", {"local", "disc", "global"},
                        "whose noise sigma a vertex is judged by: the smaller of its fit disc's and that of the residuals just "
                        "around it (its cell and the 26 next to it, 0.75 fit radius across: a design line elsewhere in the disc "
                        "does not raise it) (local); its fit disc's alone (disc); both kept between a quarter of the whole "
                        "mesh's and the whole mesh's; or the whole mesh's (global)"),
      ParamSpec::real("min_depth", 0.0, "flag only residuals at least this large as well, mm", 0, 1e6)};
  for (auto& c : clusteringParams()) params.push_back(std::move(c));
  params.push_back(ParamSpec::boolean("add", false,
                                      "add these segments to those found before (segmentation.blobs) instead of replacing them: the "
                                      "default chain's second detector, for dents too shallow to spread the normals"));
  registry.add(makeStageInfo<ResidualStage>(
      "analysis.residual",
      "Baseline (Doring et al. 2004, surface-defect maps): each vertex's distance from a local quadric fitted robustly over "
      "a radius larger than the largest deformation; vertices beyond k robust noise sigmas flagged, Euclidean clusters "
      "per sign as segments (for classification.*).",
      std::move(params), bits(DataKind::Mesh), bits(DataKind::Segments), false));
}

}  // namespace dingdent::pipeline::stages
