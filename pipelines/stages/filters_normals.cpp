#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "dingdent/common/log.h"
#include "dingdent/filters/normal_estimation.h"
#include "stage_support.h"

namespace dingdent::pipeline::stages {
namespace {
struct Normals {
  Parameters p;
  explicit Normals(const Parameters& params) : p(params) {}
  void run(RunContext& context) {
    const Cloud& in = requireCloud(context);
    filters::NormalEstimationSettings settings;
    settings.k = static_cast<int>(p.getInt("k"));
    if (settings.k == 0) settings.radius = p.getDoubleOr("radius", p.getDouble("radius_factor") * context.pointSpacing());
    Eigen::Vector3f viewpoint;
    if (!p.isAuto("viewpoint")) {
      viewpoint = p.getVector3("viewpoint").cast<float>();
      context.viewpoint.position = viewpoint;
      context.viewpoint.source = "filters.normals viewpoint";
    } else {
      viewpoint = resolveViewpoint(context);
    }
    std::size_t dropped = 0;
    auto out = filters::estimateNormals(in, settings, viewpoint, &dropped);
    auto& report = context.stageReport();
    if (settings.k == 0) report["radius_mm"] = settings.radius;
    else report["k"] = settings.k;
    report["viewpoint"] = {viewpoint.x(), viewpoint.y(), viewpoint.z()};
    report["viewpoint_source"] = context.viewpoint.source;
    report["dropped_without_normal"] = dropped;
    if (dropped) log::detail("filters.normals: " + std::to_string(dropped) + " points had too few neighbours for a normal");
    setCloud(context, out, true);
  }
};
}  // namespace

void registerFiltersNormals(StageRegistry& registry) {
  ParamSpec viewpoint = ParamSpec::vector3("viewpoint", {}, "scanner position x,y,z (mm) the normals face; auto: --viewpoint, "
                                                            "the file's VIEWPOINT or normals, the panel's crown, or "
                                                            "the documented heuristic")
                            .orAuto();
  registry.add(makeStageInfo<Normals>(
      "filters.normals",
      "Estimates normals by PCA of each point's neighbourhood (pcl::NormalEstimationOMP), by radius or k, and orients "
      "them toward the scanner viewpoint: the panel's outside.",
      {ParamSpec::realAuto("radius", "neighbourhood radius (mm); auto: radius_factor x the mean point spacing", 1e-6, 1e6),
       ParamSpec::real("radius_factor", 3.0, "radius as a multiple of the mean point spacing, when radius is auto", 1, 100),
       ParamSpec::integer("k", 0, "use the k nearest neighbours instead of a radius (0: use the radius)", 0, 1000),
       viewpoint},
      bits(DataKind::Points), DataKind::Points | DataKind::Normals, true));
}

}  // namespace dingdent::pipeline::stages
