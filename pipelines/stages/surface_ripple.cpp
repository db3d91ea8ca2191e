// surface.ripple: a scanner's ripple (analysis/ripple_fit.h) found in the residuals from the
// residual detector's reference and taken out of the mesh, before anything looks for
// deformations in it.
#include <algorithm>
#include <memory>
#include <sstream>

#include "dingdent/analysis/residual_detector.h"
#include "dingdent/analysis/ripple_fit.h"
#include "dingdent/common/log.h"
#include "dingdent/geometry/mesh_topology.h"
#include "dingdent/geometry/pcl_conversion.h"
#include "stage_support.h"

namespace dingdent::pipeline::stages {
namespace {

// The mesh with the wave's oscillating part taken off each vertex along its normal (the
// residuals it was fitted to are measured along the reference's normal).
geometry::TriangleMesh::Ptr withoutWave(const geometry::TriangleMesh& mesh, const analysis::PlaneWave& wave) {
  auto out = std::make_shared<geometry::TriangleMesh>(mesh);
  geometry::computeVertexNormalsFromFaces(*out);  // the normals the vertices move along
  for (std::size_t v = 0; v < out->vertices.size(); ++v) {
    const double height = wave.at(mesh.vertices[v].cast<double>()) - wave.c;
    out->vertices[v] -= (out->vertex_normals[v].cast<double>() * height).cast<float>();
  }
  if (mesh.vertex_normals.empty()) out->vertex_normals.clear();
  else geometry::computeVertexNormalsFromFaces(*out);  // the moved surface's own
  return out;
}

struct RippleStage {
  Parameters p;
  explicit RippleStage(const Parameters& params) : p(params) {}
  void run(RunContext& context) {
    const double edge = geometry::meanEdgeLength(requireMesh(context, "surface.ripple", "to take the ripple out of"));
    analysis::ResidualDetector reference;
    reference.setInputMesh(context.data.mesh);
    reference.setFitRadius(autoResidualFitRadius(context, edge));
    std::vector<std::uint32_t> above, below;
    reference.compute(above, below);
    analysis::RippleFit fit;
    fit.setInputMesh(context.data.mesh);
    fit.setResiduals(&reference.residuals());
    const double shortest = p.isAuto("shortest_wavelength") ? std::max(5.0, 10.0 * edge) : p.getDouble("shortest_wavelength");
    fit.setWavelengthRange(shortest, std::max(shortest * 1.01, p.getDouble("longest_wavelength")));
    fit.setMinReduction(p.getDouble("min_reduction"));
    const analysis::RippleFitResult r = fit.compute();
    auto& report = context.stageReport();
    report["found"] = r.found;
    report["wavelength_mm"] = r.wave.wavelength();
    report["direction_deg"] = r.wave.directionDeg();
    report["amplitude_mm"] = r.wave.amplitude();
    report["sigma_before_mm"] = r.sigma_before;
    report["sigma_after_mm"] = r.sigma_after;
    report["samples"] = r.samples;
    std::ostringstream os;
    os << "surface.ripple: " << (r.found ? "removed" : "no ripple: kept") << " the strongest wave, "
       << r.wave.amplitude() << " mm at " << r.wave.wavelength() << " mm (residual sigma " << r.sigma_before << " -> "
       << r.sigma_after << " mm)";
    log::detail(os.str());
    if (r.found) context.data.mesh = withoutWave(*context.data.mesh, r.wave);
  }
};
}  // namespace

void registerSurfaceRipple(StageRegistry& registry) {
  registry.add(makeStageInfo<RippleStage>(
      "surface.ripple",
      "Takes a scanner's ripple out of the mesh: the one plane wave across the panel (direction, wavelength, phase) "
      "that best explains the residuals from a robust local quadric, removed along the normals when it takes their "
      "robust sigma down by at least min_reduction; a deformation or a design line is no train of crests.",
      {ParamSpec::realAuto("shortest_wavelength", "mm; auto: 10 mean mesh edges, at least 5", 0.001, 1e6),
       ParamSpec::real("longest_wavelength", 200.0, "mm (at most half the panel's narrower side: two crests)", 0.001, 1e6),
       ParamSpec::real("min_reduction", 0.3, "the share of the residuals' robust sigma the wave must explain", 0, 1)},
      bits(DataKind::Mesh), bits(DataKind::Mesh), false));
}

}  // namespace dingdent::pipeline::stages
