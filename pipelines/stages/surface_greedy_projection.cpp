#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <memory>
#include <sstream>

#include "dingdent/common/error.h"
#include "dingdent/common/log.h"
#include "dingdent/geometry/mesh_topology.h"
#include "dingdent/surface/greedy_projection.h"
#include "stage_support.h"

namespace dingdent::pipeline::stages {
namespace {
struct GreedyProjectionStage {
  Parameters p;
  explicit GreedyProjectionStage(const Parameters& params) : p(params) {}
  void run(RunContext& context) {
    requireCloud(context);
    if (!context.data.has_normals)
      throw InputError("surface.greedy_projection", "the cloud has no normals: put filters.normals before this stage");
    surface::GreedyProjection gp3;
    gp3.setInputCloud(context.data.cloud);
    gp3.setSearchRadius(p.getDoubleOr("search_radius", p.getDouble("search_radius_factor") * context.pointSpacing()));
    gp3.setMu(p.getDouble("mu"));
    gp3.setMaximumNearestNeighbors(static_cast<int>(p.getInt("max_neighbors")));
    gp3.setMaximumSurfaceAngle(p.getDouble("max_surface_angle"));
    gp3.setMinimumAngle(p.getDouble("min_angle"));
    gp3.setMaximumAngle(p.getDouble("max_angle"));
    auto mesh = std::make_shared<geometry::TriangleMesh>();
    gp3.reconstruct(*mesh);
    if (mesh->triangles.empty())
      throw InputError("surface.greedy_projection", "no triangle could be made with search radius " +
                                                        std::to_string(gp3.usedSearchRadius()) + " mm");
    const auto topo = geometry::analyzeTopology(*mesh);
    auto& report = context.stageReport();
    report["search_radius_mm"] = gp3.usedSearchRadius();
    report["triangles"] = topo.triangles;
    report["boundary_edges"] = topo.boundary_edges;
    report["non_manifold_edges"] = topo.non_manifold_edges;
    report["area_mm2"] = topo.area;
    std::ostringstream os;
    os << "surface.greedy_projection: " << topo.triangles << " triangles, " << topo.boundary_edges << " boundary edges";
    log::detail(os.str());
    context.data.mesh = std::move(mesh);
  }
};
}  // namespace

void registerSurfaceGreedyProjection(StageRegistry& registry) {
  registry.add(makeStageInfo<GreedyProjectionStage>(
      "surface.greedy_projection",
      "Meshes the oriented cloud with PCL's greedy projection triangulation (GP3), an alternative to ball pivoting "
      "for comparison; triangles are turned to follow the normals.",
      {ParamSpec::realAuto("search_radius", "longest edge (mm); auto: search_radius_factor x the mean point spacing",
                           1e-6, 1e6),
       ParamSpec::real("search_radius_factor", 3.0, "search radius as a multiple of the mean point spacing", 0.1, 1000),
       ParamSpec::real("mu", 2.5, "neighbours within mu x the local nearest distance are connected", 0.1, 100),
       ParamSpec::integer("max_neighbors", 100, "nearest neighbours considered per point", 3, 10000),
       ParamSpec::real("max_surface_angle", 45.0, "largest angle (degrees) between neighbouring normals", 0, 180),
       ParamSpec::real("min_angle", 10.0, "smallest triangle angle (degrees)", 0, 60),
       ParamSpec::real("max_angle", 120.0, "largest triangle angle (degrees)", 60, 180)},
      DataKind::Points | DataKind::Normals, bits(DataKind::Mesh), true));
}

}  // namespace dingdent::pipeline::stages
