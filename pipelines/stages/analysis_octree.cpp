#include <memory>
#include <sstream>
#include <stdexcept>

#include "dingdent/analysis/octree_analysis.h"
#include "dingdent/common/error.h"
#include "dingdent/common/log.h"
#include "stage_support.h"

namespace dingdent::pipeline::stages {
namespace {

struct OctreeAnalysisStage {
  Parameters p;
  explicit OctreeAnalysisStage(const Parameters& params) : p(params) {}

  void run(RunContext& context) {
    requireMesh(context, "analysis.octree", "to analyse");
    analysis::OctreeAnalysis a;
    a.setInputMesh(context.data.mesh);
    a.setVariant(analysis::parseVariant(p.getString("variant")));
    a.setMetric(analysis::parseMetric(p.getString("metric")));
    a.setAnalysisLevel(p.isAuto("level") ? -1 : static_cast<int>(p.getInt("level")));
    a.setSizeRange(context.min_size_mm, context.max_size_mm);
    a.setCellFraction(p.getDouble("cell_fraction"));
    a.setThresholdMode(analysis::parseThresholdMode(p.getString("threshold")));
    a.setThresholdValue(p.getDouble("threshold_value"));
    a.setThresholdBin(static_cast<int>(p.getInt("threshold_bin")));
    a.setThresholdPercentile(p.getDouble("threshold_percentile"));
    a.setAutoMethod(p.getString("auto_method"));
    auto result = std::make_shared<analysis::OctreeAnalysisResult>();
    a.compute(*result);

    const int L = result->analysis_level;
    const analysis::OctreeLevel* level = result->level(L);
    nlohmann::json& report = context.stageReport();
    report["variant"] = analysis::variantName(result->variant);
    report["metric"] = analysis::metricName(result->metric);
    report["level"] = L;
    report["level_derived"] = result->level_derived;
    report["cell_size_mm"] = result->cellSize(L);
    report["root_origin_mm"] = {result->origin.x(), result->origin.y(), result->origin.z()};
    report["root_size_mm"] = result->root_size;
    report["nodes"] = level ? level->nodes.size() : 0;
    report["feature_nodes"] = result->feature_nodes.size();
    report["threshold"] = {{"mode", analysis::thresholdModeName(result->threshold.mode)},
                           {"method", result->threshold.method},
                           {"value", result->threshold.value},
                           {"bin", result->threshold.bin}};
    report["histogram"] = {{"bins", analysis::kHistogramBins},
                           {"min", result->histogram.min},
                           {"max", result->histogram.max},
                           {"counts", result->histogram.counts}};

    std::ostringstream msg;
    msg << "analysis.octree: level " << L << (result->level_derived ? " (from --min-size)" : "") << ", cell "
        << result->cellSize(L) << " mm, " << (level ? level->nodes.size() : 0) << " nodes, "
        << result->feature_nodes.size() << " feature nodes (" << analysis::metricName(result->metric)
        << " >= " << result->threshold.value << ", " << result->threshold.method << ", bin " << result->threshold.bin
        << ")";
    log::info(msg.str());
    context.data.analysis = std::move(result);
  }
};

}  // namespace

void registerAnalysisOctree(StageRegistry& registry) {
  std::vector<std::string> methods = analysis::autoThresholdMethods();
  registry.add(makeStageInfo<OctreeAnalysisStage>(
      "analysis.octree",
      "Octree surface shape analysis (chapter 4): per-node sigma of the triangle normals and the aggregate s "
      "over levels L-1..L+1, thresholded on the 256-bin histogram at level L into feature nodes.",
      {ParamSpec::choice("variant", "triangle_area", {"triangle_area", "triangle_uniform", "point_uniform"},
                         "triangle_area: triangle normals, area weights (the chapter); triangle_uniform: equal "
                         "weights; point_uniform: averaged vertex normals, equal weights (Woo et al. 2002)"),
       ParamSpec::choice("metric", "s", {"s", "sigma"}, "s: aggregate of parent, node and children sigma (eq. 7); sigma: the node alone"),
       ParamSpec::integerAuto("level", "analysis level L (2^L cells per axis); auto: the coarsest level whose cell edge is <= "
                                       "cell_fraction * --min-size, lowered until a cell spans >= 4 mean triangle edges", 0, 20),
       ParamSpec::real("cell_fraction", analysis::OctreeAnalysis::kDefaultCellFraction,
                       "cell edge at the derived level, as a fraction of --min-size", 0.01, 100),
       ParamSpec::choice("threshold", "auto", {"value", "bin", "percentile", "auto"},
                         "how feature nodes are chosen on the level-L histogram of the metric"),
       ParamSpec::real("threshold_value", 0.0, "threshold = value: nodes with metric >= this are features", 0, 2),
       ParamSpec::integer("threshold_bin", 128, "threshold = bin: nodes in bins >= this (1..256, 257 = none)", 1, 257),
       ParamSpec::real("threshold_percentile", 90.0,
                       "threshold = percentile: the bin above which (100 - p) % of the nodes lie", 0, 100),
       ParamSpec::choice("auto_method", analysis::kDefaultAutoMethod, methods,
                         "threshold = auto: triangle_floor = the higher of the triangle method and median + 2.5 MAD "
                         "(docs/analysis.md)")},
      bits(DataKind::Mesh), bits(DataKind::Analysis), false));
}

}  // namespace dingdent::pipeline::stages
