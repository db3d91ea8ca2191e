#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <memory>
#include <sstream>

#include "dingdent/common/error.h"
#include "dingdent/common/log.h"
#include "dingdent/geometry/mesh_topology.h"
#include "dingdent/surface/ball_pivoting.h"
#include "stage_support.h"

namespace dingdent::pipeline::stages {
namespace {
struct BallPivotingStage {
  Parameters p;
  explicit BallPivotingStage(const Parameters& params) : p(params) {}
  void run(RunContext& context) {
    const Cloud& in = requireCloud(context);
    if (!context.data.has_normals)
      throw InputError("surface.ball_pivoting", "the cloud has no normals: put filters.normals before this stage");
    surface::BallPivoting bpa;
    bpa.setInputCloud(context.data.cloud);
    if (!p.isAuto("radii")) {
      bpa.setRadii(p.getDoubleList("radii"));
    } else {
      bpa.setRadiusFactors(p.getDoubleList("radius_factors"));
      bpa.setMeanSpacing(context.pointSpacing(filters::kSurfaceSpacing));
    }
    bpa.setMaxNormalAngle(p.getDouble("max_normal_angle"));
    bpa.setProgressCallback([&context](double fraction) { context.reportProgress(fraction); });
    auto mesh = std::make_shared<geometry::TriangleMesh>();
    bpa.reconstruct(*mesh);
    const auto& st = bpa.stats();
    if (mesh->triangles.empty()) {
      std::ostringstream os;
      os << "no triangle could be made with radii";
      for (double r : st.radii) os << ' ' << r;
      os << " mm (mean point spacing " << st.mean_spacing << " mm): are the radii too small?";
      throw InputError("surface.ball_pivoting", os.str());
    }
    const auto topo = geometry::analyzeTopology(*mesh);
    auto& report = context.stageReport();
    report["radii_mm"] = st.radii;
    if (st.mean_spacing > 0.0) report["mean_spacing_mm"] = st.mean_spacing;
    report["triangles"] = topo.triangles;
    report["triangles_per_radius"] = st.triangles_per_radius;
    report["boundary_edges"] = topo.boundary_edges;
    report["non_manifold_edges"] = topo.non_manifold_edges;
    report["unused_points"] = st.unused_points;
    report["area_mm2"] = topo.area;
    std::ostringstream os;
    os << "surface.ball_pivoting: " << topo.triangles << " triangles, " << topo.boundary_edges << " boundary edges, "
       << st.unused_points << " of " << in.size() << " points unused";
    log::detail(os.str());
    context.data.mesh = std::move(mesh);
  }
};
}  // namespace

void registerSurfaceBallPivoting(StageRegistry& registry) {
  ParamSpec radii = ParamSpec::realList("radii", {}, "ball radii in mm, small to large; auto: radius_factors x the mean "
                                                     "point spacing", 1e-6, 1e6);
  radii.default_value = std::monostate{};
  radii.allow_auto = true;
  registry.add(makeStageInfo<BallPivotingStage>(
      "surface.ball_pivoting",
      "Meshes the oriented cloud with the ball-pivoting algorithm (Bernardini et al. 1999), one pass per radius from "
      "small to large, each filling what the smaller left; triangles follow the normals.",
      {radii,
       ParamSpec::realList("radius_factors", {1.5, 3.0}, "radii as multiples of the measured mean point spacing, used "
                                                         "when radii is auto", 0.01, 1000),
       ParamSpec::real("max_normal_angle", 90.0, "largest angle (degrees) between a triangle and its points' normals",
                       1, 90)},
      DataKind::Points | DataKind::Normals, bits(DataKind::Mesh), true));
}

}  // namespace dingdent::pipeline::stages
