#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "dingdent/filters/cloud_filters.h"
#include "stage_support.h"

namespace dingdent::pipeline::stages {
namespace {
struct Mls {
  Parameters p;
  explicit Mls(const Parameters& params) : p(params) {}
  void run(RunContext& context) {
    const Cloud& in = requireCloud(context);
    const double radius = p.getDoubleOr("radius", p.getDouble("radius_factor") * context.pointSpacing());
    context.stageReport()["radius_mm"] = radius;
    setCloud(context, filters::movingLeastSquares(in, radius, static_cast<int>(p.getInt("order")), resolveViewpoint(context)), true);
  }
};
}  // namespace

void registerFiltersMls(StageRegistry& registry) {
  registry.add(makeStageInfo<Mls>(
      "filters.mls",
      "Moving least squares smoothing (pcl::MovingLeastSquares): projects points onto local polynomials; yields "
      "normals oriented toward the viewpoint. Smooths deformations smaller than the radius too: keep it small.",
      {ParamSpec::realAuto("radius", "search radius (mm); auto: radius_factor x the mean point spacing", 1e-6, 1e6),
       ParamSpec::real("radius_factor", 3.0, "radius as a multiple of the mean point spacing, when radius is auto", 0.5, 100),
       ParamSpec::integer("order", 2, "polynomial order", 0, 5)},
      bits(DataKind::Points), DataKind::Points | DataKind::Normals, true));
}

}  // namespace dingdent::pipeline::stages
