#pragma once
// What classification.point_count (the chapter's certainty) and classification.weighted (ours)
// share: one measurement, two ways to decide the type and its certainty.
#include <memory>
#include <vector>

#include "dingdent/classification/deformation_classifier.h"
#include "dingdent/common/error.h"
#include "stage_support.h"

namespace dingdent::pipeline::stages {

template <classification::CertaintyMethod Method>
struct Classify {
  Parameters p;
  explicit Classify(const Parameters& params) : p(params) {}
  void run(RunContext& context) {
    if (!context.data.mesh || !context.data.segments) throw InputError("classification", "needs a mesh and its segments");
    classification::DeformationClassifier classifier;
    classifier.setInputMesh(context.data.mesh);
    classifier.setSegments(context.data.segments);
    classifier.setNoiseBand(p.getDouble("noise_band"));
    classifier.setMinBoundaryPoints(static_cast<std::size_t>(p.getInt("min_boundary_points")));
    classifier.setCertaintyMethod(Method);
    if (Method == classification::CertaintyMethod::Weighted) {
      classifier.setSmoothing(p.getDoubleOr("smoothing", context.min_size_mm / 12.0));
      // Regions wider than this are not measured again around their rim (the surface around them
      // would be most of the scan): classification.bounds rejects them for their width (from
      // 1.3 x --max-size by default; between the two a region's own rim may still narrow it).
      classifier.setMaxWidth(1.5 * context.max_size_mm);
      classifier.setGrowingScales(p.getBool("growing_scales"));
      classifier.setExtentLevel(p.getDouble("extent_level"));
      if (!context.data.segments->segments.empty()) classifier.setAdjacency(context.vertexAdjacency());
    }
    classifier.setReference(p.getString("reference") == "plane" ? classification::ReferenceKind::Plane
                                                                : classification::ReferenceKind::Quadric);
    auto measurements = std::make_shared<std::vector<classification::SegmentMeasurement>>();
    classifier.compute(*measurements);
    auto kept = std::make_shared<report::DeformationList>();
    auto rejected = std::make_shared<report::DeformationList>();
    for (const auto& m : *measurements) (m.problem.empty() ? kept : rejected)->push_back(m.toDeformation(Method));
    context.stageReport()["certainty"] = Method == classification::CertaintyMethod::PointCount ? "point_count" : "weighted";
    context.stageReport()["classified"] = kept->size();
    context.data.measurements = measurements;
    context.data.deformations = kept;
    context.data.rejected = rejected;
  }
};

inline std::vector<ParamSpec> classifyParams(const char* reference) {
  return {ParamSpec::choice("reference", reference, {"plane", "quadric"},
                            "surface the heights are measured from, fitted to the points around the segment: plane (the "
                            "chapter) or quadric (follows the panel's curvature)"),
          ParamSpec::real("noise_band", 3.0, "points closer to the plane than this many noise sigmas count as undamaged surface", 0, 100),
          ParamSpec::integer("min_boundary_points", 8, "fewest points around a segment to fit its reference plane", 3, 100000)};
}

inline std::vector<ParamSpec> weightedParams() {
  auto params = classifyParams("quadric");
  params.push_back(ParamSpec::realAuto(
      "smoothing", "sigma (mm) of the Gaussian the heights are smoothed with before depth and noise are read; auto: "
                   "--min-size / 12 (a cosine dent of the smallest size then reads 14% shallow, one of twice that 4%, "
                   "which the depth reported puts back: the peak smoothed once more, the loss extrapolated)",
      0, 1e6));
  params.push_back(ParamSpec::boolean(
      "growing_scales", true,
      "where nothing stands out of the surface just around a region, measure again around its centre with rims of "
      "2, 4, 8 ... mesh edges, up to 0.75 x --max-size: a rough strip beside it, or a piece of a wider deformation"));
  params.push_back(ParamSpec::real(
      "extent_level", classification::DeformationClassifier::kDefaultExtentLevel,
      "share of a deformation's depth at which its footprint gives the reported width and height (at least the noise "
      "band; converted to the diameter of a cosine bell with that footprint): lower reads a profile other than a "
      "cosine bell nearer its diameter; 0.5: twice the full width at half depth, which the size bounds and the "
      "certainty read whatever this is",
      0.05, 0.5));
  return params;
}

}  // namespace dingdent::pipeline::stages
