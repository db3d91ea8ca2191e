#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "dingdent/filters/cloud_filters.h"
#include "stage_support.h"

namespace dingdent::pipeline::stages {
namespace {
struct RadiusOutlier {
  Parameters p;
  explicit RadiusOutlier(const Parameters& params) : p(params) {}
  void run(RunContext& context) {
    const Cloud& in = requireCloud(context);
    const double radius = p.getDoubleOr("radius", p.getDouble("radius_factor") * context.pointSpacing());
    context.stageReport()["radius_mm"] = radius;
    auto out = filters::radiusOutlierRemoval(in, radius, static_cast<int>(p.getInt("min_neighbors")));
    context.stageReport()["removed"] = in.size() - out->size();
    setCloud(context, out, context.data.has_normals);
  }
};
}  // namespace

void registerFiltersRadiusOutlier(StageRegistry& registry) {
  registry.add(makeStageInfo<RadiusOutlier>(
      "filters.radius_outlier", "Drops points with fewer than min_neighbors others within radius (pcl::RadiusOutlierRemoval).",
      {ParamSpec::realAuto("radius", "search radius (mm); auto: radius_factor x the mean point spacing", 1e-6, 1e6),
       ParamSpec::real("radius_factor", 3.0, "radius as a multiple of the mean point spacing, when radius is auto", 0.1, 100),
       ParamSpec::integer("min_neighbors", 4, "neighbours a point needs to be kept", 1, 10000)},
      bits(DataKind::Points), bits(DataKind::Points), true));
}

}  // namespace dingdent::pipeline::stages
