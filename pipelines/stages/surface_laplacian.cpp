#include <memory>
#include <sstream>

#include "dingdent/common/error.h"
#include "dingdent/common/log.h"
#include "dingdent/geometry/mesh_topology.h"
#include "dingdent/surface/laplacian_smoothing.h"
#include "dingdent/surface/smoothing_passband.h"
#include "stage_support.h"

namespace dingdent::pipeline::stages {
namespace {
struct LaplacianStage {
  Parameters p;
  explicit LaplacianStage(const Parameters& params) : p(params) {}
  void run(RunContext& context) {
    requireMesh(context, "surface.laplacian", "to smooth: put a mesher (surface.ball_pivoting) before this stage");
    surface::LaplacianSmoothing smoothing;
    smoothing.setInputMesh(context.data.mesh);
    const bool taubin = p.getString("method") == "taubin";
    smoothing.setMethod(taubin ? surface::LaplacianSmoothing::Method::Taubin : surface::LaplacianSmoothing::Method::Laplacian);
    // Only as many iterations as leave a --min-size bell most of its height: on a coarse scan of
    // small deformations (a few samples across) smoothing would take the deformations with the noise.
    const int asked = static_cast<int>(p.getInt("iterations"));
    const double lambda = p.getDouble("lambda"), mu = p.getDouble("mu"), min_gain = p.getDouble("min_size_gain");
    const double edge = geometry::meanEdgeLength(*context.data.mesh);
    const int iterations = surface::iterationsKeeping(min_gain, taubin, lambda, mu, asked, context.min_size_mm, edge);
    smoothing.setIterations(iterations);
    smoothing.setLambda(lambda);
    smoothing.setMu(mu);
    smoothing.setKeepBoundary(p.getBool("keep_boundary"));
    smoothing.setMaxDisplacement(p.getDouble("max_displacement"));
    smoothing.setAdjacency(context.vertexAdjacency());  // shared with the later stages (same triangles)
    auto mesh = std::make_shared<geometry::TriangleMesh>();
    smoothing.compute(*mesh);
    double moved = 0.0;
    for (std::size_t v = 0; v < mesh->vertices.size(); ++v)
      moved = std::max(moved, double((mesh->vertices[v] - context.data.mesh->vertices[v]).norm()));
    auto& report = context.stageReport();
    report["method"] = taubin ? "taubin" : "laplacian";
    report["iterations"] = iterations;
    report["iterations_asked"] = asked;
    report["min_size_gain"] = surface::smoothingGain(taubin, lambda, mu, iterations, context.min_size_mm, edge);
    report["max_vertex_displacement_mm"] = moved;
    std::ostringstream os;
    os << "surface.laplacian: " << (taubin ? "Taubin" : "Laplacian") << ", " << iterations << " of " << asked
       << " iterations (a " << context.min_size_mm << " mm bell at mean edge " << edge << " mm keeps "
       << surface::smoothingGain(taubin, lambda, mu, iterations, context.min_size_mm, edge) << " of its height), largest vertex move "
       << moved << " mm";
    log::detail(os.str());
    context.data.mesh = std::move(mesh);
  }
};
}  // namespace

void registerSurfaceLaplacian(StageRegistry& registry) {
  registry.add(makeStageInfo<LaplacianStage>(
      "surface.laplacian",
      "Smooths the mesh's noise with the umbrella Laplacian, by default Taubin's lambda/mu form that does not shrink "
      "the panel; border vertices stay, the iterations stop before a --min-size deformation would keep less than "
      "min_size_gain of its height, and max_displacement caps how far a vertex moves.",
      {ParamSpec::choice("method", "taubin", {"taubin", "laplacian"}, "taubin: lambda then mu per iteration (no "
                                                                     "shrinking); laplacian: lambda only"),
       ParamSpec::integer("iterations", 10, "smoothing iterations (at most; see min_size_gain)", 0, 10000),
       ParamSpec::real("min_size_gain", 0.9,
                       "fewer iterations when needed so that a --min-size deformation keeps this fraction of its height "
                       "(Taubin's transfer function at the mesh's mean edge); 0: always all iterations",
                       0.0, 1.0),
       ParamSpec::real("lambda", 0.5, "step toward the neighbours' mean", 1e-6, 1.0),
       ParamSpec::real("mu", -0.53, "Taubin's inflating step (negative, |mu| > lambda)", -1.0, -1e-6),
       ParamSpec::boolean("keep_boundary", true, "vertices on the mesh border do not move"),
       ParamSpec::real("max_displacement", 0.0, "no vertex moves farther than this from its start (mm); 0: no limit", 0,
                       1e6)},
      bits(DataKind::Mesh), bits(DataKind::Mesh), false));
}

}  // namespace dingdent::pipeline::stages
