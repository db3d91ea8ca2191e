#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "dingdent/common/error.h"
#include "dingdent/common/log.h"
#include "dingdent/filters/cloud_filters.h"
#include "dingdent/geometry/mesh_stray_vertices.h"
#include "dingdent/geometry/pcl_conversion.h"
#include "stage_support.h"

namespace dingdent::pipeline::stages {
namespace {
struct StatisticalOutlier {
  static constexpr double kMinSizeSamplesToJudge = 2.0;
  Parameters p;
  explicit StatisticalOutlier(const Parameters& params) : p(params) {}
  filters::SparsePatchRescue rescue(const RunContext& context) const {
    filters::SparsePatchRescue rescue;
    rescue.ratio = p.getDouble("local_ratio");
    rescue.max_incidence_deg = p.getDouble("local_max_incidence");
    if (context.viewpoint.position) rescue.viewpoint = *context.viewpoint.position;
    return rescue;
  }

  // A mesh whose vertices are the cloud's points (a mesh input; or a mesher's output, when a
  // chain puts the stage after one) is cleaned as a mesh.
  void run(RunContext& context) {
    if (context.data.mesh && context.data.mesh->vertices.size() == requireCloud(context).size())
      runOnMesh(context);
    else
      runOnPoints(context);
  }

  // A mesh input (a scanner's own triangulation) holds its stray samples as spikes: a vertex
  // millimetres off the surface with its grid neighbours' triangles. Smoothing spreads each into
  // a bump as wide as a small ding (test c0164, 1.7 mm spacing: eight reported, 0.6-1.4 mm
  // deep, 12-15 mm wide). A vertex is stray when the test a cloud's points get drops it (PCL's,
  // then the sparse-patch rescue), or when it lies off its neighbours' plane by more than half
  // its distance to them (filters::offNeighboursPlane: a spike 3 mm up at 1.7 mm spacing is
  // inside PCL's global threshold, which a scan's rough border raises further). Ascending.
  std::vector<int> strayVertices(RunContext& context) const {
    return filters::strayMeshVertices(requireCloud(context), static_cast<int>(p.getInt("mean_k")), p.getDouble("stddev"),
                                      [&](double fraction) { context.reportProgress(fraction); }, rescue(context));
  }

  // The stray vertices put back among their mesh neighbours (geometry::repairStrayVertices): the
  // triangulation stays whole. Never thinned: the vertices are the mesh.
  //
  // Not where the smallest deformation asked for has fewer than two vertices on its upper half
  // (minSizeSamples, as classification.bounds reads it): there a single vertex off the surface
  // may be a whole deformation's top (the chapter's filtered car door, a mesh at 4 mm spacing
  // with 10 mm dings, lost one of three to the repair), and nothing tells it from a stray one.
  void runOnMesh(RunContext& context) {
    auto& report = context.stageReport();
    const double samples = minSizeSamples(context);
    report["min_size_upper_half_samples"] = samples;
    if (samples < kMinSizeSamplesToJudge) {
      report["stray_vertices"] = 0;
      report["removed"] = 0;
      report["not_judged"] = "a --min-size deformation has fewer than 2 vertices on its upper half";
      log::info("filters.statistical_outlier: the mesh's vertices are not judged: a " + std::to_string(context.min_size_mm) +
                " mm deformation (--min-size) has " + std::to_string(samples) +
                " vertices on its upper half, so one vertex off the surface may be one");
      return;
    }
    const std::vector<int> stray = strayVertices(context);
    report["stray_vertices"] = stray.size();
    report["removed"] = 0;
    if (stray.empty()) return;
    const geometry::TriangleMesh::ConstPtr before = context.data.mesh;
    geometry::StrayVertexRepair repair = geometry::repairStrayVertices(*before, *context.vertexAdjacency(), stray);
    if (repair.mesh.triangles.empty()) throw InputError(context.input_path, "no triangles left after removing outliers");
    report["moved_onto_neighbours"] = repair.moved;
    report["removed"] = repair.removed;
    report["removed_triangles"] = repair.removed_triangles;
    log::info("filters.statistical_outlier: " + std::to_string(stray.size()) + " stray vertices of the mesh: " +
              std::to_string(repair.moved) + " put among their neighbours, " + std::to_string(repair.removed) +
              " removed with their " + std::to_string(repair.removed_triangles) + " triangles");
    auto cleaned = std::make_shared<geometry::TriangleMesh>(std::move(repair.mesh));
    geometry::computeVertexNormalsFromFaces(*cleaned);  // around a moved vertex they changed
    context.data.mesh = cleaned;
    context.keepAdjacencyIfSameTriangles(before);  // moved vertices only: the smoothing reuses it
    setCloud(context, geometry::cloudFromMeshVertices(*cleaned), true);
  }

  void runOnPoints(RunContext& context) {
    const Cloud& in = requireCloud(context);
    const int mean_k = static_cast<int>(p.getInt("mean_k"));
    const double stddev = p.getDouble("stddev");
    // A scan several times denser than the analysis needs (a fringe projector's 0.1-0.15 mm
    // against a 0.5 mm voxel leaf) is judged on the centroids of that leaf grid: the k
    // nearest of 10 M points cost seconds, of the 1.4 M centroids a tenth of that, and a stray
    // point or mixed pixel (millimetres off the surface) has a leaf of its own, so it is still
    // one point far from its neighbours. The centroids are passed on; filters.voxel_grid at the
    // same leaf finds one point per leaf and keeps it. Scans at or near the leaf's spacing
    // (every scan of the chapter and sweep sets) are judged point by point, as before.
    const double leaf = p.getDoubleOr("thin_leaf", context.min_size_mm / 10.0);
    const double thin_below = p.getDouble("thin_below");
    const Cloud* judged = &in;
    CloudPtr thinned;
    double judging_from = 0.0;  // of the stage's progress: the voxel grid's share comes first
    if (thin_below > 0.0 && context.pointSpacing() < thin_below * leaf) {
      thinned = filters::voxelGrid(in, leaf);
      judging_from = 0.5;  // about its share of the stage's time on a 10 M-point scan
      context.reportProgress(judging_from);
      judged = thinned.get();
      context.stageReport()["thinned_leaf_mm"] = leaf;
      context.stageReport()["thinned_points"] = thinned->size();
      log::info("filters.statistical_outlier: spacing " + std::to_string(context.pointSpacing()) +
                " mm is below " + std::to_string(thin_below) + " x the leaf " + std::to_string(leaf) + " mm: judged on " +
                std::to_string(thinned->size()) + " leaf centroids of " + std::to_string(in.size()) + " points");
    }
    auto out = filters::statisticalOutlierRemoval(
        *judged, mean_k, stddev, [&](double fraction) { context.reportProgress(judging_from + (1.0 - judging_from) * fraction); },
        rescue(context));
    context.stageReport()["removed"] = judged->size() - out->size();
    setCloud(context, out, context.data.has_normals);
  }
};
}  // namespace

void registerFiltersStatisticalOutlier(StageRegistry& registry) {
  registry.add(makeStageInfo<StatisticalOutlier>(
      "filters.statistical_outlier",
      "Drops points whose mean distance to their mean_k neighbours exceeds the cloud's mean by stddev "
      "standard deviations (pcl::StatisticalOutlierRemoval). A scan much denser than the analysis's voxel leaf "
      "is judged (and passed on) as the centroids of that leaf grid (pcl::VoxelGrid). On a mesh input the vertices are "
      "judged alike, and one it drops or that lies off its neighbours' plane is moved to its mesh neighbours' mean (a "
      "scanner's mesh holds its stray samples as spikes; docs/design.md), except where a --min-size bell has fewer than "
      "2 vertices on its upper half.",
      {ParamSpec::integer("mean_k", 16, "neighbours per point", 1, 1000),
       ParamSpec::real("stddev", 3.0, "standard deviations above the mean distance that make an outlier", 0.01, 100),
       ParamSpec::real("local_ratio", 1.5,
                       "keep a point so judged when that mean distance is at most this multiple of the median of its "
                       "neighbours' own: a sparsely sampled patch of the surface, not a stray point (0: PCL's test alone; "
                       "docs/design.md, \"Outliers against their neighbourhood\")",
                       0, 100),
       ParamSpec::real("local_max_incidence", 70,
                       "keep such a point only where its neighbours' plane is seen at most this many degrees from "
                       "head-on (from the viewpoint when known, else along the cloud's least principal axis): a steep "
                       "wall seen near grazing incidence is what PCL's test drops (90: any incidence)",
                       0, 90),
       ParamSpec::real("thin_below", 0.5,
                       "when the mean point spacing is below this fraction of thin_leaf, judge the centroids of a "
                       "thin_leaf voxel grid instead of the points (0: never)",
                       0, 1),
       ParamSpec::realAuto("thin_leaf", "leaf edge (mm) of that grid; auto: --min-size / 10, filters.voxel_grid's auto leaf",
                           1e-6, 1e6)},
      bits(DataKind::Points), bits(DataKind::Points), false));
}

}  // namespace dingdent::pipeline::stages
