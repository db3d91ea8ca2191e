#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>

#include "dingdent/filters/cloud_filters.h"
#include "stage_support.h"

namespace dingdent::pipeline::stages {
namespace {
struct VoxelGrid {
  Parameters p;
  explicit VoxelGrid(const Parameters& params) : p(params) {}
  void run(RunContext& context) {
    const Cloud& in = requireCloud(context);
    // auto: a tenth of the smallest deformation diameter resolves it with ~10 samples across
    // while evening out density; never below the spacing (that would only cost time).
    const double leaf = p.getDoubleOr("leaf", std::max(context.min_size_mm / p.getDouble("samples_per_min_size"),
                                                       context.pointSpacing()));
    context.stageReport()["leaf_mm"] = leaf;
    setCloud(context, filters::voxelGrid(in, leaf), context.data.has_normals);
  }
};
}  // namespace

void registerFiltersVoxelGrid(StageRegistry& registry) {
  registry.add(makeStageInfo<VoxelGrid>(
      "filters.voxel_grid", "Replaces the points in each cubic leaf by their centroid (pcl::VoxelGrid), evening out density.",
      {ParamSpec::realAuto("leaf", "leaf edge (mm); auto: --min-size / samples_per_min_size, at least the mean point spacing", 1e-6, 1e6),
       ParamSpec::real("samples_per_min_size", 10.0, "samples across the smallest expected deformation, when leaf is auto", 1, 1000)},
      bits(DataKind::Points), bits(DataKind::Points), true));
}

}  // namespace dingdent::pipeline::stages
